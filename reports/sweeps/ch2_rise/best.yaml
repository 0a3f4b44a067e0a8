# Best feasible sample of gain sweep 'ch2_rise' (scenarios/sweeps/ch2_rise.yaml):
# sample 2402 of 10000 (random, seed 2015), J = 0.0109865 (minimized)
# gains k = 57.07, alpha1 = 3.36703, alpha2 = 174.339, chi = 231.069
# Written by `mjsync sweep`; otherwise the base scenario scenarios/ch2_sync_rise.yaml.
# Chapter 2, Sec. 2.4 of the seed (Klotz 2015): four heterogeneous two-link arms synchronize to a
# virtual leader under the decentralized RISE law (2-13), (2-14), despite the disturbances of
# Table 2-1. Run:  mjsync run scenarios/ch2_sync_rise.yaml
schema_version: 1
name: ch2_sync_rise
description: >
  Seed Sec. 2.4: leader-follower synchronization of four two-link arms (Table 2-1) with the
  decentralized RISE controller; hand-tuned gains (the seed's 10,000-sample tuning is issue 3).
seed: 1
time: {duration: 10.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: two_link_arm}                       # models/two_link_arm.xml, Table 2-1 parameters
agents:                                           # q_i(0) = q_i'(0) = 0 (assumed: not in the seed)
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}, q0: [0, 0]}
  - {name: f2, params: {p1: 3.5, p2: 0.20, p3: 0.25, fd1: 5.1, fd2: 1.3}, q0: [0, 0]}
  - {name: f3, params: {p1: 3.2, p2: 0.18, p3: 0.23, fd1: 5.2, fd2: 1.0}, q0: [0, 0]}
  - {name: f4, params: {p1: 3.0, p2: 0.17, p3: 0.21, fd1: 5.4, fd2: 1.2}, q0: [0, 0]}
leaders:
  - {name: L, trajectory: {expr: ["2*sin(2*t)", "cos(3*t)"]}}
network:
  # assumed: Fig. 2-1 is not in the text; the Fig. 4-3 graph of Table 4-2 (leader -> f1;
  # undirected f1-f2, f1-f3, f2-f3, f3-f4), a_ij = 1 and b_1 = 4 as in the seed's tuning.
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4]]
  pins: {f1: {L: 4.0}}
  weights: {a: 1.0}
disturbance:                                      # d_i = [a_i sin(b_i t), c_i sin(d_i t)], Table 2-1
  f1: {expr: ["2*sin(1*t)", "1*sin(4*t)"]}
  f2: {expr: ["4*sin(2*t)", "3*sin(3*t)"]}
  f3: {expr: ["3*sin(3*t)", "4*sin(1*t)"]}
  f4: {expr: ["5*sin(5*t)", "2*sin(2*t)"]}
comms: {default: {model: ideal}}
controller:
  type: rise
  # hand-tuned (a few dozen runs; the seed's 10,000-sample search is a separate sweep). k is
  # bounded by the explicit 1 ms control step: k >~ 55 oscillates (see README, reproduction notes).
  gains: {k: 57.07002585065746, alpha1: 3.3670337786918947, alpha2: 174.33941586324391, chi: 231.06895593867006}
metrics:
  J: {window: [2, 10]}                            # (2-37)
  max_u_norm: {window: [0.2, 10]}                 # Table 2-2
  max_abs_u: {window: [0.2, 10]}                  # effort bound |u| <= [500, 150] of Sec. 2.4
  final_tracking_error: {window: [9, 10]}
checks:
  - {metric: final_tracking_error, max: 0.05}     # measured 0.036 (README)
  - {metric: max_abs_u, max: [500, 150]}
record: {rate_hz: 50}
