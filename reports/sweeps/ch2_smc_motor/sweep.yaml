# The resolved spec of sweep 'ch2_smc_motor', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_smc_motor.yaml
base_file: /work/main/scenarios/ch2_sync_smc_motor.yaml
base_digest: 4b11796235dc1c4924120727a950411bd8e7aa27ec59f7fb0f130e4ba3f6c140
spec:
  schema_version: 1
  name: ch2_smc_motor
  description: 'ch2_smc.yaml on the motor and encoder of ch2_sync_smc_motor (a 20
    ms lag, saturation at [500, 150] N m, a 4,096-count encoder, q'' by differences):
    the same gains, ranges, seed, budget, cost and constraint, so that the two sweeps
    compare the laws on two kinds of hardware.

    '
  base: /work/main/scenarios/ch2_sync_smc_motor.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    alpha:
      low: 1.0
      high: 1000.0
      scale: log
    beta:
      low: 9.5
      high: 30.0
      scale: linear
    K:
      low: 0.01
      high: 300.0
      scale: log
    beta_s:
      low: 0.0
      high: 150.0
      scale: linear
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
