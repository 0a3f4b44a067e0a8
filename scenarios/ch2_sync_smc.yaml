# Chapter 2, Sec. 2.4 of the seed: the same network as ch2_sync_rise.yaml under the
# sliding-mode comparison law after [2, Sec. IV] (Mei & Ren 2011; a reconstruction, see
# mjsync/controllers/sliding_mode.py). Run:  mjsync run ch2_sync_smc
schema_version: 1
extends: ch2_sync_rise.yaml
name: ch2_sync_smc
description: >
  Seed Sec. 2.4 comparison: distributed sliding-mode synchronization (after [2, Sec. IV]) of the
  four Table 2-1 arms; hand-tuned gains (the seed's 10,000-sample tuning is a separate sweep).
controller:
  type: sliding_mode
  # hand-tuned in a few runs; beta > sup ||q_L''||_inf = 9 for the velocity estimator
  gains: {alpha: 10, beta: 12, K: 100, beta_s: 40}
checks:
  - {metric: final_tracking_error, max: 0.05}     # measured 0.025 (README)
  - {metric: max_abs_u, max: [500, 150]}
