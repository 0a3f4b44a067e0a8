# bad input: the same undirected edge twice, with different weights
# exit: 2
# error: {file}:6: network.edges[4]: edge (f2, f1) listed twice
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4], [f2, f1, 5.0]]
