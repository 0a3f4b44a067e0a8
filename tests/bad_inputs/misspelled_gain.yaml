# bad input: a misspelled gain
# exit: 2
# error: {file}:7: controller.gains.alpha11: unknown key (did you mean 'alpha1'?)
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: 50, alpha1: 5, alpha2: 5, chi: 10, alpha11: 1}
