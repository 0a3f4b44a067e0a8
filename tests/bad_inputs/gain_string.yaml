# bad input: a string where a gain is expected (not coerced to 50)
# exit: 2
# error: {file}:7: controller.gains.k: Input should be a valid number (got '50') (and 1 more error)
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: "50", alpha1: 5, alpha2: 5, chi: 10}
