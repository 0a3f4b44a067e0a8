# Chapter 5, Sec. 5.6 (Figs. 5-2..5-5, Table 5-2): four agents (5-1) with Table 5-1's
# parameters track the leader under trust and reputation weighted consensus (5-2)-(5-7). Each
# agent broadcasts its own estimate x_hat_i = x_i + Delta x_i; agent 4's localization fails at
# t = 60 s (a 90 m offset swinging 30 m at 7 rad/s). From t = 120 s the agents update their
# edge weights from their reputations, staggered by tau_d = 2.4 s (Sec. 5.5's dwell time:
# `mjsync analyze ch5_reputation`): agent 1 at 120 s, agent 2 at 122.4 s, agent 3 at 124.8 s,
# agent 4 at 127.2 s, once each ("the first update occurs at 120 s and the agents' updates are
# staggered in time in intervals of tau_d"; this reading gives the seed's J(160, 180): 4.29
# against 4.30). ch5_reputation_repeated.yaml goes on updating, round robin, to the end.
# Run:  mjsync run ch5_reputation
#
# Assumed where the seed is silent (docs/reputation.md): Fig. 5-1's graph (1 hears 3, 4; 2 hears
# 1, 4; 3 hears 2, 4; 4 hears 1, 2, 3; only 1 hears the leader), the agents' initial states (at
# rest at the origin) and the velocity error of the fault's switch (no impulse at t = 60 s).
#
# Time step, chosen by measurement: after the fault the control is tens of thousands on unit
# masses and meets the quadratic kappa terms of (5-1); semi-implicit Euler at 1 ms diverges right
# after t = 60 s, at 0.2 ms it holds (docs/reputation.md, "The time step"). The law runs every
# physics step's fifth (1 ms), as the sensors' 20 Hz ticks need.
schema_version: 1
name: ch5_reputation
description: >
  Seed Sec. 5.6: trust (5-5) from intermittent sensing, reputation (5-6), edge weights (5-7)
  updated round robin every tau_d = 2.4 s from t = 120 s; agent 4's broadcast fails at 60 s.
seed: 5
time: {duration: 180.0, dt: 0.0002, control_every: 5}
plant: {kind: unit_coriolis}
agents:                                            # Table 5-1
  - {name: f1, params: {kappa: 0.3, v1: 5.0, v2: 1.0}}
  - {name: f2, params: {kappa: 0.7, v1: 5.5, v2: 0.5}}
  - {name: f3, params: {kappa: 0.5, v1: 4.5, v2: 0.7}}
  - {name: f4, params: {kappa: 0.9, v1: 4.0, v2: 1.2}}
leaders:
  - {name: L, trajectory: {expr: ["sin(t)", "0.5*cos(t)"]}}
network:
  directed: true
  # the law sets a_ij(0) = 1/|N_i| by (5-7) and writes the weights from then on
  edges: [[f3, f1], [f4, f1], [f1, f2], [f4, f2], [f2, f3], [f4, f3], [f1, f4], [f2, f4], [f3, f4]]
  pins: {f1: {L: 3.0}}                             # b_1 = 3
localization:                                      # Delta x_i (Sec. 5.6)
  f1: {error: [1, 1]}
  f2: {error: [-1, -1]}
  f3: {error: [0.5, "sin(t)"]}
  f4: {error: ["-0.5 + step(t - 60)*(90.5 + 30*sin(7*t))",
               "-0.5 + step(t - 60)*(90.5 + 30*sin(7*t))"]}
sensing: {rate_hz: 20, probability: 0.5}           # one neighbour, uniformly, at half the ticks
controller:
  type: reputation
  gains:
    k: 60
    lam: 20
    s: 1.0
    t_bar: 10.0
    eta_zeta: 10.0
    eta_sigma: 0.1
    reputation: weighted                           # (5-6)
    dwell_time: 2.4                                # tau_d, Sec. 5.6
    first_update: 120.0
    rounds: 1                                      # each agent updates once (see above)
metrics:
  J_40_60: {metric: error_norm_rms, window: [40, 60], agents: [f1, f2, f3]}
  J_100_120: {metric: error_norm_rms, window: [100, 120], agents: [f1, f2, f3]}
  J_160_180: {metric: error_norm_rms, window: [160, 180], agents: [f1, f2, f3]}
record: {every: 10}                                # trajectory and series at 100 Hz
checks:                                            # measured 3.682 / 42.19 / 4.290
  - {metric: J_40_60, max: 3.9}                    # about sum_i ||Delta x_i||: 3.69
  - {metric: J_100_120, relative_to: J_40_60, min: 1.5}   # the fault hurts
  - {metric: J_160_180, relative_to: J_40_60, max: 1.2}   # the weighted consensus recovers
