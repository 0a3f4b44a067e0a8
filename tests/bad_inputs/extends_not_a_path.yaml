# bad input: extends given a list
# exit: 2
# error: {file}:4: extends: must be a path to a scenario file
extends: [a, b]
