# The resolved spec of sweep 'ch2_rise_motor', written by `mjsync sweep` at start.
# `--resume` refuses to continue when the sweep file or its base scenario changed
# (anything but the budget, the description and where the base file lives).
# `spec` alone is a valid sweep file.
mjsync_version: 0.1.0
sweep_file: /work/main/scenarios/sweeps/ch2_rise_motor.yaml
base_file: /work/main/scenarios/ch2_sync_rise_motor.yaml
base_digest: cecde8c377c17883c9de5de6a43d1f83efbee9ab4cd1bffa706a137e973d2bf0
spec:
  schema_version: 1
  name: ch2_rise_motor
  description: 'ch2_rise.yaml on the motor and encoder of ch2_sync_rise_motor (a 20
    ms lag, saturation at [500, 150] N m, a 4,096-count encoder, q'' by differences):
    the same gains, ranges, seed, budget, cost and constraint, so that the two sweeps
    compare the laws on two kinds of hardware.

    '
  base: /work/main/scenarios/ch2_sync_rise_motor.yaml
  seed: 2015
  sampler: random
  budget: 10000
  gains:
    k:
      low: 5.0
      high: 70.0
      scale: linear
    alpha1:
      low: 0.6
      high: 15.0
      scale: log
    alpha2:
      low: 0.6
      high: 300.0
      scale: log
    chi:
      low: 0.0
      high: 2000.0
      scale: linear
  cost: J
  constraints:
  - metric: max_abs_u
    max:
    - 500.0
    - 150.0
