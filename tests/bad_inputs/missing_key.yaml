# bad input: a scenario without its required keys
# exit: 2
# error: {file}:7: time.duration: required key missing (and 5 more errors)
schema_version: 1
name: x
seed: 1
time: {dt: 0.001}
