# bad input: 'leader' for 'leaders'
# exit: 2
# error: {file}:5: leader: unknown key (did you mean 'leaders'?)
extends: ../../scenarios/ch2_sync_rise.yaml
leader: []
