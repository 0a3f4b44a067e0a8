"""Printing: str() in the language, and exact numpy code for lambdify."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import reduce
from typing import Any

import numpy as np
import sympy
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

from mjsync.expr.core import _S, T

# ---------------------------------------------------------------------------------------------
# Printing: str() in the language, and numpy code for lambdify
# ---------------------------------------------------------------------------------------------


def _print_rational_mul(printer: Any, expr: sympy.Expr) -> str | None:
    """p/q*x as ``p*x/q`` (None if the coefficient is no such rational): a division by q, as
    written in ``t/40``, rather than a product with a rounded 1/q; the text re-parses to the
    same expression (sympy's ``x/(2*(a + b))`` would re-parse as ``x/(2*a + 2*b)``)."""
    c, rest = expr.as_coeff_Mul()
    if not (c.is_Rational and c.q != 1 and c.q < 2**53 and abs(c.p) < 2**53):
        return None
    sign = "-" if c < 0 else ""
    num = printer.parenthesize(sympy.Mul(abs(c.p), rest), PRECEDENCE["Mul"], strict=True)
    return f"{sign}{num}/{c.q}"


def _float_literal(x: float) -> str:
    """`x` as Python source that reads back exactly (repr), or numpy's inf/nan."""
    if math.isfinite(x):
        return repr(x)
    return "numpy.nan" if math.isnan(x) else ("numpy.inf" if x > 0 else "(-numpy.inf)")


def _as_float(x: sympy.Expr) -> float:
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


class _StrPrinter(StrPrinter):
    """Prints an expression in the language of this module (it re-parses, with the internal
    function sign)."""

    def _print_Float(self, expr: sympy.Float) -> str:
        return repr(float(expr))

    def _print_Mul(self, expr: sympy.Expr) -> str:
        return _print_rational_mul(self, expr) or super()._print_Mul(expr)

    def _print_Exp1(self, expr: sympy.Expr) -> str:
        return "e"

    def _print_RealAbs(self, expr: sympy.Expr) -> str:
        return f"abs({self._print(expr.args[0])})"

    _print_Abs = _print_RealAbs

    def _print_RealSign(self, expr: sympy.Expr) -> str:
        return f"sign({self._print(expr.args[0])})"

    _print_sign = _print_RealSign

    def _print_Heaviside(self, expr: sympy.Expr) -> str:
        if len(expr.args) > 1 and expr.args[1] == 1:
            return f"step({self._print(expr.args[0])})"
        return super()._print_Heaviside(expr)  # pragma: no cover (not made here)

    def _print_RealMin(self, expr: sympy.Expr) -> str:
        return f"min({', '.join(self._print(a) for a in expr.args)})"

    def _print_RealMax(self, expr: sympy.Expr) -> str:
        return f"max({', '.join(self._print(a) for a in expr.args)})"

    def _print_RealAtan2(self, expr: sympy.Expr) -> str:
        return f"atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"

    def _print_Piecewise(self, expr: sympy.Piecewise) -> str:
        *pairs, (last, cond) = expr.args
        if cond != sympy.true:  # pragma: no cover (this module always ends with a default)
            return super()._print_Piecewise(expr)
        out = self._print(last)
        for e, c in reversed(pairs):
            out = f"where({self._print(c)}, {self._print(e)}, {out})"
        return out

    def _print_Relational(self, expr: Any) -> str:
        prec = PRECEDENCE["Relational"]
        lhs = self.parenthesize(expr.lhs, prec)
        rhs = self.parenthesize(expr.rhs, prec)
        return f"{lhs} {expr.rel_op} {rhs}"

    def _print_And(self, expr: Any) -> str:
        return " and ".join(self._cond(a, sympy.Or) for a in expr.args)

    def _print_Or(self, expr: Any) -> str:
        return " or ".join(self._cond(a, sympy.And) for a in expr.args)

    def _print_Not(self, expr: Any) -> str:
        return f"not {self._cond(expr.args[0], sympy.And, sympy.Or)}"

    def _cond(self, c: Any, *paren: type) -> str:
        s = self._print(c)
        return f"({s})" if isinstance(c, paren) else s


class _NumPyPrinter(NumPyPrinter):
    """numpy code for lambdify: numbers printed exactly (no 15-digit Floats), a rational
    coefficient as a division (t/40, not (1/40)*t), and every function broadcasting."""

    def _print_Float(self, expr: sympy.Float) -> str:
        return _float_literal(float(expr))

    def _print_Integer(self, expr: sympy.Integer) -> str:
        n = int(expr)
        return str(n) if abs(n) < 2**53 else _float_literal(_as_float(expr))

    def _print_Rational(self, expr: sympy.Rational) -> str:
        p, q = int(expr.p), int(expr.q)
        if abs(p) < 2**53 and q < 2**53:
            return f"{p}/{q}"
        return _float_literal(_as_float(expr))

    def _print_Mul(self, expr: sympy.Expr) -> str:
        return _print_rational_mul(self, expr) or super()._print_Mul(expr)

    def _call(self, fn: str, *args: Any) -> str:
        return f"{self._module_format(fn)}({', '.join(self._print(a) for a in args)})"

    def _print_RealAbs(self, expr: sympy.Expr) -> str:
        return self._call("numpy.abs", *expr.args)

    def _print_RealSign(self, expr: sympy.Expr) -> str:
        return self._call("numpy.sign", *expr.args)

    def _print_RealAtan2(self, expr: sympy.Expr) -> str:
        return self._call("numpy.arctan2", *expr.args)

    def _print_Heaviside(self, expr: sympy.Expr) -> str:
        h0 = expr.args[1] if len(expr.args) > 1 else _S.Half
        return self._call("numpy.heaviside", expr.args[0], h0)

    def _nested(self, fn: str, args: Sequence[Any]) -> str:
        f = self._module_format(fn)
        return reduce(
            lambda acc, a: f"{f}({acc}, {self._print(a)})", args[1:], self._print(args[0])
        )

    def _print_RealMin(self, expr: sympy.Expr) -> str:
        return self._nested("numpy.minimum", expr.args)

    def _print_RealMax(self, expr: sympy.Expr) -> str:
        return self._nested("numpy.maximum", expr.args)

    def _print_And(self, expr: Any) -> str:
        return self._nested("numpy.logical_and", expr.args)

    def _print_Or(self, expr: Any) -> str:
        return self._nested("numpy.logical_or", expr.args)

    def _print_Not(self, expr: Any) -> str:
        return self._call("numpy.logical_not", *expr.args)

    def _print_Piecewise(self, expr: sympy.Piecewise) -> str:
        *pairs, (last, cond) = expr.args
        where = self._module_format("numpy.where")
        if cond == sympy.true:
            out = self._print(last)
        else:  # pragma: no cover (this module always ends with a default)
            pairs.append((last, cond))
            out = self._module_format("numpy.nan")
        for e, c in reversed(pairs):
            out = f"{where}({self._print(c)}, {self._print(e)}, {out})"
        return out


def _str(x: sympy.Expr) -> str:
    return _StrPrinter().doprint(x)


def _lambdify(
    exprs: Sequence[sympy.Expr], keep: int | None = None
) -> Callable[[np.ndarray], list[Any]]:
    """numpy code for exprs; the ones from `keep` on (derivatives) share their common
    subexpressions (sympy.cse), the first `keep` (values) are printed as they are, so that a
    value computed with its derivatives has the bits of the value computed alone."""
    keep = len(exprs) if keep is None else keep

    def cse(es: Sequence[sympy.Expr]) -> tuple[list[Any], list[sympy.Expr]]:
        if keep >= len(es):
            return [], list(es)
        reps, reduced = sympy.cse(list(es[keep:]))
        return reps, [*es[:keep], *reduced]

    return sympy.lambdify(
        T, list(exprs), modules="numpy", printer=_NumPyPrinter, docstring_limit=0, cse=cse
    )
