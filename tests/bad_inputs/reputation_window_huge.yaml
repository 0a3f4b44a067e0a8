# bad input: a trust window of 1e9 s (its ring would hold 2e10 measurements)
# exit: 2
# error: {file}:7: controller.gains: t_bar: a window of 1e+09 s holds 20,000,000,001 measurements at the sensing rate, more than 100,000
extends: ../../scenarios/ch5_reputation.yaml
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 1.0e+9, eta_zeta: 10.0, eta_sigma: 0.1,
          dwell_time: 2.4, first_update: 120.0}
