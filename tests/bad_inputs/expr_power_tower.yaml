# bad input: a constant that overflows a float
# exit: 2
# error: {file}:6: leaders[0].trajectory.expr: entry 0: in "9**9**9**9": '9**9**9' overflows a float at column 4
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["9**9**9**9", "cos(3*t)"]}}
