# Chapter 4, Sec. 4.2.2, Fig. 4-2b: ch4_example_a.yaml with (b) only feedback with exact
# self-delay (kappa2 = 1, tau_hat = tau = 0.2 s): asymptotic convergence.
# Run:  mjsync run ch4_example_b
schema_version: 1
extends: ch4_example_a.yaml
name: ch4_example_b
description: >
  Seed Sec. 4.2.2, Fig. 4-2b: only feedback with exact self-delay (kappa2 = 1, tau_hat = 0.2 s).
controller:
  type: delayed_pd
  gains: {k: 10, lam: 1, kappa2: 1}
checks:
  - {metric: final_tracking_error, max: 1.0e-3}
