# Beyond the seed (its Sec. 4.6 idea): ch4_delay_arms_c.yaml with kappa chosen per channel from
# the receiver's delay estimates, kappa2_ij = kappa2 tau_hat_min,i / tau_hat_ij (docs/delays.md),
# at the optimum the successive refinement found for this rule
# (mjsync sweep scenarios/sweeps/ch4_grid_c_per_channel.yaml --refine).
# Run:  mjsync run ch4_delay_arms_c_per_channel
schema_version: 1
extends: ch4_delay_arms_c.yaml
name: ch4_delay_arms_c_per_channel
description: >
  Sec. 4.5 arms under the delayed PD law with kappa spread over the channels by their delay
  estimates (the seed's Sec. 4.6 future-work idea).
controller:
  type: delayed_pd
  gains: {k: 30, lam: 15, kappa1: 0.65, kappa_rule: per_channel}
checks:
  - {metric: J, max: 1.4}                         # measured 1.267 (README, Chapter 4)
