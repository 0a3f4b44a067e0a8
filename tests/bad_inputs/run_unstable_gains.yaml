# bad input: gains that make the loop unstable (the run diverges)
# exit: 3
# error: {file}: diverged at t = 0.0070 s: agent f1: |qd| = 3.31e+04 exceeds 10000
extends: ../../scenarios/ch2_sync_rise.yaml
controller:
  type: rise
  gains: {k: 400, alpha1: 5, alpha2: 5, chi: 10}
