# The resolved spec of sweep 'ch2_rise_edges', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_rise_edges.yaml
base_file: /work/main/scenarios/ch2_sync_rise_tuned.yaml
base_digest: 221e059ef1d1e78aee00c4c568e20a9b079d7d8edee56832ef14e90270a3fb1e
spec:
  schema_version: 1
  name: ch2_rise_edges
  description: 'Grid over alpha2 and chi past the tops of the RISE sweep''s ranges,
    k and alpha1 held at the sweep''s best (#2931); cost J on [2, 10] s; effort bound
    |u| <= [500, 150] N m on [0.2, 10] s.

    '
  base: /work/main/scenarios/ch2_sync_rise_tuned.yaml
  seed: 2015
  sampler: grid
  budget: 36
  gains:
    alpha2:
      values:
      - 10.0
      - 14.280203954514972
      - 20.0
      - 30.0
      - 45.0
      - 70.0
    chi:
      values:
      - 200.0
      - 391.8458351776643
      - 600.0
      - 900.0
      - 1400.0
      - 2000.0
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
