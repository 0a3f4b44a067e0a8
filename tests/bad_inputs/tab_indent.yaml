# bad input: a tab in the indentation
# exit: 2
# error: {file}:6: invalid YAML (column 1): found character '\t' that cannot start any token
extends: ../../scenarios/ch2_sync_rise.yaml
time:
	duration: 3
