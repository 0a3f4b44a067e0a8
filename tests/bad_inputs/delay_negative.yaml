# bad input: a negative communication delay
# exit: 2
# error: {file}:5: comms.default.tau: Input should be greater than or equal to 0 (got -0.1)
extends: ../../scenarios/ch4_example_c.yaml
comms: {default: {model: constant, tau: -0.1}}
