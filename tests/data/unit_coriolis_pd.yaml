# Test fixture (until Chapter 5's scenarios): the four agents of the seed's Table 5-1 (Sec. 5.6)
# on the directed graph assumed for Fig. 5-1 (1 hears 3, 4; 2 hears 1, 4; 3 hears 2, 4; 4 hears
# 1, 2, 3; a_ij = 1/|N_i|; only agent 1 hears the leader, b_1 = 3), the control (5-2)-(5-4) with
# accurate broadcasts (k = 60, lambda = 20: the delayed PD law with kappa1 = 1 on ideal
# channels), for the suite that runs every plant through the loop (tests/test_plants.py).
schema_version: 1
name: test_unit_coriolis_pd
seed: 5
time: {duration: 10.0, dt: 0.0002, control_every: 5}
plant: {kind: unit_coriolis}
agents:
  - {name: f1, params: {kappa: 0.3, v1: 5.0, v2: 1.0}}
  - {name: f2, params: {kappa: 0.7, v1: 5.5, v2: 0.5}}
  - {name: f3, params: {kappa: 0.5, v1: 4.5, v2: 0.7}}
  - {name: f4, params: {kappa: 0.9, v1: 4.0, v2: 1.2}}
leaders:
  - {name: L, trajectory: {expr: ["sin(t)", "0.5*cos(t)"]}}
network:
  directed: true
  # a_ij = 1: the delayed PD law divides by |N_i|, which makes the seed's a_ij(0) = 1/|N_i|
  edges: [[f3, f1], [f4, f1], [f1, f2], [f4, f2], [f2, f3], [f4, f3], [f1, f4], [f2, f4], [f3, f4]]
  pins: {f1: {L: 3.0}}
controller:
  type: delayed_pd
  gains: {k: 60, lam: 20, kappa1: 1.0, kappa2: 0.0}
checks:
  - {metric: final_tracking_error, max: 0.05}
