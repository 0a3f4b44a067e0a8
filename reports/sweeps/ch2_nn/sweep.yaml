# The resolved spec of sweep 'ch2_nn', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_nn.yaml
base_file: /work/main/scenarios/ch2_sync_nn.yaml
base_digest: 4035006556f88c7684b3fb316b8ccb8d437f1ae5d3cf4b51fee31986287f0bfd
spec:
  schema_version: 1
  name: ch2_nn
  description: 'Seed Sec. 2.4 gain tuning of the NN-adaptive law (after [1]): random
    search over lambda, c, F, kappa, hidden units; cost J on [2, 10] s; effort bound
    |u| <= [500, 150] N m on [0.2, 10] s.

    '
  base: /work/main/scenarios/ch2_sync_nn.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    lam:
      low: 2.0
      high: 1000.0
      scale: log
    c:
      low: 10.0
      high: 60.0
      scale: linear
    F:
      low: 0.1
      high: 200.0
      scale: log
    kappa:
      low: 0.0001
      high: 0.2
      scale: log
    hidden:
      values:
      - 6.0
      - 8.0
      - 10.0
      - 12.0
      - 16.0
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
