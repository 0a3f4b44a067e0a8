# bad input: an infinite gain
# exit: 2
# error: {file}:7: controller.gains.k: Input should be a finite number (got inf)
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: .inf, alpha1: 5, alpha2: 5, chi: 10}
