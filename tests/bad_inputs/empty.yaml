# bad input: an empty file
# exit: 2
# error: {file}: a scenario file must be a YAML mapping
