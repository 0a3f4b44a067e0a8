# bad input: an expression not finite at t = 0 (a run-time failure)
# exit: 3
# error: {file}: failed at t = 0 s: leader L: entry 0: in "sqrt(t - 2)": not finite at t = 0 s (got nan)
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["sqrt(t - 2)", "cos(3*t)"]}}
