# bad input: a ship's mass matrix that is not positive definite
# exit: 2
# error: {file}:6: agents[0].params: M = [[m11, 0, 0], [0, m22, m23], [0, m23, m33]] is not positive definite
extends: ../../scenarios/ch2_formation_ships.yaml
agents:
  - {name: f1, offset: [-2, -2, 0], q0: [10, -11, 5.7], params: {m23: 100}}
  - {name: f2, offset: [2, -2, 0], q0: [17, 1, 8.6]}
  - {name: f3, offset: [-4, -4, 0], q0: [8, 2, -5.7]}
  - {name: f4, offset: [4, -4, 0], q0: [7, -9, -11]}
