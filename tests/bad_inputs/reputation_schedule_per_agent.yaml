# bad input: one follower with its own dwell time (the round robin needs one schedule)
# exit: 2
# error: {file}:9: controller.per_agent: dwell_time: one value for every follower (the round robin of the updates), got 2.4 and 5.0
extends: ../../scenarios/ch5_reputation.yaml
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          dwell_time: 2.4, first_update: 120.0}
  per_agent:
    f3: {dwell_time: 5.0}
