# Chapter 2, Sec. 2.4 of the seed: ch2_sync_smc.yaml with the gains of the best feasible sample of the
# sliding-mode gain sweep (scenarios/sweeps/ch2_smc.yaml, the seed's protocol: random search, cost
# J (2-37) on [2, 10] s, |u| <= [500, 150] N m on [0.2, 10] s), sample #5543, best of
# all 10,000 samples; records in reports/sweeps/ch2_smc/.
# Run:  mjsync run ch2_sync_smc_tuned
schema_version: 1
extends: ch2_sync_smc.yaml
name: ch2_sync_smc_tuned
description: >
  Seed Sec. 2.4 with the sliding-mode gains found by the random-search sweep (sample #5543).
controller:
  type: sliding_mode
  gains: {alpha: 328.17349978233074, beta: 13.289564404809745, K: 0.15106652047924443, beta_s: 90.47214304018622}
checks:
  - {metric: max_abs_u, max: [500, 150]}         # the seed's effort bound
  - {metric: J, max: 0.0068}                        # measured 0.004514
  - {metric: final_tracking_error, max: 0.0033}     # measured 0.002203
