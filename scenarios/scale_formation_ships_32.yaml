# 32 CyberShip II in a ring network hold a circle around the seed's Sec. 2.5.2 leader under
# decentralized RISE (2-38): the formation study at scale. Run:
#   mjsync run scenarios/scale_formation_ships_32.yaml
schema_version: 1
name: scale_formation_ships_32
description: >
  32 ships (the seed's CyberShip II, masses and damping spread +-10 %) on a circle of 13 m
  around the leader ellipse of Sec. 2.5.2, in a ring (each ship hears its two neighbours) with
  4 random chords, every fourth ship pinned to the leader.
seed: 7
time: {duration: 30.0, dt: 0.001, control_every: 1, integrator: Euler}
plant: {kind: cybership2}
agents:
  count: 32
  prefix: s
  params: {m11: 25.8, m22: 33.8, m33: 2.76, Xu: 0.72, Yv: 0.890, Nr: 1.90}
  spread: {m11: 0.1, m22: 0.1, m33: 0.1, Xu: 0.1, Yv: 0.1, Nr: 0.1}
  offsets: {kind: circle, radius: 13.0}     # 2.55 m between neighbouring slots
  q0: slot                                  # start near the slot: q_L(0) + q_diL + scatter
  scatter: [0.8, 0.8, 0.5]                  # m, m, rad (uniform, seeded)
leaders:
  - name: L
    trajectory:
      expr:
        - "10*cos(pi*t/20)"
        - "5*sin(pi*t/20)"
        - "pi*t/20 - atan2(0.5*sin(pi*t/20)*cos(pi*t/20), cos(pi*t/20)**2 + 0.5*sin(pi*t/20)**2)"
network:
  # with 4 pins instead of 8 this ring converges to only 0.34 m: the formation error is
  # (L_F + B)^-1 times the agents' e1, and that graph's smallest eigenvalue is small (README)
  generator: {kind: ring, neighbours: 1, chords: 4}
  pins: {s1: {L: 1.0}, s5: {L: 1.0}, s9: {L: 1.0}, s13: {L: 1.0}, s17: {L: 1.0}, s21: {L: 1.0},
         s25: {L: 1.0}, s29: {L: 1.0}}
disturbance:
  "*": {expr: ["0.5*sin(t)", "0.9*sin(t)", "0"]}
controller:
  type: rise
  gains: {k: [400, 300, 150], alpha1: 3, alpha2: 3, chi: 100}
metrics:
  formation_error_pos: {window: [25, 30]}
  formation_error_yaw: {window: [25, 30]}
checks:
  - {metric: formation_error_pos, max: 0.05}     # m; measured 0.023 (README)
  - {metric: formation_error_yaw, max: 0.05}     # rad; measured 0.0023
  - {metric: contacts, max: 0}
record: {rate_hz: 25, every: 10}
