# bad input: a Latin-1 byte: the file is not UTF-8
# exit: 2
# error: {file}:5: not UTF-8 text: byte 0xe9 at offset 180
extends: ../../scenarios/ch2_sync_rise.yaml
description: café
