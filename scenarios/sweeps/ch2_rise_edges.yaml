# A probe of the edges of the first RISE sweep's ranges (reports/sweeps/ch2_rise_first/; the
# ranges of scenarios/sweeps/ch2_rise.yaml were widened after it). Its best sample, #2931
# (scenarios/ch2_sync_rise_tuned.yaml: k = 51.5, alpha1 = 4.01, alpha2 = 14.3, chi = 392), lies
# near the tops of the alpha2 (15) and chi (400) ranges. This grid keeps k and alpha1 at #2931's
# values (from the base) and crosses alpha2 and chi past those tops, to show how much J a wider
# random search could still find there. Not part of the seed's protocol.
#   mjsync sweep scenarios/sweeps/ch2_rise_edges.yaml --out reports/sweeps/ch2_rise_edges
schema_version: 1
name: ch2_rise_edges
description: >
  Grid over alpha2 and chi past the tops of the RISE sweep's ranges, k and alpha1 held at the
  sweep's best (#2931); cost J on [2, 10] s; effort bound |u| <= [500, 150] N m on [0.2, 10] s.
base: ../ch2_sync_rise_tuned.yaml
seed: 2015
sampler: grid
budget: 36
gains:
  alpha2: {values: [10, 14.280203954514972, 20, 30, 45, 70]}
  chi: {values: [200, 391.8458351776643, 600, 900, 1400, 2000]}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
