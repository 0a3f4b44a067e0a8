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


class MetricError(Exception):
    """A user's metric that raised or returned what is not numbers (a run-time failure)."""


class Metric:
    """Subclasses set `name`, `description`, the built-in metric whose default window they
    take (`window`), whether they give one number per coordinate (`vector`), and
    `__call__`."""

    name: ClassVar[str]
    description: ClassVar[str] = ""
    window: ClassVar[str] = "J"
    vector: ClassVar[bool] = False

    def __call__(self, result: Result, window: tuple[float, float]) -> float | list[float]:
        raise NotImplementedError


def _window_known(cls: type) -> str | None:
    from mjsync.scenario import default_windows

    if cls.window not in default_windows(1.0):  # type: ignore[attr-defined]
        known = ", ".join(default_windows(1.0))
        return f"its window {cls.window!r} is no built-in metric's (known: {known})"  # type: ignore[attr-defined]
    return None


# no built-ins here (those are mjsync.metrics' functions): entry points or package.module:Class
METRIC_PLUGINS = Registry("metric", "mjsync.metrics", Metric, dict, instances=True,
                          required=("name",), check=_window_known)  # fmt: skip
