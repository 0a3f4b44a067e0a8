# bad input: a NaN duration
# exit: 2
# error: {file}:5: time.duration: Input should be a finite number (got nan)
extends: ../../scenarios/ch2_sync_rise.yaml
time: {duration: .nan}
