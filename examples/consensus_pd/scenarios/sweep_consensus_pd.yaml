# The seed's Sec. 2.4 tuning protocol for the consensus PD law: random gains, reject unless
# |u| <= [500, 150] N m on [0.2, 10] s, minimize J on [2, 10] s.
#   mjsync sweep scenarios/sweep_consensus_pd.yaml --budget 50
schema_version: 1
name: consensus_pd
description: Random search of kp, kd for the consensus PD law on the Sec. 2.4 experiment.
base: ch2_sync_consensus_pd.yaml
seed: 2015
sampler: random
budget: 1000
gains:
  kp: {low: 10, high: 2000, scale: log}
  kd: {low: 1, high: 200, scale: log}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
