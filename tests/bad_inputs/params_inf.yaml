# bad input: an infinite plant parameter
# exit: 2
# error: {file}:6: agents[0].params.p1: Input should be a finite number (got inf)
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: .inf, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}}
