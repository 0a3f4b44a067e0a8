# bad input: the first weight update sooner after t = 0 than the dwell time
# exit: 2
# error: {file}:7: controller.gains: first_update: 1 s is less than the dwell time 2.4 s after t = 0 (the weights are set at t = 0)
extends: ../../scenarios/ch5_reputation.yaml
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          dwell_time: 2.4, first_update: 1.0}
