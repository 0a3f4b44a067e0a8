# bad input: a generated network of no agents
# exit: 2
# error: {file}:5: agents.count: Input should be greater than or equal to 1 (got 0)
extends: ../../scenarios/ch2_sync_rise.yaml
agents: {count: 0, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}}
