# Best feasible sample of gain sweep 'ch2_nn' (scenarios/sweeps/ch2_nn.yaml):
# sample 1154 of 10000 (random, seed 2015), J = 0.0150747 (minimized)
# gains lam = 331.774, c = 26.135, F = 3.7847, kappa = 0.000187355, hidden = 16
# Written by `mjsync sweep`; otherwise the base scenario scenarios/ch2_sync_nn.yaml.
schema_version: 1
name: ch2_sync_nn
description: 'Seed Sec. 2.4 comparison: NN-adaptive synchronization (after [1]) of
  the four Table 2-1 arms; hand-tuned gains (the seed''s 10,000-sample tuning is a
  separate sweep). Bounded, not asymptotic: a residual error remains.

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
comms:
  default:
    model: ideal
controller:
  type: nn_adaptive
  gains:
    lam: 331.7737393946128
    c: 26.135030244360987
    F: 3.784700277280993
    kappa: 0.00018735491700559812
    hidden: 16
    activation: tanh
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
checks:
- metric: final_tracking_error
  max: 0.1
- metric: max_abs_u
  max:
  - 500.0
  - 150.0
record:
  rate_hz: 50.0
