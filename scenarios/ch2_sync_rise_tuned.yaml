# Chapter 2, Sec. 2.4 of the seed: ch2_sync_rise.yaml with the gains of the best feasible sample of
# the RISE gain sweep (scenarios/sweeps/ch2_rise.yaml, the seed's protocol: random search, cost
# J (2-37) on [2, 10] s, |u| <= [500, 150] N m on [0.2, 10] s), sample #2402, best of all 10,000
# samples; records in reports/sweeps/ch2_rise/ (the first sweep, over narrower ranges, is kept in
# reports/sweeps/ch2_rise_first/: its best, #2931, had J = 0.0256).
# Run:  mjsync run ch2_sync_rise_tuned
schema_version: 1
extends: ch2_sync_rise.yaml
name: ch2_sync_rise_tuned
description: >
  Seed Sec. 2.4 with the RISE gains found by the random-search sweep (sample #2402).
controller:
  type: rise
  gains: {k: 57.07002585065746, alpha1: 3.3670337786918947, alpha2: 174.33941586324391, chi: 231.06895593867006}
checks:
  - {metric: max_abs_u, max: [500, 150]}         # the seed's effort bound
  - {metric: J, max: 0.10}                       # the issue's tuning target; measured 0.01099
  - {metric: final_tracking_error, max: 0.007}   # measured 0.004665
