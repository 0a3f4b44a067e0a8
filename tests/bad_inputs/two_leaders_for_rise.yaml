# bad input: two leaders for a law that synchronizes to one
# exit: 2
# error: {file}:5: leaders: the rise controller synchronizes to one leader, got 2
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["sin(t)", "cos(t)"]}}
  - {name: M, trajectory: {expr: ["sin(t)", "cos(t)"]}}
