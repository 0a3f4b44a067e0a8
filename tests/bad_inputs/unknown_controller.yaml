# bad input: a misspelled controller
# exit: 2
# error: {file}:5: controller.type: unknown controller 'risee' (did you mean 'rise'? known: containment, delayed_pd, nn_adaptive, reputation, rise, sliding_mode; or package.module:Class)
extends: ../../scenarios/ch2_sync_rise.yaml
controller: {type: risee, gains: {k: 1}}
