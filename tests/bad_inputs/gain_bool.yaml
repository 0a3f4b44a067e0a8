# bad input: a boolean where a gain is expected (not coerced to 1)
# exit: 2
# error: {file}:7: controller.gains.k: Input should be a valid number (got True) (and 1 more error)
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: true, alpha1: 5, alpha2: 5, chi: 10}
