# bad input: a negative gain
# exit: 2
# error: {file}:7: controller.gains.k: Input should be greater than 0 (got -1)
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: -1, alpha1: 5, alpha2: 5, chi: 10}
