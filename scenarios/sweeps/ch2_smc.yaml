# Gain tuning of the sliding-mode comparison law after [2, Sec. IV]
# (mjsync/controllers/sliding_mode.py, a reconstruction) on the Sec. 2.4 experiment
# (../ch2_sync_smc.yaml) by the seed's protocol (Klotz 2015, Sec. 2.4): 10,000 random samples;
# reject unless |u| <= [500, 150] N m entry-wise for t in [0.2, 10] s; minimize J (2-37).
#   mjsync sweep scenarios/sweeps/ch2_smc.yaml --budget 20
schema_version: 1
name: ch2_smc
description: >
  Seed Sec. 2.4 gain tuning of the sliding-mode law (after [2, Sec. IV]): random search over
  alpha, beta, K, beta_s; cost J on [2, 10] s; effort bound |u| <= [500, 150] N m on [0.2, 10] s.
base: ../ch2_sync_smc.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  # alpha, the position-consensus gain in q_r' = v + alpha e, log-uniform. Two first runs put
  # their best samples against the top: over [1, 30] (581 samples) all of the best 8 had alpha
  # 26-29, over [1, 100] (832 samples) 90-99. The range now reaches 1000: on s = 0 the error
  # decays at alpha (d_i + b_i) per second, which passes the 1 kHz control rate near
  # alpha = 170 on f1 (d_1 + b_1 = 6); what that breaks, the protocol rejects.
  alpha: {low: 1, high: 1000, scale: log}
  # beta, the leader-velocity estimator gain: must exceed sup ||q_L''||_inf = 9 rad/s^2.
  beta: {low: 9.5, high: 30, scale: linear}
  # K, the linear gain on s, log-uniform. The same first runs had their best at K = 12 against
  # a bottom of 10, then at K = 1.1-5 against a bottom of 1 (the law tends to pure switching,
  # u = -beta_s sgn(s)), so the bottom is now 0.01 (K = 0 is not a gain of this law: K > 0).
  # The 1 ms step allows K up to ~350 on the arms' smallest inertia; the effort bound on joint 2
  # (150 N m) binds much earlier.
  K: {low: 0.01, high: 300, scale: log}
  # beta_s, the switching gain on sgn(s): 0 (no switching) to 150 (the joint-2 bound).
  beta_s: {low: 0, high: 150, scale: linear}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
