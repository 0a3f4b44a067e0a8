# bad input: an initial state beyond the divergence bound
# exit: 2
# error: {file}:6: agents[0].q0: beyond divergence.max_abs_state = 10000: the run would stop as diverged at t = 0
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}, q0: [1.0e+308, 0]}
