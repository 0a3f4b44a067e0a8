# bad input: a metric window that ends before it starts
# exit: 2
# error: {file}:6: metrics.J.window: needs 0 <= t1 < t2 <= duration (10.0), got [8.0, 2.0]
extends: ../../scenarios/ch2_sync_rise.yaml
metrics:
  J: {window: [8, 2]}
