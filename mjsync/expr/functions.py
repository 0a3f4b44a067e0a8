"""Real abs, sign, atan2, min and max as sympy functions (sympy's own assume complex
arguments or are slow to differentiate with many arguments)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

import sympy
from sympy.core.function import ArgumentIndexError

from mjsync.expr.core import _S

# ---------------------------------------------------------------------------------------------
# Real abs and sign (sympy's Abs and sign assume complex arguments: their derivatives of, e.g.,
# abs(log(t)) bring in re, im and unevaluated Derivative objects)
# ---------------------------------------------------------------------------------------------


class RealAbs(sympy.Function):
    """|x| of a real x; d/dx = sign(x)."""

    nargs = 1

    @classmethod
    def eval(cls, x: sympy.Expr) -> sympy.Expr | None:
        if x.is_Number:
            return abs(x)
        if x.is_extended_nonnegative:
            return x
        if x.is_extended_nonpositive:
            return -x
        if x.could_extract_minus_sign():
            return cls(-x)
        return None

    def fdiff(self, argindex: int = 1) -> sympy.Expr:
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        return RealSign(self.args[0])

    def _eval_is_extended_real(self) -> bool:
        return True

    def _eval_is_extended_nonnegative(self) -> bool:
        return True


class RealSign(sympy.Function):
    """sign(x) of a real x (-1, 0 or 1); d/dx = 0 (the jump is ignored)."""

    nargs = 1

    @classmethod
    def eval(cls, x: sympy.Expr) -> sympy.Expr | None:
        if x.is_extended_positive:
            return _S.One
        if x.is_extended_negative:
            return _S.NegativeOne
        if x.is_zero:
            return _S.Zero
        if x.could_extract_minus_sign():
            return -cls(-x)
        return None

    def fdiff(self, argindex: int = 1) -> sympy.Expr:
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        return _S.Zero

    def _eval_is_extended_real(self) -> bool:
        return True


class RealAtan2(sympy.Function):
    """atan2(y, x), kept as written (sympy's atan2 rewrites atan2(y, 3e-170) as
    atan(3.3e169*y), whose derivatives overflow); d/dy = x/(x^2 + y^2), d/dx = -y/(x^2 + y^2).
    Of two constants it is their float value (see _Converter.math_constant)."""

    nargs = 2

    def fdiff(self, argindex: int = 1) -> sympy.Expr:
        y, x = self.args
        if argindex == 1:
            return x / (x**2 + y**2)
        if argindex == 2:
            return -y / (x**2 + y**2)
        raise ArgumentIndexError(self, argindex)

    def _eval_is_extended_real(self) -> bool:
        return True


class _RealMinMax(sympy.Function):
    """min or max of real arguments (nested ones flattened, duplicates and all but the least or
    greatest of the comparable constants dropped). d/d(arg i) is 1 where arg i is the least
    (greatest) one and is before every other that ties with it, else 0: a piecewise derivative
    of the size of the arguments squared. (sympy's Min and Max compare every pair of arguments
    when built, and their derivatives nest Min/Max of the others: slow beyond a few arguments.)
    """

    _strict: ClassVar[Callable[..., Any]]  # the relation "arg i is before an earlier one"
    _weak: ClassVar[Callable[..., Any]]  # "arg i is not after a later one"

    @classmethod
    def eval(cls, *args: sympy.Expr) -> sympy.Expr | None:
        flat: list[sympy.Expr] = []
        for a in args:
            flat.extend(a.args if isinstance(a, cls) else (a,))
        keep = list(dict.fromkeys(flat))
        best: sympy.Expr | None = None
        beaten: list[sympy.Expr] = []  # comparable constants decided not to be the result
        for a in [a for a in keep if a.is_comparable]:
            if best is None:
                best = a
            elif (r := cls._weak(a, best)) == sympy.true:
                beaten.append(best)
                best = a
            elif r == sympy.false:
                beaten.append(a)
        keep = [a for a in keep if a not in beaten]
        if len(keep) == 1:
            return keep[0]
        return cls(*keep) if keep != list(args) else None

    def fdiff(self, argindex: int = 1) -> sympy.Expr:
        i = argindex - 1
        a = self.args
        conds = [
            (self._strict if j < i else self._weak)(a[i], a[j], evaluate=False)
            for j in range(len(a))
            if j != i
        ]
        return sympy.Piecewise((_S.One, sympy.And(*conds)), (_S.Zero, True))

    def _eval_is_extended_real(self) -> bool:
        return True


class RealMin(_RealMinMax):
    _strict = sympy.Lt
    _weak = sympy.Le


class RealMax(_RealMinMax):
    _strict = sympy.Gt
    _weak = sympy.Ge
