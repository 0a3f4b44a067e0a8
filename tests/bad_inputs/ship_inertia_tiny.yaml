# bad input: a ship's yaw inertia of 1e-300 kg m^2
# exit: 2
# error: {file}:6: agents[0].params: M and the rigid body's mass and inertia span 1e-300 to 33.8, more than a factor 1e+12: no step resolves them
extends: ../../scenarios/ch2_formation_ships.yaml
agents:
  - {name: f1, offset: [-2, -2, 0], q0: [10, -11, 5.7], params: {Iz: 1.0e-300}}
  - {name: f2, offset: [2, -2, 0], q0: [17, 1, 8.6]}
  - {name: f3, offset: [-4, -4, 0], q0: [8, 2, -5.7]}
  - {name: f4, offset: [4, -4, 0], q0: [7, -9, -11]}
