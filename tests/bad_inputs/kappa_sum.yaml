# bad input: kappa1 + kappa2 != 1 (the delayed PD law's assumption, checked by the law)
# exit: 2
# error: {file}:7: controller.gains: kappa1 + kappa2 must be 1, got 0.7 + 0.7 = 1.4
extends: ../../scenarios/ch4_example_c.yaml
controller:
  type: delayed_pd
  gains: {k: 1.0, lam: 1.0, kappa1: 0.7, kappa2: 0.7}
