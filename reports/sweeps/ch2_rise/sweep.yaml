# The resolved spec of sweep 'ch2_rise', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_rise.yaml
base_file: /work/main/scenarios/ch2_sync_rise.yaml
base_digest: 44117ca9962e0bb74024496afb989bfd22c50ce5da6c133337bc316a47d12abc
spec:
  schema_version: 1
  name: ch2_rise
  description: 'Seed Sec. 2.4 gain tuning of the RISE controller of ch2_sync_rise:
    random search over k, alpha1, alpha2, chi; cost J on [2, 10] s; effort bound |u|
    <= [500, 150] N m on [0.2, 10] s.

    '
  base: /work/main/scenarios/ch2_sync_rise.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    k:
      low: 5.0
      high: 70.0
      scale: linear
    alpha1:
      low: 0.6
      high: 15.0
      scale: log
    alpha2:
      low: 0.6
      high: 300.0
      scale: log
    chi:
      low: 0.0
      high: 2000.0
      scale: linear
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
