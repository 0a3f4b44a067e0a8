# Gain tuning of ch2_sync_rise_motor: the seed's Sec. 2.4 protocol (10,000 random samples, reject
# unless the command |u| <= [500, 150] N m entry-wise on [0.2, 10] s, minimize J on [2, 10] s)
# with the ranges of ch2_rise.yaml (their comments say how they were chosen), on a physical
# motor and encoder (docs/hardware.md). Records in reports/sweeps/ch2_rise_motor/.
#   mjsync sweep scenarios/sweeps/ch2_rise_motor.yaml --out reports/sweeps/ch2_rise_motor
schema_version: 1
name: ch2_rise_motor
description: >
  ch2_rise.yaml on the motor and encoder of ch2_sync_rise_motor (a 20 ms lag, saturation at
  [500, 150] N m, a 4,096-count encoder, q' by differences): the same gains, ranges, seed,
  budget, cost and constraint, so that the two sweeps compare the laws on two kinds of hardware.
base: ../ch2_sync_rise_motor.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  k: {low: 5, high: 70, scale: linear}
  alpha1: {low: 0.6, high: 15, scale: log}
  alpha2: {low: 0.6, high: 300, scale: log}
  chi: {low: 0, high: 2000, scale: linear}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}    # entry-wise, all agents, t in [0.2, 10] s
