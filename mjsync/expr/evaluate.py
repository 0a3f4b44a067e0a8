"""Expr and VectorExpr: parsed expressions, their derivatives and vectorised evaluation."""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
import sympy

from mjsync.expr.core import ExprError
from mjsync.expr.derivatives import _ORDINAL, _differentiate
from mjsync.expr.parse import _parse_sympy, _why
from mjsync.expr.printing import _as_float, _lambdify, _str


def _format_t(t: float) -> str:
    s = repr(float(t))
    return s[:-2] if s.endswith(".0") else s


class _Compiled:
    """The lambdified function of a list of expressions, run on a 1-D array of t: returns the
    values as an array of shape (blocks, len(t), n) (the list split into `blocks` of n)."""

    __slots__ = ("blocks", "fn", "n")

    def __init__(self, exprs: Sequence[sympy.Expr], blocks: int = 1) -> None:
        self.n = len(exprs) // blocks
        self.fn = _lambdify(exprs, keep=self.n)
        self.blocks = blocks

    def __call__(self, t: np.ndarray, texts: Sequence[str]) -> np.ndarray:
        out = np.empty((self.blocks, t.shape[0], self.n))
        try:
            with np.errstate(all="ignore"):
                for k, v in enumerate(self.fn(t)):
                    if np.iscomplexobj(v):  # not expected (complex constants are refused)
                        v = np.where(np.imag(v) == 0, np.real(v), np.nan)
                    out[k // self.n, :, k % self.n] = v  # broadcasts constants
        except (ArithmeticError, ValueError, TypeError) as exc:  # not expected: numpy ufuncs
            raise ExprError(f"cannot evaluate ({_why(exc)})", text=", ".join(texts)) from None
        return out


def _not_finite(out: np.ndarray) -> tuple[int, int, int] | None:
    """(block, row, entry) of the first non-finite value of `out` (blocks, len(t), n) in time,
    then in block and entry order; None if all are finite."""
    finite = np.isfinite(out)
    if finite.all():
        return None
    bad = ~finite
    row = int(np.argmax(bad.any(axis=(0, 2))))
    block, entry = (int(i) for i in np.argwhere(bad[:, row, :])[0])
    return block, row, entry


def _as_times(t: Any) -> np.ndarray:
    ta = np.asarray(t, dtype=float)
    if ta.ndim != 1:
        raise ValueError(f"needs a 1-D array of t, got shape {ta.shape}")
    return ta


# ---------------------------------------------------------------------------------------------
# Public classes
# ---------------------------------------------------------------------------------------------


class Expr:
    """A parsed expression in t: the sympy expression `sympy`, the `text` it came from."""

    __slots__ = ("_fn", "sympy", "text")

    def __init__(self, x: sympy.Expr, text: str | None = None) -> None:
        self.sympy: sympy.Expr = x
        self.text: str = _str(x) if text is None else text
        self._fn: _Compiled | None = None

    @property
    def is_constant(self) -> bool:
        return not self.sympy.free_symbols

    def diff(self) -> Expr:
        """The exact d/dt (its text is the printed derivative)."""
        return Expr(_differentiate(self.sympy, self.text))

    def evaluate(self, t: float | np.ndarray) -> float | np.ndarray:
        """The value at a float t, or at every element of an array of t (same shape).

        Raises :class:`ExprError` where the value is not finite (a domain error, a division by
        zero, an overflow), naming the first such t.
        """
        if self._fn is None:
            self._fn = _Compiled([self.sympy])
        ta = np.asarray(t, dtype=float)
        flat = ta.reshape(-1)
        out = self._fn(flat, [self.text])
        bad = _not_finite(out)
        if bad is not None:
            row = bad[1]
            raise ExprError(
                f"not finite at t = {_format_t(flat[row])} s (got {float(out[0, row, 0])!r})",
                text=self.text,
            )
        values = out[0, :, 0]
        return float(values[0]) if ta.ndim == 0 else values.reshape(ta.shape)

    def __str__(self) -> str:
        return _str(self.sympy)

    def __repr__(self) -> str:
        return f"Expr({str(self)!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Expr) and self.sympy == other.sympy

    def __hash__(self) -> int:
        return hash(self.sympy)


class VectorExpr:
    """A vector of expressions in t (e.g. a leader trajectory q_L(t) in R^m) with its exact
    first and second derivatives, built (and checked) at construction."""

    __slots__ = ("_all", "_values", "d1_exprs", "d2_exprs", "exprs")

    def __init__(self, exprs: Sequence[Expr]) -> None:
        if len(exprs) == 0:
            raise ExprError("a vector of expressions needs at least one entry")
        self.exprs: tuple[Expr, ...] = tuple(exprs)
        d1: list[Expr] = []
        d2: list[Expr] = []
        for i, e in enumerate(self.exprs):
            try:
                x1 = _differentiate(e.sympy, e.text, 1)
                x2 = _differentiate(x1, e.text, 2)
            except ExprError as exc:
                raise exc.with_index(i) from None
            d1.append(Expr(x1))
            d2.append(Expr(x2))
        self.d1_exprs: tuple[Expr, ...] = tuple(d1)
        self.d2_exprs: tuple[Expr, ...] = tuple(d2)
        self._values = _Compiled([e.sympy for e in self.exprs])
        every = self.exprs + self.d1_exprs + self.d2_exprs
        self._all = _Compiled([e.sympy for e in every], blocks=3)

    @classmethod
    def from_strings(cls, texts: Sequence[str | float | int]) -> VectorExpr:
        """Parse each entry (a string, or a number taken as a constant).

        An :class:`ExprError` names the failing entry (``entry 1: in "...": ...``; attribute
        ``index``).
        """
        if isinstance(texts, str | bytes) or not isinstance(texts, Sequence):
            raise ExprError(f"expected a list of expressions, got {type(texts).__name__}")
        exprs: list[Expr] = []
        for i, item in enumerate(texts):
            try:
                exprs.append(_entry(item))
            except ExprError as exc:
                raise exc.with_index(i) from None
        return cls(exprs)

    @property
    def dim(self) -> int:
        return len(self.exprs)

    def __len__(self) -> int:
        return len(self.exprs)

    @property
    def texts(self) -> tuple[str, ...]:
        return tuple(e.text for e in self.exprs)

    def value(self, t: float) -> np.ndarray:
        """q(t), shape (dim,)."""
        return self.evaluate(np.array([t], dtype=float))[0]

    def d1(self, t: float) -> np.ndarray:
        """Exact dq/dt at t, shape (dim,)."""
        return self._derivative(t, 1)

    def d2(self, t: float) -> np.ndarray:
        """Exact d^2q/dt^2 at t, shape (dim,)."""
        return self._derivative(t, 2)

    def _derivative(self, t: float, order: int) -> np.ndarray:
        ta = np.array([t], dtype=float)
        out = self._all(ta, self.texts)
        self._check(out[order : order + 1], ta, first_block=order)
        return out[order, 0]

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """q at every element of the 1-D array `t`, shape (len(t), dim) (no derivatives)."""
        ta = _as_times(t)
        out = self._values(ta, self.texts)
        self._check(out, ta)
        return out[0]

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at every element of the 1-D array `t`, each of shape (len(t), dim)."""
        ta = _as_times(t)
        out = self._all(ta, self.texts)
        self._check(out, ta)
        return out[0], out[1], out[2]

    def _check(self, out: np.ndarray, t: np.ndarray, first_block: int = 0) -> None:
        """Raise the ExprError of the first non-finite value in `out` (blocks from
        `first_block` on: values, first and second derivatives)."""
        bad = _not_finite(out)
        if bad is None:
            return
        block, row, i = bad
        block += first_block
        what = ""
        if block:
            d = (self.d1_exprs, self.d2_exprs)[block - 1][i]
            what = f"{_ORDINAL[block]} derivative '{d.text}' "
        raise ExprError(
            f"{what}not finite at t = {_format_t(t[row])} s "
            f"(got {float(out[block - first_block, row, i])!r})",
            text=self.exprs[i].text,
            index=i,
        )

    def __repr__(self) -> str:
        return f"VectorExpr({list(self.texts)!r})"


def _entry(item: object) -> Expr:
    if isinstance(item, str):
        return parse(item)
    if isinstance(item, numbers.Integral) and not isinstance(item, bool | np.bool_):
        n = int(item)
        if not math.isfinite(_as_float(sympy.Integer(n))):
            raise ExprError("integer constant too large")
        return Expr(sympy.Integer(n), str(n))
    if isinstance(item, numbers.Real) and not isinstance(item, bool | np.bool_):
        x = float(item)
        if not math.isfinite(x):
            raise ExprError(f"non-finite constant {item!r}")
        return Expr(sympy.Float(x), repr(x))
    raise ExprError(f"expected a string or a number, got {type(item).__name__} {item!r}")


def parse(
    text: str,
    *,
    allow_internal: bool = False,
    variables: Sequence[str] = (),
    random: bool = False,
) -> Expr:
    """Parse `text` into an :class:`Expr`; raise :class:`ExprError` if it is not allowed.

    `allow_internal` also accepts the internal function ``sign`` (of derivatives of ``abs``), so
    that ``str()`` of any derivative re-parses. `variables` are names allowed beside t (real
    symbols of those names, e.g. a plant's body velocities), `random` allows ``rand()`` (the
    symbol `RAND`: a uniform draw in [-1, 1], made by whoever evaluates the expression).
    """
    syms = {v: sympy.Symbol(v, real=True) for v in variables}
    return Expr(_parse_sympy(text, allow_internal, syms, random), text)
