# bad input: an edge from a follower to itself
# exit: 2
# error: {file}:6: network.edges[4]: self-loop on follower 'f2'
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4], [f2, f2]]
