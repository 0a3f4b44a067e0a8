"""Where numba keeps mjsync's compiled kernels, and when they are stale.

numba checks a cached function against its own source file only, but the loop kernel compiles
in helpers from other files (the intrinsics of `ffi`, the laws' shared sums in
`controllers/base.py`): a change to one of those would leave stale machine code in use. So
mjsync's compiled functions are cached under one key, a hash of every source file of the
compiled packages (`loop`, `controllers`, `channels`, `plants`) and of the numba, llvmlite and numpy
versions: any change compiles them anew. The cache is the package's own
`__pycache__/kernels-<key>/` when writable, else the user's cache folder, else the temp folder.

This registers a cache locator with numba (`numba.core.caching`, an internal interface: numba's
version is pinned in pyproject.toml).
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

import llvmlite
import numba
import numpy as np
from numba.core.caching import CacheImpl, _CacheLocator

PACKAGE = Path(__file__).resolve().parents[1]  # mjsync/
COMPILED = ("loop", "controllers", "channels", "plants")


def kernel_key() -> str:
    """The hash of the compiled packages' sources and of the compiler's versions."""
    h = hashlib.sha256()
    for v in (numba.__version__, llvmlite.__version__, np.__version__, sys.version):
        h.update(v.encode())
    for sub in COMPILED:
        for f in sorted((PACKAGE / sub).glob("*.py")):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


KEY = kernel_key()


def _roots() -> list[Path]:
    user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "mjsync"
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    return [PACKAGE / "__pycache__", user, Path(tempfile.gettempdir()) / f"mjsync-{uid}"]


class KernelLocator(_CacheLocator):
    """Caches the functions defined in mjsync's compiled packages under `KEY`."""

    def __init__(self, py_func: object, py_file: str, root: Path) -> None:
        self._lineno = py_func.__code__.co_firstlineno  # type: ignore[attr-defined]
        self._path = root / f"kernels-{KEY}" / Path(py_file).parent.name

    def get_cache_path(self) -> str:
        return str(self._path)

    def get_source_stamp(self) -> str:
        return KEY

    def get_disambiguator(self) -> str:
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func: object, py_file: str) -> KernelLocator | None:
        path = Path(py_file).resolve()
        if path.parent.parent != PACKAGE or path.parent.name not in COMPILED:
            return None
        for root in _roots():
            self = cls(py_func, py_file, root)
            try:
                self.ensure_cache_path()
            except OSError:
                continue
            return self
        return None


if KernelLocator not in CacheImpl._locator_classes:
    CacheImpl._locator_classes.insert(0, KernelLocator)
