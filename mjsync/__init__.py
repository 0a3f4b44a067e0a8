"""mjsync: a MuJoCo scenario benchmark for decentralized control (Klotz 2015)."""

__version__ = "0.1.0"
