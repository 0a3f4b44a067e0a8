# Chapter 2, Sec. 2.4 of the seed: ch2_sync_rise.yaml with the gains of the best feasible sample
# of the first RISE gain sweep (the seed's protocol: 10,000 random samples, cost J (2-37) on
# [2, 10] s, |u| <= [500, 150] N m on [0.2, 10] s), sample #2931. Its records and the ranges it
# ran with are in reports/sweeps/ch2_rise_first/ (superseded by the wider ranges of
# scenarios/sweeps/ch2_rise.yaml, whose results go to reports/sweeps/ch2_rise/).
# Run:  mjsync run ch2_sync_rise_tuned
schema_version: 1
extends: ch2_sync_rise.yaml
name: ch2_sync_rise_tuned
description: >
  Seed Sec. 2.4 with the RISE gains found by the random-search sweep (sample #2931).
controller:
  type: rise
  gains: {k: 51.54869850287123, alpha1: 4.00987029502965, alpha2: 14.280203954514972, chi: 391.8458351776643}
checks:
  - {metric: J, max: 0.10}                       # the tuning target at dt = 1 ms; measured 0.0256
  - {metric: final_tracking_error, max: 0.03}    # measured 0.0144
  - {metric: max_abs_u, max: [500, 150]}         # the seed's effort bound
