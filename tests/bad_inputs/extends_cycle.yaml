# bad input: a file that extends itself
# exit: 2
# error: {file}:4: extends: circular: extends_cycle.yaml extends this file again
extends: extends_cycle.yaml
seed: 1
