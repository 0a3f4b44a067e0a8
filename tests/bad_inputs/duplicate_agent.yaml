# bad input: two agents of the same name
# exit: 2
# error: {file}:7: agents[1].name: duplicate agent name 'f1'
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}}
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}}
