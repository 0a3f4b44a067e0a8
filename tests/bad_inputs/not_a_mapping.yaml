# bad input: a list at the top instead of a mapping
# exit: 2
# error: {file}: a scenario file must be a YAML mapping
- name: x
- seed: 1
