# Gain tuning of the NN-adaptive comparison law after [1] (mjsync/controllers/nn_adaptive.py, a
# reconstruction) on the Sec. 2.4 experiment (../ch2_sync_nn.yaml) by the seed's protocol
# (Klotz 2015, Sec. 2.4): 10,000 random samples; reject unless |u| <= [500, 150] N m entry-wise
# for t in [0.2, 10] s; minimize J (2-37) over [2, 10] s.
#   mjsync sweep scenarios/sweeps/ch2_nn.yaml --budget 20
schema_version: 1
name: ch2_nn
description: >
  Seed Sec. 2.4 gain tuning of the NN-adaptive law (after [1]): random search over lambda, c,
  F, kappa, hidden units; cost J on [2, 10] s; effort bound |u| <= [500, 150] N m on [0.2, 10] s.
base: ../ch2_sync_nn.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  # lambda of r = e' + lambda e: the facts' typical 5-10 widened to 2-1000, log-uniform. The
  # hand tuning found lambda = 15 better than 10; a first run over 2-50 had its best 6 of 209
  # samples at 24-46, a second over 2-200 its best 8 of 1,120 at 88-198: against the tops. The
  # position gain c lambda (d_i + b_i) passes the 1 ms step's limit inside this range (near
  # lambda = 300-400 for c = 35 on f1); what that breaks, the protocol rejects.
  lam: {low: 2, high: 1000, scale: log}
  # c, the gain on r: the facts' typical range is 20-100, but c above ~52 oscillates at the
  # 1 ms control step on f1 (velocity feedback c (d_1 + b_1) = 6 c against the arm's smallest
  # inertia; c = 55 diverged at t = 0.04 s). The top is kept at 60 so that the edge is sampled.
  c: {low: 10, high: 60, scale: linear}
  # F, the adaptation gain (typical 10-50), and kappa, the sigma-modification (0.01-0.1), both
  # log-uniform and widened on both sides: the second run's best samples had F = 2.6-11 and
  # kappa = 0.001-0.08 (against the old bottoms 2 and 0.001), so F reaches down to 0.1 (the
  # adaptation all but off) and kappa to 1e-4.
  F: {low: 0.1, high: 200, scale: log}
  kappa: {low: 0.0001, high: 0.2, scale: log}
  # hidden units: the facts' 6-10, and 12 and 16 (the first run's best had 10, the top)
  hidden: {values: [6, 8, 10, 12, 16]}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
