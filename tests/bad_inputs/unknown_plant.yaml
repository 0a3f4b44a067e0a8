# bad input: a misspelled plant kind
# exit: 2
# error: {file}:5: plant.kind: unknown plant kind 'two_link_armm' (did you mean 'two_link_arm'? known: cybership2, point_mass, remus100, two_link_arm, unit_coriolis; or package.module:Class)
extends: ../../scenarios/ch2_sync_rise.yaml
plant: {kind: two_link_armm}
