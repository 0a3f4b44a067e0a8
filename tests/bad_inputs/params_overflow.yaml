# bad input: plant parameters whose masses overflow
# exit: 2
# error: {file}:6: agents[0].params: p1=3.7, p2=1e+308, p3=0.19 give no finite positive masses and inertias
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 3.7, p2: 1.0e+308, p3: 0.19, fd1: 5.3, fd2: 1.1}}
