# bad input: the reputation law without sensing (its trust needs measurements)
# exit: 2
# error: {file}: sensing: the reputation controller needs sensing
extends: ../../scenarios/ch4_example_a.yaml
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          dwell_time: 2.4, first_update: 120.0}
