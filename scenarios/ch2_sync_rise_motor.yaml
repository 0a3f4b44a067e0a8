# ch2_sync_rise_tuned.yaml on a physical motor and encoder: each joint's torque lags the
# command by a first-order 20 ms time constant (MuJoCo dyntype filterexact), saturates at the
# seed's effort bound, and the controller reads q from a 4,096-count encoder with q' the
# difference of consecutive readings: an example of a small direct-drive arm (docs/hardware.md).
# Run:  mjsync run ch2_sync_rise_motor
schema_version: 1
extends: ch2_sync_rise_tuned.yaml
name: ch2_sync_rise_motor
description: >
  Seed Sec. 2.4 with the tuned rise gains on a 20 ms motor lag with saturation at
  [500, 150] N m and a 4096-count encoder, q' by finite differences.
actuators:
  "*": {type: motor, time_constant: 0.02, force_limit: [500, 150]}
sensors:
  "*": {counts_per_rev: 4096, velocity: difference}
checks:
  # the claim of docs/hardware.md: the gains tuned for ideal actuators do not track here
  - {metric: J, min: 100}                           # measured 269
