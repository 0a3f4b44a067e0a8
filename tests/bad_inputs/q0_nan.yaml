# bad input: a NaN initial state
# exit: 2
# error: {file}:6: agents[0].q0: values must be finite
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}, q0: [.nan, 0]}
