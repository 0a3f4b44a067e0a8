# Chapter 2, Sec. 2.5.2 of the seed (Klotz 2015): four CyberShip II surface ships steered into a
# formation around a virtual leader by the decentralized RISE law with the formation error (2-38),
# despite wave-like disturbances. Run:  mjsync run scenarios/ch2_formation_ships.yaml
schema_version: 1
name: ch2_formation_ships
description: >
  Seed Sec. 2.5.2 (Table 2-3, Figs. 2-7 and 2-8): formation control of four CyberShip II ships
  (the seed's M, C(nu), D(nu), imposed on MuJoCo's rigid bodies) under decentralized RISE.
seed: 1
time: {duration: 30.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: cybership2, contacts: false}       # models/cybership2.xml; the seed's M, C, D
agents:                                          # q_diL and q_i(0) of Table 2-3; q_i'(0) = 0
  - {name: f1, offset: [-2, -2, 0], q0: [10, -11, 5.7]}
  - {name: f2, offset: [2, -2, 0], q0: [17, 1, 8.6]}
  - {name: f3, offset: [-4, -4, 0], q0: [8, 2, -5.7]}
  - {name: f4, offset: [4, -4, 0], q0: [7, -9, -11]}
leaders:
  # assumed: the seed's u_L = 10 cos(2 pi t / 40), v_L = 5 sin(2 pi t / 40) are the surge and sway
  # positions (Table 2-3's starts and offsets fit this 10 m x 5 m ellipse). psi_L = atan(v_L / u_L)
  # jumps by pi at t = 10 s; used: its continuous branch, written with theta = 2 pi t / 40 as
  # theta - atan(0.5 sin(theta) cos(theta) / (cos(theta)^2 + 0.5 sin(theta)^2)) (the
  # denominator is positive, so no jump).
  - name: L
    trajectory:
      expr:
        - "10*cos(pi*t/20)"
        - "5*sin(pi*t/20)"
        - "pi*t/20 - atan2(0.5*sin(pi*t/20)*cos(pi*t/20), cos(pi*t/20)**2 + 0.5*sin(pi*t/20)**2)"
network:
  # assumed: Fig. 2-6 is not in the text; the graph of Sec. 2.4 (leader -> f1; undirected f1-f2,
  # f1-f3, f2-f3, f3-f4), a_ij = 1, b_1 = 1.
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4]]
  pins: {f1: {L: 1.0}}
  weights: {a: 1.0}
disturbance:                                     # d'_i = [a_1,i sin t, a_2,i sin t, 0], Table 2-3
  f1: {expr: ["0.5*sin(t)", "0.9*sin(t)", "0"]}
  f2: {expr: ["1.1*sin(t)", "-0.5*sin(t)", "0"]}
  f3: {expr: ["0.7*sin(t)", "-0.8*sin(t)", "0"]}
  f4: {expr: ["0.2*sin(t)", "0.4*sin(t)", "0"]}
comms: {default: {model: ideal}}
controller:
  type: rise
  gains: {k: [400, 300, 150], alpha1: 3, alpha2: 3, chi: 100}   # the seed's Sec. 2.5.2 gains
metrics:
  formation_error_pos: {window: [25, 30]}
  formation_error_yaw: {window: [25, 30]}
checks:
  - {metric: formation_error_pos, max: 0.05}     # m; measured 0.027 (README)
  - {metric: formation_error_yaw, max: 0.05}     # rad; measured 0.0021
  # not checked: contacts. From Table 2-3's starts the paths of f1 and f4 to their slots cross,
  # and both get there at t = 0.49 s: their origins pass 0.10 m apart and the hulls touch at 155
  # control steps (799 contact points). The seed's ships are points. With plant.contacts: true they
  # collide instead (ch2_formation_ships_contacts.yaml).
record: {rate_hz: 50, every: 10}                # series at 100 Hz (metrics use every step)
