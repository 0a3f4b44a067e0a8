# Chapter 4, Sec. 4.2.2, Fig. 4-2c: ch4_example_a.yaml with (c) only feedback with inexact
# self-delay (kappa2 = 1, tau_hat = 0.25 s against tau = 0.2 s): better than (a).
# Run:  mjsync run ch4_example_c
schema_version: 1
extends: ch4_example_a.yaml
name: ch4_example_c
description: >
  Seed Sec. 4.2.2, Fig. 4-2c: only feedback with inexact self-delay (kappa2 = 1,
  tau_hat = 0.25 s, tau = 0.2 s).
comms:
  default: {model: constant, tau: 0.2, estimate: 0.25}
  links:
    - {from: L, to: f1, channel: {model: ideal}}
controller:
  type: delayed_pd
  gains: {k: 10, lam: 1, kappa2: 1}
checks:                                           # "below (a)": tests/test_delay_claims.py
  - {metric: final_tracking_error, min: 1.0e-3, max: 0.3}   # measured 0.15 ((a): 0.6)
