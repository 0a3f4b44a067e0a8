# Chapter 4, Sec. 4.2.2 of the seed (Klotz 2015): the motivating example. Two double integrators
# m_i q_i'' = u_i (Fig. 4-1: L -> 1, 1 <-> 2) under the delayed PD law (4-4), delays
# tau_12 = tau_21 = 0.2 s, tau_L1 = 0, (a) only feedback without self-delay (kappa1 = 1).
# Run:  mjsync run ch4_example_a          (variants: ch4_example_{b,c}{,_tau05}.yaml)
schema_version: 1
name: ch4_example_a
description: >
  Seed Sec. 4.2.2, Fig. 4-2a: two point masses follow q_L = t through 0.2 s channel delays with
  feedback without self-delay only (kappa1 = 1): bounded, nonzero tracking error.
seed: 1
# the seed gives no duration; 20 s lets each claim settle. 1 ms steps (the delays are 200 steps).
time: {duration: 20.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: point_mass}                         # models/point_mass.xml
agents:
  # m_1 = m_2 = 3 kg (assumed: the seed gives no masses; with 1 kg, exact self-delay is unstable
  # at tau = 0.2 already, against the seed; docs/delays.md)
  - {name: f1, params: {mass: 3.0}, q0: [1.0], qd0: [0.0]}
  - {name: f2, params: {mass: 3.0}, q0: [2.0], qd0: [-3.0]}
leaders:
  - {name: L, trajectory: {expr: ["t"]}}
network:
  edges: [[f1, f2]]                               # a_12 = a_21 = 1
  pins: {f1: {L: 1.0}}                            # b_1 = 1
  weights: {a: 1.0}
comms:
  default: {model: constant, tau: 0.2}            # tau_12 = tau_21 = 0.2 s (estimate: exact)
  links:
    - {from: L, to: f1, channel: {model: ideal}}  # tau_L1 = 0
controller:
  type: delayed_pd
  gains: {k: 10, lam: 1, kappa1: 1}
divergence:
  max_abs_state: 1000.0                           # q_L reaches 20 m; diverging runs pass 1e3
metrics:
  J: {window: [0, 20]}
  final_tracking_error: {window: [19, 20]}
checks:
  - {metric: final_tracking_error, min: 1.0e-3, max: 1.0}   # bounded, not converged
record: {rate_hz: 50}
