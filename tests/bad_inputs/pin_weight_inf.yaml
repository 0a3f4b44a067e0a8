# bad input: an infinite pin weight
# exit: 2
# error: {file}:6: network.pins.f1.L: pin weight must be finite and > 0, got inf
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  pins: {f1: {L: .inf}}
