# bad input: a follower graph in two parts (Assumption 2.5)
# exit: 2
# error: {file}:5: network: follower graph is not connected: components {f1, f2} | {f3, f4} (Assumption 2.5 of the seed)
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  edges: [[f1, f2], [f3, f4]]
