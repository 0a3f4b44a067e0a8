# Best feasible sample of gain sweep 'ch2_smc_motor' (scenarios/sweeps/ch2_smc_motor.yaml):
# sample 2935 of 10000 (random, seed 2015), J = 0.390643 (minimized)
# gains alpha = 5.54004, beta = 15.3794, K = 0.030964, beta_s = 147.597
# Written by `mjsync sweep`; otherwise the base scenario scenarios/ch2_sync_smc_motor.yaml.
schema_version: 1
name: ch2_sync_smc_motor
description: 'Seed Sec. 2.4 with the tuned smc gains on a 20 ms motor lag with saturation
  at [500, 150] N m and a 4096-count encoder, q'' by finite differences.

  '
seed: 1
time:
  duration: 10.0
  dt: 0.001
  control_every: 1
  integrator: Euler
plant:
  kind: two_link_arm
agents:
- name: f1
  params:
    p1: 3.7
    p2: 0.22
    p3: 0.19
    fd1: 5.3
    fd2: 1.1
  q0:
  - 0.0
  - 0.0
- name: f2
  params:
    p1: 3.5
    p2: 0.2
    p3: 0.25
    fd1: 5.1
    fd2: 1.3
  q0:
  - 0.0
  - 0.0
- name: f3
  params:
    p1: 3.2
    p2: 0.18
    p3: 0.23
    fd1: 5.2
    fd2: 1.0
  q0:
  - 0.0
  - 0.0
- name: f4
  params:
    p1: 3.0
    p2: 0.17
    p3: 0.21
    fd1: 5.4
    fd2: 1.2
  q0:
  - 0.0
  - 0.0
leaders:
- name: L
  trajectory:
    expr:
    - 2*sin(2*t)
    - cos(3*t)
network:
  edges:
  - - f1
    - f2
  - - f1
    - f3
  - - f2
    - f3
  - - f3
    - f4
  pins:
    f1:
      L: 4.0
  weights:
    a: 1.0
disturbance:
  f1:
    expr:
    - 2*sin(1*t)
    - 1*sin(4*t)
  f2:
    expr:
    - 4*sin(2*t)
    - 3*sin(3*t)
  f3:
    expr:
    - 3*sin(3*t)
    - 4*sin(1*t)
  f4:
    expr:
    - 5*sin(5*t)
    - 2*sin(2*t)
actuators:
  '*':
    type: motor
    time_constant: 0.02
    force_limit:
    - 500.0
    - 150.0
sensors:
  '*':
    counts_per_rev: 4096
    velocity: difference
comms:
  default:
    model: ideal
controller:
  type: sliding_mode
  gains:
    alpha: 5.540044469850475
    beta: 15.379385140156131
    K: 0.030963951958696737
    beta_s: 147.5967169295573
metrics:
  J:
    window:
    - 2.0
    - 10.0
  max_u_norm:
    window:
    - 0.2
    - 10.0
  max_abs_u:
    window:
    - 0.2
    - 10.0
  final_tracking_error:
    window:
    - 9.0
    - 10.0
checks: []
record:
  rate_hz: 50.0
