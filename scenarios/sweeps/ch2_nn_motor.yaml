# Gain tuning of ch2_sync_nn_motor: the seed's Sec. 2.4 protocol (10,000 random samples, reject
# unless the command |u| <= [500, 150] N m entry-wise on [0.2, 10] s, minimize J on [2, 10] s)
# with the ranges of ch2_nn.yaml (their comments say how they were chosen), on a physical
# motor and encoder (docs/hardware.md). Records in reports/sweeps/ch2_nn_motor/.
#   mjsync sweep scenarios/sweeps/ch2_nn_motor.yaml --out reports/sweeps/ch2_nn_motor
schema_version: 1
name: ch2_nn_motor
description: >
  ch2_nn.yaml on the motor and encoder of ch2_sync_nn_motor (a 20 ms lag, saturation at
  [500, 150] N m, a 4,096-count encoder, q' by differences): the same gains, ranges, seed,
  budget, cost and constraint, so that the two sweeps compare the laws on two kinds of hardware.
base: ../ch2_sync_nn_motor.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  lam: {low: 2, high: 1000, scale: log}
  c: {low: 10, high: 60, scale: linear}
  F: {low: 0.1, high: 200, scale: log}
  kappa: {low: 0.0001, high: 0.2, scale: log}
  hidden: {values: [6, 8, 10, 12, 16]}
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}
