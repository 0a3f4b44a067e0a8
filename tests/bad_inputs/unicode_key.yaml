# bad input: a key with a non-ASCII letter
# exit: 2
# error: {file}:5: tïme: unknown key (did you mean 'time'?)
extends: ../../scenarios/ch2_sync_rise.yaml
tïme: {duration: 3}
