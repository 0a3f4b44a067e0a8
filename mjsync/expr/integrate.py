"""A trajectory from its start and its acceleration: q(t) = q0 + qd0 t + int_0^t int_0^s a.

The double integral is taken symbolically (sympy), so q, q' and q'' = a are exact; an
acceleration sympy cannot integrate in closed form (e.g. with min, max, step, where, abs) is an
ExprError.
"""

from __future__ import annotations

import sympy

from mjsync.expr.core import ExprError, T
from mjsync.expr.evaluate import Expr

_S = sympy.Symbol("s", real=True)


def _integral(x: sympy.Expr, text: str) -> sympy.Expr:
    """int_0^t x(s) ds."""
    out = sympy.integrate(x.subs(T, _S), (_S, 0, T))
    if out.has(sympy.Integral) or out.has(sympy.Piecewise):
        raise ExprError("cannot integrate it in closed form: give the trajectory instead",
                        text=text)  # fmt: skip
    return out


def from_acceleration(a: Expr, q0: float, qd0: float) -> Expr:
    """q(t) with q(0) = q0, q'(0) = qd0, q'' = a."""
    v = sympy.nsimplify(qd0, rational=True) + _integral(a.sympy, a.text)
    q = sympy.nsimplify(q0, rational=True) + _integral(v, a.text)
    return Expr(sympy.expand(q))
