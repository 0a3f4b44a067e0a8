# bad input: a disturbance with one expression for a two-coordinate plant
# exit: 2
# error: {file}:6: disturbance.f1.expr: needs 2 expressions (one per coordinate), got 1
extends: ../../scenarios/ch2_sync_rise.yaml
disturbance:
  f1: {expr: ["sin(t)"]}
