# bad input: a pin to a leader that does not exist (names are case-sensitive)
# exit: 2
# error: {file}:6: network.pins.f1.l: unknown leader 'l' (did you mean 'L'? leaders: L)
extends: ../../scenarios/ch2_sync_rise.yaml
network:
  pins: {f1: {l: 4.0}}
