# bad input: a NaN inside a list-valued check bound
# exit: 2
# error: {file}:6: checks[0].max: bound must be finite
extends: ../../scenarios/ch2_sync_rise.yaml
checks:
  - {metric: max_abs_u, max: [500, .nan]}
