"""Derivatives in t, piecewise (the DiracDelta of jumps dropped), with a size guard."""

from __future__ import annotations

import sympy

from mjsync.expr.core import _NOT_FINITE, _S, MAX_DERIVATIVE_NODES, ExprError, T
from mjsync.expr.parse import _not_float, _why

# ---------------------------------------------------------------------------------------------
# Derivatives
# ---------------------------------------------------------------------------------------------

_ORDINAL = {1: "first", 2: "second"}


def _derivative_size(x: sympy.Basic) -> tuple[int, int]:
    """(tree size of `x`, a rough upper bound of the tree size of d/dt x), without computing
    it: the product and chain rules copy a node once for each argument that depends on t."""
    if not x.args:
        return 1, (1 if x == T else 0)
    kids = [_derivative_size(a) for a in x.args]
    size = 1 + sum(k[0] for k in kids)
    if isinstance(x, sympy.Add):
        return size, 1 + sum(k[1] for k in kids)
    if isinstance(x, sympy.Piecewise):  # the conditions are copied, not differentiated
        return size, size + sum(_derivative_size(e)[1] for e, _ in x.args)
    return size, 1 + sum(size + k[1] for k in kids if k[1])


def _differentiate(x: sympy.Expr, text: str, order: int = 1) -> sympy.Expr:
    """d/dt of `x` (the `order`-th derivative of the expression `text`, for messages), with the
    DiracDelta of jumps dropped. Refused (before sympy spends minutes on it) if it would have
    more than MAX_DERIVATIVE_NODES nodes."""
    what = f"{_ORDINAL.get(order, f'{order}th')} derivative"
    if _derivative_size(x)[1] > MAX_DERIVATIVE_NODES:
        raise ExprError(f"{what} too large (more than {MAX_DERIVATIVE_NODES} nodes)", text=text)
    try:
        dx = sympy.diff(x, T)
    except Exception as exc:  # sympy's own failures
        raise ExprError(f"cannot take the {what} ({_why(exc)})", text=text) from None
    if dx.has(sympy.DiracDelta):
        dx = dx.replace(sympy.DiracDelta, lambda *args: _S.Zero)
    n = sum(1 for _ in sympy.preorder_traversal(dx))
    if n > MAX_DERIVATIVE_NODES:
        raise ExprError(
            f"{what} too large ({n} nodes, more than {MAX_DERIVATIVE_NODES})", text=text
        )
    if dx.has(sympy.Derivative):
        raise ExprError(f"cannot take the {what} (sympy left it unevaluated)", text=text)
    if dx.has(*_NOT_FINITE, _S.ImaginaryUnit) or _not_float(dx) is not None:
        raise ExprError(f"the {what} has a constant that is not a finite float", text=text)
    return dx
