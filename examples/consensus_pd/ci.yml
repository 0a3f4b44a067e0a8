# A GitHub Actions job for a package like this one: install mjsync and the package, then hold
# the law to its scenario's checks and to the locality rule (exit 1 on a failed check).
name: mjsync
on: [push, pull_request]
jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with: {python-version: "3.11"}
      - run: pip install "mjsync @ git+https://github.com/OWNER/mjsync" -e .
      - run: mjsync list controllers
      - run: mjsync check-locality scenarios/ch2_sync_consensus_pd.yaml
      - run: mjsync check scenarios/ch2_sync_consensus_pd.yaml --out runs
