# Test fixture (not a seed experiment): two REMUS 100 synchronizing to one leader under RISE,
# for the suite that runs every plant through the loop (tests/test_plants.py).
schema_version: 1
name: test_auv_rise
seed: 3
time: {duration: 2.0, dt: 0.001}
plant: {kind: remus100}
agents:
  - {name: a1, q0: [0, 0, 0, 0, 0, 0], qd0: [1, 0, 0, 0, 0, 0]}
  - {name: a2, q0: [-2, 1, 0.5, 0, 0, 0]}
leaders:
  - {name: L, trajectory: {expr: ["0.2*t", "2*cos(0.1*t) - 2", "0.05*t", "0", "0", "-0.1*t"]}}
network:
  edges: [[a1, a2]]
  pins: {a1: {L: 1.0}}
controller:
  type: rise
  gains: {k: [150, 150, 150, 1, 1, 1], alpha1: 0.2, alpha2: 0.1, chi: 5}
