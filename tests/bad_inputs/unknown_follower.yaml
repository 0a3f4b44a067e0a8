# bad input: an edge to a follower that does not exist
# exit: 2
# error: {file}:6: network.edges[2]: unknown follower 'f9' (followers: f1, f2, f3, f4)
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  edges: [[f1, f2], [f1, f3], [f2, f9], [f3, f4]]
