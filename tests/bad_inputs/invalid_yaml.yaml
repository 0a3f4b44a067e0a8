# bad input: a flow mapping left open
# exit: 2
# error: {file}:6: invalid YAML (column 1): expected ',' or '}', but got '<stream end>'
extends: ../../scenarios/ch2_sync_rise.yaml
time: {duration: 3
