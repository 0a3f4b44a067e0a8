# bad input: an infinite edge weight
# exit: 2
# error: {file}:6: network.edges[0]: weight must be finite and > 0, got inf
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  edges: [[f1, f2, .inf], [f1, f3], [f2, f3], [f3, f4]]
