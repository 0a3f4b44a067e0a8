"""A user's metric: a number (or one per coordinate) of a run over a window, named in a
scenario's `metrics:` by `metric: package.module:Class` or by an entry point of the group
"mjsync.metrics" (its name as the key). It gets what the built-ins get: the run's `Result`
(t (K,), q, q', error (K, N, m), u (K, N, m), ...) restricted to the instance's followers, and
its closed window [t1, t2] (s)."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from mjsync.plugins import Registry

if TYPE_CHECKING:
    from mjsync.runner import Result


class Metric:
    """Subclasses set `name`, `description`, the built-in metric whose default window they
    take (`window`), and `__call__`."""

    name: ClassVar[str]
    description: ClassVar[str] = ""
    window: ClassVar[str] = "J"

    def __call__(self, result: Result, window: tuple[float, float]) -> float | list[float]:
        raise NotImplementedError


# no built-ins here (those are mjsync.metrics' functions): entry points or package.module:Class
METRIC_PLUGINS = Registry("metric", "mjsync.metrics", Metric, dict, instances=True)
