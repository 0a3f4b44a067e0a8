# The resolved spec of sweep 'ch2_nn_motor', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_nn_motor.yaml
base_file: /work/main/scenarios/ch2_sync_nn_motor.yaml
base_digest: ab579f8af32c19ab3f853db4d5b49afe13f2af8975b0240833f6cc14e00bd448
spec:
  schema_version: 1
  name: ch2_nn_motor
  description: 'ch2_nn.yaml on the motor and encoder of ch2_sync_nn_motor (a 20 ms
    lag, saturation at [500, 150] N m, a 4,096-count encoder, q'' by differences):
    the same gains, ranges, seed, budget, cost and constraint, so that the two sweeps
    compare the laws on two kinds of hardware.

    '
  base: /work/main/scenarios/ch2_sync_nn_motor.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    lam:
      low: 2.0
      high: 1000.0
      scale: log
    c:
      low: 10.0
      high: 60.0
      scale: linear
    F:
      low: 0.1
      high: 200.0
      scale: log
    kappa:
      low: 0.0001
      high: 0.2
      scale: log
    hidden:
      values:
      - 6.0
      - 8.0
      - 10.0
      - 12.0
      - 16.0
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
