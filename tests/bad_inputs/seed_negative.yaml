# bad input: a negative seed
# exit: 2
# error: {file}:5: seed: Input should be greater than or equal to 0 (got -1)
extends: ../../scenarios/ch2_sync_rise.yaml
seed: -1
