"""One seeded generator per scenario, split per named source.

Every random source (channel delays, sensing, random disturbances, sweep samples) asks for its
own stream by a stable name, so that adding a source does not shift the numbers of another and
a run is bit-identical for the same seed.
"""

from __future__ import annotations

import zlib

import numpy as np


def stream(seed: int, *names: str | int) -> np.random.Generator:
    """Generator for the source `names` under scenario seed `seed` (stable across runs)."""
    key = [int(seed)] + [zlib.crc32(n.encode()) if isinstance(n, str) else int(n) for n in names]
    return np.random.default_rng(np.random.SeedSequence(key))
