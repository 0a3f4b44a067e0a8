# bad input: a physics step of zero
# exit: 2
# error: {file}:5: time.dt: Input should be greater than 0 (got 0)
extends: ../../scenarios/ch2_sync_rise.yaml
time: {dt: 0}
