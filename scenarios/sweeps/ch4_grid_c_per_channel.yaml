# Beyond the seed: Table 4-3 (c)'s grid for the per-channel kappa rule (its Sec. 4.6 idea,
# docs/delays.md). As for (c) of the seed (Klotz 2015, Sec. 4.5): every k in {0.1, ..., 30}
# and lambda in {0.1, ..., 15} with every kappa1 in {0.01, ..., 0.99}: 4,455,000 runs on the
# Sec. 4.5 arms (../ch4_delay_arms_c_per_channel.yaml); least J over [0, 20] s.
#   the full grid, on a Ray cluster (about 136 CPU-hours; README, Gain tuning):
#     mjsync sweep scenarios/sweeps/ch4_grid_c_per_channel.yaml --backend ray --address HOST:6379
#   on one machine, by successive refinement (a few thousand runs, minutes):
#     mjsync sweep scenarios/sweeps/ch4_grid_c_per_channel.yaml --refine \
#       --out runs/sweeps/ch4_refine_c_per_channel
schema_version: 1
name: ch4_grid_c_per_channel
description: >
  Table 4-3 (c)'s k x lambda x kappa1 grid with kappa2 spread over the channels by their delay
  estimates (kappa_rule per_channel).
base: ../ch4_delay_arms_c_per_channel.yaml
sampler: grid
gains:
  k: {low: 0.1, high: 30, num: 300}
  lam: {low: 0.1, high: 15, num: 150}
  kappa1: {low: 0.01, high: 0.99, num: 99}
cost: J
