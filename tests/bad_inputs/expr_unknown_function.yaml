# bad input: a function the expression language does not have
# exit: 2
# error: {file}:6: leaders[0].trajectory.expr: entry 1: in "foo(t)": unknown function 'foo' at column 1
extends: ../../scenarios/ch2_sync_rise.yaml
leaders:
  - {name: L, trajectory: {expr: ["2*sin(2*t)", "foo(t)"]}}
