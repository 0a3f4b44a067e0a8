# Chapter 5, Sec. 5.6 (Fig. 5-6): ch5_reputation.yaml with the alternative reputation (5-21),
# whose recommendations are not weighted by the recommender's reputation. The seed: J(160, 180)
# 10.7 % larger than with (5-6); measured 4.962 against 4.290, 15.7 % larger.
# Run:  mjsync run ch5_reputation_alt
schema_version: 1
extends: ch5_reputation.yaml
name: ch5_reputation_alt
description: >
  Seed Sec. 5.6, Fig. 5-6: the reputation (5-21) without the recommender's weight zeta_in.
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          reputation: unweighted, dwell_time: 2.4, first_update: 120.0,
          rounds: 1}
checks:                                            # measured 3.682 / 42.19 / 4.962
  - {metric: J_40_60, max: 3.9}
  - {metric: J_100_120, relative_to: J_40_60, min: 1.5}   # the fault hurts
  - {metric: J_160_180, relative_to: J_40_60, max: 1.5}   # recovers less than (5-6): 1.35
