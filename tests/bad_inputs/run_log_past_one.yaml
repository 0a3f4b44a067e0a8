# bad input: an expression that stops being finite at t = 1 s (a run-time failure)
# exit: 3
# error: {file}: failed at t = 1 s: leader L: entry 0: in "log(1 - t)": not finite at t = 1 s (got -inf)
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["log(1 - t)", "cos(3*t)"]}}
