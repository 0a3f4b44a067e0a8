# bad input: a check with neither max nor min
# exit: 2
# error: {file}:6: checks[0]: a check needs a bound: max, min or both
extends: ../../scenarios/ch2_sync_rise.yaml
checks:
  - {metric: J}
