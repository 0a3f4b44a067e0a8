"""The batched simulation loop: its compiled interfaces (`abi`), MuJoCo from compiled code
(`ffi`), the kernel (`kernel`) and the hooks around the physics step (`hooks`). Importing it
first sets where numba caches the compiled functions (`cache`)."""

from mjsync.loop import cache as _cache  # noqa: F401  (before any compiled function is made)
