# bad input: a run of 1e15 physics steps (terabytes of arrays)
# exit: 2
# error: {file}:5: time.duration: 1e+09 s at dt 1e-06 s is 1e+15 physics steps, more than the 100,000,000 one run holds
extends: ../../scenarios/ch2_sync_rise.yaml
time: {duration: 1.0e+9, dt: 1.0e-6}
