# Chapter 4, Sec. 4.5, Fig. 4-6: ch4_delay_arms_a.yaml with (c) a mixture, kappa1 = 0.71,
# kappa2 = 0.29 (Table 4-3; the caption of Fig. 4-6 says 0.69 / 0.31, a seed inconsistency).
# Run:  mjsync run ch4_delay_arms_c
schema_version: 1
extends: ch4_delay_arms_a.yaml
name: ch4_delay_arms_c
description: >
  Seed Sec. 4.5, Fig. 4-6: a mixture of feedback without and with self-delay, k = 30,
  lambda = 15, kappa1 = 0.71 (Table 4-3).
controller:
  type: delayed_pd
  gains: {k: 30, lam: 15, kappa1: 0.71}           # Table 4-3 (c)
checks:
  - {metric: J, max: 1.35}                         # measured 1.242 (README, Chapter 4)
