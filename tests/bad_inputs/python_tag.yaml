# bad input: a YAML tag that would run Python
# exit: 2
# error: {file}:5: invalid YAML (column 7): could not determine a constructor for the tag 'tag:yaml.org,2002:python/object/apply:os.system'
extends: ../../scenarios/ch2_sync_rise.yaml
name: !!python/object/apply:os.system ['echo pwned']
