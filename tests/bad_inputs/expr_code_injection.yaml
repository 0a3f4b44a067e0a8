# bad input: Python code in an expression
# exit: 2
# error: {file}:6: leaders[0].trajectory.expr: entry 0: in "__import__('os').system('echo pwned')": attribute access '.system' is not allowed at column 17
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["__import__('os').system('echo pwned')", "cos(3*t)"]}}
