# bad input: arm masses below MuJoCo's smallest (mjMINVAL)
# exit: 2
# error: {file}:6: agents[0].params: mass and inertia of moving bodies must be larger than mjMINVAL
extends: ../../scenarios/ch2_sync_rise.yaml
agents:
  - {name: f1, params: {p1: 1.0e-290, p2: 1.0e-300, p3: 1.0e-300, fd1: 5.3, fd2: 1.1}}
