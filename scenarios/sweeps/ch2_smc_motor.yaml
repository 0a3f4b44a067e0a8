# Gain tuning of ch2_sync_smc_motor: the seed's Sec. 2.4 protocol (10,000 random samples, reject
# unless the command |u| <= [500, 150] N m entry-wise on [0.2, 10] s, minimize J on [2, 10] s)
# with the ranges of ch2_smc.yaml (their comments say how they were chosen), on a physical
# motor and encoder (docs/hardware.md). Records in reports/sweeps/ch2_smc_motor/.
#   mjsync sweep scenarios/sweeps/ch2_smc_motor.yaml --out reports/sweeps/ch2_smc_motor
schema_version: 1
name: ch2_smc_motor
description: >
  ch2_smc.yaml on the motor and encoder of ch2_sync_smc_motor (a 20 ms lag, saturation at
  [500, 150] N m, a 4,096-count encoder, q' by differences): the same gains, ranges, seed,
  budget, cost and constraint, so that the two sweeps compare the laws on two kinds of hardware.
base: ../ch2_sync_smc_motor.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  alpha: {low: 1, high: 1000, scale: log}
  beta: {low: 9.5, high: 30, scale: linear}
  K: {low: 0.01, high: 300, scale: log}
  beta_s: {low: 0, high: 150, scale: linear}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
