# bad input: a parent file that does not exist
# exit: 2
# error: {file}:4: extends: no such scenario file 'no_such_parent.yaml'
extends: no_such_parent.yaml
