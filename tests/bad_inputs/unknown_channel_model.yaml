# bad input: a misspelled channel model
# exit: 2
# error: {file}:5: comms.default.model: unknown model 'idael' (did you mean 'ideal'? known: ideal, constant, jitter, expr, loss; or package.module:Class)
extends: ../../scenarios/ch2_sync_rise.yaml
comms: {default: {model: idael}}
