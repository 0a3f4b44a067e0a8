# bad input: a metric window past the end of the run
# exit: 2
# error: {file}:6: metrics.J.window: needs 0 <= t1 < t2 <= duration (10.0), got [2.0, 20.0]
extends: ../../scenarios/ch2_sync_rise.yaml
metrics:
  J: {window: [2, 20]}
