# Chapter 2, Sec. 2.4 of the seed: ch2_sync_nn.yaml with the gains of the best feasible sample of the
# NN-adaptive gain sweep (scenarios/sweeps/ch2_nn.yaml, the seed's protocol: random search, cost
# J (2-37) on [2, 10] s, |u| <= [500, 150] N m on [0.2, 10] s), sample #1154, best of
# all 10,000 samples; records in reports/sweeps/ch2_nn/.
# Run:  mjsync run ch2_sync_nn_tuned
schema_version: 1
extends: ch2_sync_nn.yaml
name: ch2_sync_nn_tuned
description: >
  Seed Sec. 2.4 with the NN-adaptive gains found by the random-search sweep (sample #1154).
controller:
  type: nn_adaptive
  gains: {lam: 331.7737393946128, c: 26.135030244360987, F: 3.784700277280993, kappa: 0.00018735491700559812, hidden: 16}
checks:
  - {metric: max_abs_u, max: [500, 150]}         # the seed's effort bound
  - {metric: J, max: 0.023}                        # measured 0.01507
  - {metric: final_tracking_error, max: 0.0063}     # measured 0.004176
