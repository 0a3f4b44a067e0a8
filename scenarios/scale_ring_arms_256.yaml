# Beyond the seed: 256 two-link arms on a ring with random chords, one follower pinned to a
# virtual leader, decentralized RISE (2-13), (2-14). The arms are the seed's robot 1 of
# Table 2-1 with every parameter spread by up to +-20 % (seeded). It shows the loop's cost at
# scale (benchmarks/bench_loop.py) and what one pin can do for 256 followers.
#
# One pin bounds the network's slowest mode: lambda_min(L_F + B) <= b / N, and here it is
# 0.003 (ring + 64 chords, b = 4). With the Sec. 2.4 leader (2 sin 2t, cos 3t) and the seed's
# gains the errors stay near 2 rad for 10 s (the leader is 10x faster than the network can
# follow), and the Table 2-1 disturbance, the same on every arm, drives exactly that slow
# common mode (errors 0.2-0.7 rad after 30 s). So this scenario has a leader 10x slower and no
# disturbance. The gains were hand-tuned on six lanes of 30 s: alpha1 large (the slow mode's
# stiffness is (k + 1) alpha1 lambda_min against the arms' friction), k at 35 (the velocity
# feedback (k + 1)(d_i + b_i) against the smallest inertia at the 1 ms step; k = 50 oscillates),
# alpha2 and chi small (chi = 20 with alpha2 = 5 diverged at t = 18.8 s).
# Run:  mjsync run scale_ring_arms_256
schema_version: 1
name: scale_ring_arms_256
description: >
  256 heterogeneous two-link arms on a ring with 64 random chords, one pinned follower,
  decentralized RISE, a slow leader; no disturbance (see the file's header).
seed: 7
time: {duration: 30.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: two_link_arm}
agents:                                   # f1 .. f256, q_i(0) = q_i'(0) = 0
  count: 256
  params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}
  spread: {p1: 0.2, p2: 0.2, p3: 0.2, fd1: 0.2, fd2: 0.2}
leaders:
  - {name: L, trajectory: {expr: ["0.5*sin(0.2*t)", "0.5*cos(0.2*t)"]}}
network:
  generator: {kind: ring, neighbours: 1, chords: 64}
  pins: {f1: {L: 4.0}}
  weights: {a: 1.0}
controller:
  type: rise
  gains: {k: 35, alpha1: 30, alpha2: 0.6, chi: 2}
metrics:
  J: {window: [20, 30]}
record: {rate_hz: 10, every: 20}           # outputs at 50 Hz: 256 arms x 30 s at 1 kHz is 600 MB
checks:
  - {metric: final_tracking_error, max: 0.05}
  - {metric: max_abs_u, max: [500, 150]}
