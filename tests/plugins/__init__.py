"""Plugins as the tests load them: a law that breaks the locality rule on purpose, and the
example package examples/consensus_pd, importable here without installing it."""

import sys
from pathlib import Path

EXAMPLE_SRC = Path(__file__).resolve().parents[2] / "examples" / "consensus_pd" / "src"
if str(EXAMPLE_SRC) not in sys.path:
    sys.path.insert(0, str(EXAMPLE_SRC))
