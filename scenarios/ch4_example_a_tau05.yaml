# Chapter 4, Sec. 4.2.2: ch4_example_a.yaml with every delay and estimate at 0.5 s. The seed:
# (a) stays stable, (b) and (c) are unstable.
# Run:  mjsync run ch4_example_a_tau05
schema_version: 1
extends: ch4_example_a.yaml
name: ch4_example_a_tau05
description: >
  Seed Sec. 4.2.2 at tau_12 = tau_21 = tau_hat = 0.5 s.
comms:
  default: {model: constant, tau: 0.5, estimate: 0.5}
  links:
    - {from: L, to: f1, channel: {model: ideal}}
checks:
  - {metric: final_tracking_error, min: 1.0e-3, max: 3.0}   # bounded; measured 1.5
