# bad input: a key given twice in one mapping (YAML would keep the last silently)
# exit: 2
# error: {file}:6: invalid YAML (column 1): duplicate key 'seed'
extends: ../../scenarios/ch2_sync_rise.yaml
seed: 1
seed: 2
