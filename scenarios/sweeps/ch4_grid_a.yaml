# Table 4-3 (a) of the seed (Klotz 2015, Sec. 4.5): every k in {0.1, 0.2, ..., 30} with every
# lambda in {0.1, 0.2, ..., 15} (45,000 runs) of the delayed PD law with feedback without
# self-delay only (kappa1 = 1) on the Sec. 4.5 arms (../ch4_delay_arms_a.yaml); least J over
# [0, 20] s. The seed's optimum: k = 30, lambda = 15.
#   mjsync sweep scenarios/sweeps/ch4_grid_a.yaml        (resumable: --resume)
schema_version: 1
name: ch4_grid_a
description: >
  Seed Table 4-3 (a): the full k x lambda grid, feedback without self-delay (kappa1 = 1).
base: ../ch4_delay_arms_a.yaml
sampler: grid
gains:
  k: {low: 0.1, high: 30, num: 300}
  lam: {low: 0.1, high: 15, num: 150}
cost: J
