# bad input: YAML aliases that would expand to 3^11 strings
# exit: 2
# error: {file}:5: description: Input should be a valid string (and 11 more errors)
extends: ../../scenarios/ch2_sync_rise.yaml
description: &a0 [lol, lol]
x1: &a1 [*a0, *a0, *a0]
x2: &a2 [*a1, *a1, *a1]
x3: &a3 [*a2, *a2, *a2]
x4: &a4 [*a3, *a3, *a3]
x5: &a5 [*a4, *a4, *a4]
x6: &a6 [*a5, *a5, *a5]
x7: &a7 [*a6, *a6, *a6]
x8: &a8 [*a7, *a7, *a7]
x9: &a9 [*a8, *a8, *a8]
x10: &a10 [*a9, *a9, *a9]
x11: &a11 [*a10, *a10, *a10]
