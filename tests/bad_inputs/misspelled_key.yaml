# bad input: a misspelled key
# exit: 2
# error: {file}:5: time.duraton: unknown key (did you mean 'duration'?)
extends: ../../scenarios/ch2_sync_rise.yaml
time: {duraton: 3}
