# Chapter 4, Sec. 4.5 of the seed (Klotz 2015): four two-link arms (Table 2-1) synchronize to a
# leader through heterogeneous, time-varying channel delays (Table 4-2) under the delayed PD law
# (4-4), despite the disturbances of Table 4-1; (a) feedback without self-delay (kappa1 = 1),
# the gains of Table 4-3. Run:  mjsync run ch4_delay_arms_a      (variants: _b, _c)
schema_version: 1
name: ch4_delay_arms_a
description: >
  Seed Sec. 4.5, Fig. 4-4: delayed PD with feedback without self-delay only (kappa1 = 1),
  k = 30, lambda = 15 (Table 4-3).
seed: 1
time: {duration: 20.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: two_link_arm}                       # models/two_link_arm.xml, Table 2-1 parameters
agents:                                           # the seed's q_i(0); q_i'(0) = 0
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}, q0: [-0.5, 5.0]}
  - {name: f2, params: {p1: 3.5, p2: 0.20, p3: 0.25, fd1: 5.1, fd2: 1.3}, q0: [0.0, 1.0]}
  - {name: f3, params: {p1: 3.2, p2: 0.18, p3: 0.23, fd1: 5.2, fd2: 1.0}, q0: [0.5, 0.0]}
  - {name: f4, params: {p1: 3.0, p2: 0.17, p3: 0.21, fd1: 5.4, fd2: 1.2}, q0: [-1.0, 0.75]}
leaders:
  - {name: L, trajectory: {expr: ["sin(t)", "0.5*cos(t)"]}}
network:                                          # Fig. 4-3, the channels of Table 4-2
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4]]
  pins: {f1: {L: 1.0}}                            # b_1 = 1
  weights: {a: 1.0}
disturbance:
  # Table 4-1. Chapter 4 writes M q'' + C q' + F q' = u + d (4-1); this schema's expressions
  # enter M q'' + ... + d = u, so they are written with the opposite sign.
  f1: {expr: ["-1.0*sin(1.0*t)", "-0.5*sin(4.0*t)"]}
  f2: {expr: ["-2.0*sin(2.0*t)", "-0.2*sin(3.0*t)"]}
  f3: {expr: ["-1.5*sin(3.0*t)", "-0.7*sin(1.0*t)"]}
  f4: {expr: ["-0.5*sin(5.0*t)", "-0.9*sin(2.0*t)"]}
comms:
  # Table 4-2: tau_ji = alpha_ji + beta_ji rand(-1, 1), drawn anew every control step from the
  # link's seeded stream; the receiver's constant estimate tau_hat_ji
  links:
    - {from: L,  to: f1, channel: {model: jitter, alpha: 0.01,  beta: 0.002, estimate: 0.011}}
    - {from: f1, to: f2, channel: {model: jitter, alpha: 0.04,  beta: 0.01,  estimate: 0.041}}
    - {from: f1, to: f3, channel: {model: jitter, alpha: 0.025, beta: 0.009, estimate: 0.028}}
    - {from: f2, to: f1, channel: {model: jitter, alpha: 0.02,  beta: 0.005, estimate: 0.018}}
    - {from: f2, to: f3, channel: {model: jitter, alpha: 0.035, beta: 0.006, estimate: 0.032}}
    - {from: f3, to: f1, channel: {model: jitter, alpha: 0.03,  beta: 0.002, estimate: 0.032}}
    - {from: f3, to: f2, channel: {model: jitter, alpha: 0.01,  beta: 0.005, estimate: 0.012}}
    - {from: f3, to: f4, channel: {model: jitter, alpha: 0.045, beta: 0.003, estimate: 0.048}}
    - {from: f4, to: f3, channel: {model: jitter, alpha: 0.03,  beta: 0.008, estimate: 0.034}}
controller:
  type: delayed_pd
  gains: {k: 30, lam: 15, kappa1: 1}              # Table 4-3 (a)
metrics:
  J: {window: [0, 20]}                            # Sec. 4.5: sum_i sum_j rms(q_L,j - q_i,j)
  final_tracking_error: {window: [19, 20]}
checks:
  - {metric: J, max: 1.6}                         # measured 1.465 (README, Chapter 4)
record: {rate_hz: 50}
