# Chapter 4, Sec. 4.5, Fig. 4-5: ch4_delay_arms_a.yaml with (b) only feedback with self-delay
# (kappa2 = 1), the gains of Table 4-3. Run:  mjsync run ch4_delay_arms_b
schema_version: 1
extends: ch4_delay_arms_a.yaml
name: ch4_delay_arms_b
description: >
  Seed Sec. 4.5, Fig. 4-5: only feedback with (inexact) self-delay, k = 3.5, lambda = 15.
controller:
  type: delayed_pd
  gains: {k: 3.5, lam: 15, kappa2: 1}             # Table 4-3 (b)
checks:
  - {metric: J, max: 3.5}                         # measured 3.254 (README, Chapter 4)
