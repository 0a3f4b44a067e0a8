# bad input: three initial values for a two-coordinate plant
# exit: 2
# error: {file}:6: agents[0].q0: needs 2 values (q1, q2)
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}, q0: [0, 0, 0]}
