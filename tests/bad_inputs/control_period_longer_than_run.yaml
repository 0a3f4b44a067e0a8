# bad input: a control period (control_every * dt) longer than the run
# exit: 2
# error: {file}:5: time.control_every: a control period of 20 s is longer than the run (10 s)
extends: ../../scenarios/ch2_sync_rise.yaml
time: {control_every: 20000}
