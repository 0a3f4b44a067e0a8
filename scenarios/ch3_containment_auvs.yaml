# Chapter 3, Sec. 3.4 of the seed (Klotz 2015): five REMUS 100 AUVs contained by four leaders that
# move as a square on a helix, under the decentralized robust containment law (3-8), (3-9),
# despite body-velocity-dependent disturbances. Run:  mjsync run scenarios/ch3_containment_auvs.yaml
schema_version: 1
name: ch3_containment_auvs
description: >
  Seed Sec. 3.4 (Tables 3-1, 3-2): containment of five 6-dof REMUS 100 (the body-frame model
  with full added mass, imposed on MuJoCo's rigid bodies) by four leaders.
seed: 1
# assumed: the seed gives no duration; 100 s covers 1.6 periods of the leaders' 63 s circle
time: {duration: 100.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: remus100}                         # models/remus100.xml, Prestero's parameters
agents:                                         # Table 3-2; (2, 0, 0) m/s surge, level attitude
  - {name: F1, q0: [0, 0.6, 0.1, 0, 0, 0], qd0: [2, 0, 0, 0, 0, 0]}
  - {name: F2, q0: [0.1, 0.2, 0.05, 0, 0, 0], qd0: [2, 0, 0, 0, 0, 0]}
  - {name: F3, q0: [0.8, -0.2, 0, 0, 0, 0], qd0: [2, 0, 0, 0, 0, 0]}
  - {name: F4, q0: [-0.8, 0.1, 0.1, 0, 0, 0], qd0: [2, 0, 0, 0, 0, 0]}
  - {name: F5, q0: [0.2, 0.7, 0.05, 0, 0, 0], qd0: [2, 0, 0, 0, 0, 0]}
leaders:
  # Table 3-1 starts; the seed's velocity (0.2, 0, 0.05) m/s and yaw rate -0.1 rad/s at t = 0 and
  # acceleration (-0.02 sin 0.1t, -0.02 cos 0.1t, 0) m/s^2, integrated exactly: x = x0 + 2 sin 0.1t,
  # y = y0 + 2 cos 0.1t - 2, z = z0 + 0.05 t, psi = -0.1 t (assumed: earth-fixed, as the seed's
  # "helical trajectory" reads)
  - {name: L1, trajectory: {acceleration: &acc ["-0.02*sin(0.1*t)", "-0.02*cos(0.1*t)", 0, 0, 0, 0], q0: [-0.5, 0.5, 0, 0, 0, 0], qd0: &v0 [0.2, 0, 0.05, 0, 0, -0.1]}}
  - {name: L2, trajectory: {acceleration: *acc, q0: [-0.5, -0.5, 0, 0, 0, 0], qd0: *v0}}
  - {name: L3, trajectory: {acceleration: *acc, q0: [0.5, -0.5, 0, 0, 0, 0], qd0: *v0}}
  - {name: L4, trajectory: {acceleration: *acc, q0: [0.5, 0.5, 0, 0, 0, 0], qd0: *v0}}
network:
  # assumed: Fig. 3-1 is not in the text; followers in a ring F1-F2-F3-F4-F5-F1, leaders
  # L1 -> F1, L2 -> F2, L3 -> F3, L4 -> F4, all weights 1
  edges: [[F1, F2], [F2, F3], [F3, F4], [F4, F5], [F5, F1]]
  pins: {F1: {L1: 1.0}, F2: {L2: 1.0}, F3: {L3: 1.0}, F4: {L4: 1.0}}
disturbance:                                    # the seed's, in N: surge, sway, heave (body frame)
  "*": {frame: body, expr: ["u*sin(0.5*t)", "0.5*v*sin(2.5*t)", "0.2*w*rand()", 0, 0, 0]}
controller:
  type: containment
  gains: {k: [150, 150, 150, 1, 1, 1], chi: [50, 50, 50, 0.05, 0.2, 0.05], alpha1: 0.2, alpha2: 0.1}
metrics:
  hull_distance: {window: [90, 100]}
  equilibrium_distance: {window: [90, 100]}
checks:
  - {metric: hull_distance, max: 0.005}         # m; measured 1.1e-5
  - {metric: equilibrium_distance, max: 0.01}   # m; measured 7.5e-5
  # not checked: yaw. It swings 0.4 to 2.0 rad from the leaders' with these yaw gains
  # (final_tracking_error 2.0 rad; positions, roll and pitch settle; docs/auv.md).
  # not checked: contacts. The leaders' square is 1 m wide and the AUVs 1.33 m long: the
  # containment equilibrium puts five hulls on top of each other for the whole run (the seed's
  # vehicles are points); `contacts` reports it.
record: {rate_hz: 20, every: 10}
