# Chapter 2, Sec. 2.4 of the seed: the same network as ch2_sync_rise.yaml under the
# neural-network adaptive comparison law after [1] (Chen & Lewis 2011; a reconstruction, see
# mjsync/controllers/nn_adaptive.py). Run:  mjsync run ch2_sync_nn
schema_version: 1
extends: ch2_sync_rise.yaml
name: ch2_sync_nn
description: >
  Seed Sec. 2.4 comparison: NN-adaptive synchronization (after [1]) of the four Table 2-1 arms;
  hand-tuned gains (the seed's 10,000-sample tuning is a separate sweep). Bounded, not
  asymptotic: a residual error remains.
controller:
  type: nn_adaptive
  # hand-tuned in a few runs. c above ~52 makes f1 (degree d_1 + b_1 = 6) oscillate at dt = 1 ms
  # (the velocity feedback c (d_i + b_i) against the arm's smallest inertia).
  gains: {lam: 15, c: 50, F: 50, kappa: 0.01, hidden: 8, activation: tanh}
checks:
  - {metric: final_tracking_error, max: 0.1}      # measured 0.067 (README)
  - {metric: max_abs_u, max: [500, 150]}
