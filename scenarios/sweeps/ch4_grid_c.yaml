# Table 4-3 (c) of the seed (Klotz 2015, Sec. 4.5): every k in {0.1, ..., 30} and lambda in
# {0.1, ..., 15} with every kappa1 in {0.01, 0.02, ..., 0.99} (kappa2 = 1 - kappa1): 4,455,000
# runs of the delayed PD law on the Sec. 4.5 arms (../ch4_delay_arms_c.yaml); least J over
# [0, 20] s. The seed's optimum: k = 30, lambda = 15, kappa1 = 0.71.
#   the full grid, on a Ray cluster (about 136 CPU-hours; README, Gain tuning):
#     mjsync sweep scenarios/sweeps/ch4_grid_c.yaml --backend ray --address HOST:6379
#   on one machine, by successive refinement (a few thousand runs, minutes):
#     mjsync sweep scenarios/sweeps/ch4_grid_c.yaml --refine --out runs/sweeps/ch4_refine_c
schema_version: 1
name: ch4_grid_c
description: >
  Seed Table 4-3 (c): the full k x lambda x kappa1 grid, a mixture of feedback without and with
  self-delay.
base: ../ch4_delay_arms_c.yaml
sampler: grid
gains:
  k: {low: 0.1, high: 30, num: 300}
  lam: {low: 0.1, high: 15, num: 150}
  kappa1: {low: 0.01, high: 0.99, num: 99}
cost: J
