# The seed's Sec. 2.5.2 formation (ch2_formation_ships.yaml) with the hulls colliding: MuJoCo's
# contacts act between the ships. f1 and f4 meet at t = 0.49 s; the formation still forms.
# Run:  mjsync run scenarios/ch2_formation_ships_contacts.yaml
extends: ch2_formation_ships.yaml
name: ch2_formation_ships_contacts
description: >
  ch2_formation_ships with plant.contacts: true (hull geoms of different ships collide).
plant: {kind: cybership2, contacts: true}
