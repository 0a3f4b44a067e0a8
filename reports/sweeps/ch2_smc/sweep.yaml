# The resolved spec of sweep 'ch2_smc', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_smc.yaml
base_file: /work/main/scenarios/ch2_sync_smc.yaml
base_digest: 39374cbf42d3ad99f70eb0e1c2abb2ccce00b9ad55656a416e6481322739db2c
spec:
  schema_version: 1
  name: ch2_smc
  description: 'Seed Sec. 2.4 gain tuning of the sliding-mode law (after [2, Sec.
    IV]): random search over alpha, beta, K, beta_s; cost J on [2, 10] s; effort bound
    |u| <= [500, 150] N m on [0.2, 10] s.

    '
  base: /work/main/scenarios/ch2_sync_smc.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    alpha:
      low: 1.0
      high: 1000.0
      scale: log
    beta:
      low: 9.5
      high: 30.0
      scale: linear
    K:
      low: 0.01
      high: 300.0
      scale: log
    beta_s:
      low: 0.0
      high: 150.0
      scale: linear
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
