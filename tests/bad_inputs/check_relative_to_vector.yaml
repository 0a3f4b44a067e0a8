# bad input: a ratio check of a metric with one value per coordinate
# exit: 2
# error: {file}:6: checks[0].relative_to: a ratio of two metrics of one number each
extends: ../../scenarios/ch5_reputation.yaml
checks:
  - {metric: max_abs_u, relative_to: J, max: 2}
