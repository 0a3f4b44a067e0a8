# bad input: a constant sub-expression that is not a number
# exit: 2
# error: {file}:6: leaders[0].trajectory.expr: entry 0: in "1/0": division by zero at column 2
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["1/0", "cos(3*t)"]}}
