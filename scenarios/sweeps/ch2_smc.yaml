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
  # alpha, the position-consensus gain in q_r' = v + alpha e, log-uniform. A first run over
  # [1, 30] put its best samples against the top (alpha 26-29 for all of the best 8 of 581), so
  # the range reaches 100: on s = 0 the error decays at alpha (d_i + b_i) <= 600 1/s, still
  # below the 1 ms control step's limit; the effort bound rejects what is too stiff.
  alpha: {low: 1, high: 100, scale: log}
  # beta, the leader-velocity estimator gain: must exceed sup ||q_L''||_inf = 9 rad/s^2.
  beta: {low: 9.5, high: 30, scale: linear}
  # K, the linear gain on s: K (d_i + b_i)-free, so the 1 ms step allows K up to ~350 on the
  # arms' smallest inertia; the effort bound on joint 2 (150 N m) binds much earlier.
  # The same first run had its best at K = 12 against the old bottom 10, so it reaches 1.
  K: {low: 1, high: 300, scale: log}
  # beta_s, the switching gain on sgn(s): 0 (no switching) to 150 (the joint-2 bound).
  beta_s: {low: 0, high: 150, scale: linear}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
