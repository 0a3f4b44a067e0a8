# bad input: a dwell time shorter than the control period (the weights change on control steps)
# exit: 2
# error: {file}:7: controller.gains: dwell_time: 0.0001 s is shorter than the control period 0.001 s (the weights change only on control steps)
extends: ../../scenarios/ch5_reputation.yaml
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          dwell_time: 0.0001, first_update: 120.0}
