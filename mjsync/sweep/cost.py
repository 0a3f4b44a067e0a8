"""A sweep's cost: one metric (`cost: J`, the seed's protocol) or an expression of a sample's
scalar metrics in the scenario expression language, e.g. `cost: J + 1e-6 * effort_tv` (a price
on switching). Parsed by `mjsync.expr` (no user text is evaluated), compiled once per process.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from functools import cache

import sympy

from mjsync.expr import ExprError, parse


def is_metric(text: str) -> bool:
    """Whether the cost is one metric's name (not an expression)."""
    return text.isidentifier()


def check(text: str, names: Sequence[str]) -> None:
    """ExprError unless `text` is an expression of the metrics `names` only (no t)."""
    used = parse(text, variables=names).sympy.free_symbols
    if any(s.name not in names for s in used):
        raise ValueError("a cost expression may use the sample's metrics, not t")


@cache
def _compiled(text: str, names: tuple[str, ...]) -> Callable[..., float]:
    x = parse(text, variables=names).sympy
    syms = sorted(x.free_symbols, key=lambda s: s.name)
    fn = sympy.lambdify(syms, x, modules="math")
    order = tuple(s.name for s in syms)
    return lambda values: fn(*(values[n] for n in order))


def cost_of(text: str, values: Mapping[str, object]) -> float:
    """The cost of a sample with these metric values (NaN where a metric it uses is not a
    finite number)."""
    if is_metric(text):
        v = values[text]
        return float(v) if isinstance(v, int | float) else math.nan
    names = tuple(sorted(k for k, v in values.items() if isinstance(v, int | float)))
    try:
        return float(_compiled(text, names)(values))
    except (ExprError, ValueError, OverflowError, ZeroDivisionError):
        return math.nan
