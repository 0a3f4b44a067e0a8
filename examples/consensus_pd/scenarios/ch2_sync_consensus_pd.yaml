# The seed's Sec. 2.4 experiment (the packaged ch2_sync_rise: four Table 2-1 arms, the same
# network, leader and disturbances) under the consensus PD law of this package.
#   mjsync check scenarios/ch2_sync_consensus_pd.yaml
schema_version: 1
extends: ch2_sync_rise          # a packaged scenario, by name
name: ch2_sync_consensus_pd
description: >
  Seed Sec. 2.4 with a plain consensus PD law (examples/consensus_pd): u = kp e1 + kd e1'.
controller:
  type: consensus_pd            # the entry point of this package (or consensus_pd.law:ConsensusPD)
  gains: {kp: 200, kd: 40}
checks:
  - {metric: max_abs_u, max: [500, 150]}   # the seed's effort bound
  - {metric: J, max: 2.0}                   # measured 1.345: PD without RISE's integral term
