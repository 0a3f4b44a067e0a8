"""An expression affine in named variables: e = c_0 + sum_k c_k x_k, the c's free of the x's.

For forces that depend on a plant's state (the seed's Sec. 3.4 disturbance
[u sin(0.5 t), 0.5 v sin(2.5 t), 0.2 w rand] in surge, sway, heave): the coefficients depend on
t (and rand()) only, so they can be tabulated ahead of the loop and the state enters at each
physics step as a product.
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy

from mjsync.expr.core import ExprError
from mjsync.expr.evaluate import Expr


def affine(e: Expr, variables: Sequence[str]) -> tuple[sympy.Expr, list[sympy.Expr]]:
    """(c_0, [c_k]) with e = c_0 + sum_k c_k x_k; ExprError if e is not affine in them."""
    syms = [sympy.Symbol(v, real=True) for v in variables]
    x = sympy.expand(e.sympy)
    coefs = [sympy.diff(x, s) for s in syms]
    for v, c in zip(variables, coefs, strict=True):
        if c.free_symbols & set(syms):
            raise ExprError(f"must be affine in {', '.join(variables)} (not so in {v})",
                            text=e.text)  # fmt: skip
    c0 = x.subs(dict.fromkeys(syms, 0))
    if sympy.expand(c0 + sum(c * s for c, s in zip(coefs, syms, strict=True)) - x) != 0:
        raise ExprError(f"must be affine in {', '.join(variables)}", text=e.text)
    return sympy.simplify(c0), [sympy.simplify(c) for c in coefs]
