"""Safe expressions in one variable ``t``, built as sympy expressions, with exact derivatives.

Scenario files give time-varying quantities (leader trajectories q_L(t), disturbances d(t)) as
text such as ``"2*sin(2*t)"``. The text is parsed with :func:`ast.parse` and the syntax tree is
walked with a whitelist that builds a sympy expression node by node: no user text is ever handed
to ``eval``/``exec``, ``sympify`` or ``parse_expr``. (:func:`sympy.lambdify` compiles code that is
printed from that tree, which holds only numbers, ``t`` and numpy functions.)

The language:

* numbers (int or float literals; not bool, complex or strings), ``t``, ``pi`` and ``e``;
  unary ``+ -`` and binary ``+ - * / **``;
* ``sin cos tan exp log sqrt abs`` and ``step`` (one argument; ``step(x)`` is 1 for x >= 0, else
  0, e.g. a fault from 60 s on: ``3*step(t - 60)``), ``atan2(y, x)``, ``min(a, b, ...)``,
  ``max(a, b, ...)`` and ``where(c, a, b)`` (a where the condition c holds, else b);
* conditions, only as the first argument of ``where``: comparisons ``< <= > >= == !=`` (exact,
  in floats), chained (``0 <= t < 5``) or combined with ``and``, ``or``, ``not``. A comparison
  anywhere else is an error (``step`` makes 0/1 indicators).

Anything else is an :class:`ExprError` whose one-line message quotes the expression and gives
the 1-based column of the offending part, e.g.
``in "2*sin(2*t) + foo(t)": unknown function 'foo' at column 14``. So is a constant part that is
no finite real float: ``1/0``, ``sqrt(-1)``, ``log(0)``, ``9**9**9**9`` (constant powers are
checked in floats before sympy computes them; those whose exact value would be huge are taken as
floats).

Derivatives are :func:`sympy.diff` in t. With ``step abs min max where`` an expression is only
piecewise smooth, and its derivatives are taken piecewise, ignoring the jumps: step' = 0 (the
DiracDelta is dropped), abs(u)' = sign(u) u' with sign' = 0, min/max' = the derivative of the
least/greatest argument (of the first of tied ones), where(c, a, b)' = where(c, a', b'). A
derivative larger than MAX_DERIVATIVE_NODES nodes is refused (those of long products grow fast).

Evaluation runs numpy code from one :func:`sympy.lambdify` per vector of expressions (numbers
printed exactly), on an array of t (a float t is an array of one). A value that is not finite
(``log(1 - t)`` from t = 1 on) is an :class:`ExprError` naming the entry, the expression and the
first such t.
"""

from __future__ import annotations

import ast
import math
import numbers
import warnings
from collections.abc import Callable, Sequence
from functools import reduce
from typing import Any, ClassVar

import numpy as np
import sympy
from sympy.core.function import ArgumentIndexError
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

__all__ = [
    "MAX_DEPTH",
    "MAX_DERIVATIVE_NODES",
    "MAX_LENGTH",
    "Expr",
    "ExprError",
    "T",
    "VectorExpr",
    "parse",
]

MAX_LENGTH = 10_000  # characters of one expression
MAX_DEPTH = 100  # nesting levels of one parsed expression
MAX_DERIVATIVE_NODES = 10_000  # nodes of one derivative (those of long products grow fast)
_MAX_EXACT_BITS = 100_000  # a constant power is computed exactly only below about this size
_MAX_EXACT_EXPONENT = 1024  # a power of a non-constant with a larger rational exponent: a float
_TINY = 1e-300  # a constant power smaller than this is taken as its float value

T = sympy.Symbol("t", real=True)
"""The variable t of every expression."""

_S = sympy.S
_NOT_FINITE = (_S.NaN, _S.ComplexInfinity, _S.Infinity, _S.NegativeInfinity)


class ExprError(ValueError):
    """An expression that cannot be parsed, or cannot be evaluated.

    Attributes: ``text`` (the expression, if known), ``column`` (1-based, if known), ``reason``
    (the message without the ``in "..."`` prefix and the column) and ``index`` (entry of a
    :class:`VectorExpr`, if known).
    """

    def __init__(
        self,
        reason: str,
        *,
        text: str | None = None,
        column: int | None = None,
        index: int | None = None,
    ) -> None:
        self.reason = reason
        self.text = text
        self.column = column
        self.index = index
        msg = reason
        if column is not None:
            msg = f"{msg} at column {column}"
        if text is not None:
            msg = f'in "{_display(text)}": {msg}'
        if index is not None:
            msg = f"entry {index}: {msg}"
        super().__init__(msg)

    def with_index(self, index: int) -> ExprError:
        """The same error, attributed to entry `index` of a vector of expressions."""
        return ExprError(self.reason, text=self.text, column=self.column, index=index)

    def caret(self) -> str:
        """Two lines: the expression and a caret under the offending column ('' if unknown)."""
        if self.text is None or self.column is None:
            return ""
        return f"{_display(self.text)}\n{' ' * (self.column - 1)}^"


_WHITESPACE = {ord(c): " " for c in "\t\n\r\f\v"}


def _one_line(text: str) -> str:
    """`text` with whitespace characters as spaces (same length: columns are kept)."""
    return text.translate(_WHITESPACE)


def _display(text: str) -> str:
    """`text` for a one-line message: also other unprintable characters as '?'."""
    return "".join(c if c.isprintable() else "?" for c in _one_line(text))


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


# name -> (least, most arguments (None: any), builder); "where" is built by the converter.
_Builder = Callable[..., sympy.Expr]
_FUNCS: dict[str, tuple[int, int | None, _Builder]] = {
    "sin": (1, 1, sympy.sin),
    "cos": (1, 1, sympy.cos),
    "tan": (1, 1, sympy.tan),
    "exp": (1, 1, sympy.exp),
    "log": (1, 1, sympy.log),
    "sqrt": (1, 1, sympy.sqrt),
    "abs": (1, 1, RealAbs),
    "step": (1, 1, lambda x: sympy.Heaviside(x, 1)),
    "atan2": (2, 2, RealAtan2),
    "min": (2, None, RealMin),
    "max": (2, None, RealMax),
    "where": (3, 3, sympy.Piecewise),
    "sign": (1, 1, RealSign),  # internal: in derivatives of abs (parse(allow_internal=True))
}
_INTERNAL_FUNCS = frozenset({"sign"})
_MATH: dict[str, Callable[..., float]] = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "exp": math.exp,
    "log": math.log,
    "sqrt": math.sqrt,
    "atan2": math.atan2,
}
USER_FUNCTIONS = frozenset(_FUNCS) - _INTERNAL_FUNCS
_CONSTANTS: dict[str, tuple[sympy.Expr, float]] = {
    "pi": (sympy.pi, math.pi),
    "e": (_S.Exp1, math.e),
}

_BINOPS: dict[type[ast.operator], Callable[[Any, Any], sympy.Expr]] = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}
_BAD_BINOPS: dict[type[ast.operator], str] = {
    ast.FloorDiv: "//",
    ast.Mod: "%",
    ast.MatMult: "@",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.BitOr: "|",
    ast.BitXor: "^",
    ast.BitAnd: "&",
}
_BAD_UNARY: dict[type[ast.unaryop], str] = {ast.Not: "not", ast.Invert: "~"}
_COMPARE: dict[type[ast.cmpop], Callable[[Any, Any], Any]] = {
    ast.Lt: sympy.Lt,
    ast.LtE: sympy.Le,
    ast.Gt: sympy.Gt,
    ast.GtE: sympy.Ge,
    ast.Eq: sympy.Eq,
    ast.NotEq: sympy.Ne,
}
_BAD_COMPARE: dict[type[ast.cmpop], str] = {
    ast.In: "in",
    ast.NotIn: "not in",
    ast.Is: "is",
    ast.IsNot: "is not",
}
_KINDS: dict[type[ast.AST], str] = {
    ast.Attribute: "attribute access",
    ast.Subscript: "subscript",
    ast.Lambda: "lambda",
    ast.List: "list",
    ast.Tuple: "tuple",
    ast.Set: "set",
    ast.Dict: "dict",
    ast.ListComp: "comprehension",
    ast.SetComp: "comprehension",
    ast.DictComp: "comprehension",
    ast.GeneratorExp: "generator expression",
    ast.IfExp: "conditional expression",
    ast.NamedExpr: "assignment expression",
    ast.JoinedStr: "f-string",
    ast.Starred: "argument unpacking",
    ast.Await: "await",
    ast.Yield: "yield",
    ast.YieldFrom: "yield",
    ast.Slice: "slice",
}

# A value node: the sympy expression and, for a constant, its float value.
_Value = tuple[sympy.Expr, float | None]


# ---------------------------------------------------------------------------------------------
# Parsing: the whitelist walk
# ---------------------------------------------------------------------------------------------


class _Converter:
    """Walks a Python expression tree, accepting only the whitelist, into a sympy expression."""

    def __init__(self, src: str, offset: int, allow_internal: bool) -> None:
        self.src = src  # the stripped source given to ast.parse (one line)
        self.raw = src.encode("utf-8")
        self.offset = offset  # characters stripped from the left of the original text
        self.funcs = frozenset(_FUNCS) if allow_internal else USER_FUNCTIONS

    def column(self, byte_offset: int) -> int:
        """1-based character column in the original text of a byte offset into `src`."""
        chars = len(self.raw[:byte_offset].decode("utf-8", errors="replace"))
        return self.offset + chars + 1

    def segment(self, node: ast.AST) -> str:
        s = ast.get_source_segment(self.src, node) or ""
        return s if len(s) <= 40 else s[:37] + "..."

    def fail(self, reason: str, byte_offset: int) -> ExprError:
        return ExprError(reason, column=self.column(byte_offset))

    def value(self, node: ast.AST, depth: int = 1) -> _Value:
        if depth > MAX_DEPTH:
            raise self.fail(f"expression nested deeper than {MAX_DEPTH} levels", _col(node))
        d = depth + 1
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.UAdd):
                return self.value(node.operand, d)
            if isinstance(node.op, ast.USub):
                x, v = self.value(node.operand, d)
                return -x, (None if v is None else -v)
            sym = _BAD_UNARY.get(type(node.op), type(node.op).__name__)
            raise self.fail(f"operator '{sym}' is not allowed", node.col_offset)
        if isinstance(node, ast.BinOp):
            return self.binop(node, d)
        if isinstance(node, ast.Call):
            return self.call(node, d)
        if isinstance(node, ast.Attribute):
            end = node.end_col_offset if node.end_col_offset is not None else node.col_offset
            pos = max(node.col_offset, end - len(node.attr.encode("utf-8")) - 1)
            raise self.fail(f"attribute access '.{node.attr}' is not allowed", pos)
        if isinstance(node, ast.Compare | ast.BoolOp):
            kind = "comparison" if isinstance(node, ast.Compare) else "boolean operator"
            raise self.fail(
                f"{kind} '{self.segment(node)}' is only allowed as the condition of where()",
                node.col_offset,
            )
        kind = _KINDS.get(type(node), type(node).__name__)
        hint = " (use where(c, a, b))" if isinstance(node, ast.IfExp) else ""
        raise self.fail(f"{kind} '{self.segment(node)}' is not allowed{hint}", _col(node))

    def condition(self, node: ast.AST, depth: int) -> Any:
        """A sympy boolean from a comparison (possibly chained) or and/or/not of conditions."""
        if depth > MAX_DEPTH:
            raise self.fail(f"expression nested deeper than {MAX_DEPTH} levels", _col(node))
        d = depth + 1
        if isinstance(node, ast.Compare):
            for op in node.ops:
                if type(op) not in _COMPARE:  # in, not in, is, is not
                    raise self.fail(
                        f"operator '{_BAD_COMPARE.get(type(op), type(op).__name__)}' "
                        "is not allowed",
                        node.col_offset,
                    )
            operands = [self.value(x, d)[0] for x in (node.left, *node.comparators)]
            try:
                rels = [
                    _COMPARE[type(op)](a, b)
                    for op, a, b in zip(node.ops, operands, operands[1:], strict=False)
                ]
            except Exception as exc:  # sympy's own failures
                raise self.fail(
                    f"cannot compare in '{self.segment(node)}' ({_why(exc)})", node.col_offset
                ) from None
            return sympy.And(*rels)
        if isinstance(node, ast.BoolOp):
            parts = [self.condition(x, d) for x in node.values]
            return sympy.And(*parts) if isinstance(node.op, ast.And) else sympy.Or(*parts)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            return sympy.Not(self.condition(node.operand, d))
        raise self.fail(
            f"the condition of where() must be a comparison such as 't < 1', "
            f"not '{self.segment(node)}'",
            _col(node),
        )

    def constant(self, node: ast.Constant) -> _Value:
        v = node.value
        if type(v) is bool or v is None or not isinstance(v, int | float):
            kind = {bool: "boolean", str: "string", bytes: "bytes", complex: "complex"}.get(
                type(v), type(v).__name__
            )
            raise self.fail(f"{kind} constant {self.segment(node)} is not allowed", _col(node))
        try:
            x = float(v)
        except OverflowError:
            raise self.fail("integer constant too large", node.col_offset) from None
        if not math.isfinite(x):
            raise self.fail(f"non-finite constant {self.segment(node)}", node.col_offset)
        return (sympy.Integer(v) if isinstance(v, int) else sympy.Float(x)), x

    def name(self, node: ast.Name) -> _Value:
        if node.id == "t":
            return T, None
        if node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if node.id in self.funcs:
            raise self.fail(f"function '{node.id}' must be called", node.col_offset)
        raise self.fail(f"unknown name '{node.id}' (only t, pi and e are allowed)", node.col_offset)

    def binop(self, node: ast.BinOp, d: int) -> _Value:
        op = type(node.op)
        if op not in _BINOPS:
            sym = _BAD_BINOPS.get(op, op.__name__)
            raise self.fail(f"operator '{sym}' is not allowed", self.operator_offset(node, sym))
        a, b = self.value(node.left, d), self.value(node.right, d)
        if op is ast.Div and b[1] is not None and b[0].is_zero:
            raise self.fail("division by zero", self.operator_offset(node, "/"))
        if op is ast.Pow and b[1] is not None:
            if a[1] is not None:
                folded = self.constant_power(node, a, b)
                if folded is not None:
                    return folded
            elif _big_rational(b[0]):
                # sympy would distribute it, exactly, over products and where: (2*t)**10**9 =
                # 2**10**9*t**10**9
                b = sympy.Float(b[1]), b[1]
        if op is ast.Pow and a[0] == _S.Exp1 and b[1] is None:
            return self.checked(node, lambda: sympy.exp(_float_big_rationals(b[0])))
        return self.checked(node, lambda: _BINOPS[op](a[0], b[0]))

    def constant_power(self, node: ast.BinOp, a: _Value, b: _Value) -> _Value | None:
        """Guards a power of two constants before sympy computes it exactly: an overflow is an
        error; a power whose exact value would be huge (9**-9**9) or tiny is its float value.
        None: build it with sympy."""
        (x, vx), (y, vy) = a, b
        assert vx is not None and vy is not None
        try:
            r: float | None = math.pow(vx, vy)
        except OverflowError:
            raise self.fail(f"'{self.segment(node)}' overflows a float", node.col_offset) from None
        except (ValueError, ZeroDivisionError):  # a negative base, or 0 to a negative power
            r = None
        bits = 0
        if x.is_Rational and y.is_Rational and abs(x) != 1 and x != 0:
            bits = abs(int(y.p)) * max(int(x.p).bit_length(), int(x.q).bit_length())
        if r is None:
            if bits > _MAX_EXACT_BITS:
                raise self.fail(f"'{self.segment(node)}' is not a real number", node.col_offset)
            return None
        # exp(c*log(b)) is rewritten by sympy as b**c, computed exactly: not for a log in y
        if bits > _MAX_EXACT_BITS or (vx != 0.0 and abs(r) < _TINY) or y.has(sympy.log):
            return sympy.Float(r), r
        return None

    def operator_offset(self, node: ast.BinOp, sym: str) -> int:
        """Byte offset of the operator symbol between the operands (or of the node)."""
        lo, hi = node.left.end_col_offset, node.right.col_offset
        if lo is not None:
            i = self.raw.find(sym.encode(), lo, hi)
            if i >= 0:
                return i
        return node.col_offset

    def call(self, node: ast.Call, d: int) -> _Value:
        func = node.func
        if not isinstance(func, ast.Name):
            if isinstance(func, ast.Attribute):
                return self.value(func, d)  # reports the attribute access
            raise self.fail(
                f"only the functions {', '.join(sorted(USER_FUNCTIONS))} can be called, "
                f"not '{self.segment(func)}'",
                func.col_offset,
            )
        name = func.id
        if name not in self.funcs:
            raise self.fail(f"unknown function '{name}'", func.col_offset)
        if node.keywords:
            kw = node.keywords[0]
            raise self.fail(
                f"keyword argument '{self.segment(kw)}' is not allowed in {name}()",
                kw.col_offset,
            )
        for a in node.args:
            if isinstance(a, ast.Starred):
                raise self.fail(f"argument unpacking is not allowed in {name}()", a.col_offset)
        least, most, build = _FUNCS[name]
        n = len(node.args)
        if n < least or (most is not None and n > most):
            if least == most:
                want = f"{least} argument{'' if least == 1 else 's'}"
            else:
                want = f"at least {least} arguments"
            raise self.fail(f"{name}() takes {want}, got {n}", node.col_offset)
        if name == "where":
            c = self.condition(node.args[0], d)
            (a, _), (b, _) = (self.value(x, d) for x in node.args[1:])
            return self.checked(node, lambda: sympy.Piecewise((a, c), (b, True)))
        args = [self.value(a, d) for a in node.args]
        if name in _MATH and all(v is not None for _, v in args):
            return self.math_constant(node, name, [v for _, v in args])  # type: ignore[misc]
        if name == "exp":  # exp(c*log(b(t))) is b(t)**c, then distributed: c is kept small
            args = [(_float_big_rationals(args[0][0]), args[0][1])]
        return self.checked(node, lambda: build(*(x for x, _ in args)))

    def math_constant(self, node: ast.Call, name: str, values: list[float]) -> _Value:
        """sin, cos, ... of constants: their float value (as :mod:`math` computes it; sympy
        would look for exact values, slowly for atan2 of unknown signs)."""
        seg = f"'{self.segment(node)}'"
        try:
            r = _MATH[name](*values)
        except OverflowError:
            raise self.fail(f"{seg} overflows a float", node.col_offset) from None
        except ValueError:  # math domain error: log(0), log(-1), sqrt(-1)
            what = "finite" if name == "log" and values[0] == 0.0 else "real"
            raise self.fail(f"{seg} is not a {what} number", node.col_offset) from None
        if not math.isfinite(r):
            raise self.fail(f"{seg} overflows a float", node.col_offset)
        return sympy.Float(r), r

    def checked(self, node: ast.AST, build: Callable[[], sympy.Expr]) -> _Value:
        """Build a node; a constant one must be a finite real float."""
        try:
            x = build()
        except Exception as exc:  # sympy's own failures (e.g. comparisons it cannot decide)
            raise self.fail(
                f"cannot build '{self.segment(node)}' ({_why(exc)})", _col(node)
            ) from None
        if x.free_symbols:
            return x, None
        seg = f"'{self.segment(node)}'"
        if x in _NOT_FINITE or x.has(*_NOT_FINITE):
            raise self.fail(f"{seg} is not a finite number", _col(node))
        try:
            v = float(x)
        except (TypeError, ValueError):
            re, im = x.evalf().as_real_imag()
            if im.is_zero is False:
                raise self.fail(f"{seg} is not a real number", _col(node)) from None
            if not (re.is_Number and im.is_zero):
                return x, None  # undecided (e.g. a condition sympy cannot decide): at run time
            v = _as_float(re)
        if not math.isfinite(v):
            raise self.fail(f"{seg} overflows a float", _col(node))
        return x, v


def _big_rational(x: sympy.Expr) -> bool:
    return bool(x.is_Rational) and max(abs(int(x.p)), int(x.q)) > _MAX_EXACT_EXPONENT


def _float_big_rationals(x: sympy.Expr) -> sympy.Expr:
    """`x` with its rationals of more than _MAX_EXACT_EXPONENT (numerator or denominator) as
    floats."""
    big = {r: sympy.Float(_as_float(r)) for r in x.atoms(sympy.Rational) if _big_rational(r)}
    return x.xreplace(big) if big else x


def _not_float(x: sympy.Expr) -> sympy.Expr | None:
    """A number of `x` that is not a finite float (e.g. sympy's 4.6e301029995 of (2*t)**1e9)."""
    return next((c for c in x.atoms(sympy.Number) if not math.isfinite(_as_float(c))), None)


def _col(node: ast.AST) -> int:
    return int(getattr(node, "col_offset", 0))


def _why(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


def _parse_sympy(text: str, allow_internal: bool) -> sympy.Expr:
    if not isinstance(text, str):
        raise ExprError(f"expected a string, got {type(text).__name__}")
    line = _one_line(text)
    if len(line) > MAX_LENGTH:
        raise ExprError(f"expression longer than {MAX_LENGTH} characters", text=text[:60] + "...")
    src = line.lstrip()
    offset = len(line) - len(src)
    src = src.rstrip()
    if not src:
        raise ExprError("empty expression", text=text, column=1)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. SyntaxWarning for "2(t)"
            tree = ast.parse(src, mode="eval")
    except SyntaxError as exc:
        col = offset + min(max(exc.offset or 1, 1), len(src) + 1)
        raise ExprError(f"syntax error: {exc.msg}", text=text, column=col) from None
    except (RecursionError, MemoryError):
        raise ExprError("expression too deeply nested", text=text) from None
    except ValueError as exc:  # e.g. a NUL character
        raise ExprError(f"invalid expression text ({exc})", text=text) from None
    conv = _Converter(src, offset, allow_internal)
    try:
        x = conv.value(tree.body)[0]
    except ExprError as exc:
        raise ExprError(exc.reason, text=text, column=exc.column) from None
    except RecursionError:
        raise ExprError("expression too deeply nested", text=text) from None
    if x.has(*_NOT_FINITE, _S.ImaginaryUnit):  # not expected: constant parts are checked
        raise ExprError("not a finite real expression", text=text)
    if (c := _not_float(x)) is not None:
        raise ExprError(f"has a constant that overflows a float ({str(c)[:30]})", text=text)
    return x


def parse(text: str, *, allow_internal: bool = False) -> Expr:
    """Parse `text` into an :class:`Expr`; raise :class:`ExprError` if it is not allowed.

    `allow_internal` also accepts the internal function ``sign`` (of derivatives of ``abs``), so
    that ``str()`` of any derivative re-parses.
    """
    return Expr(_parse_sympy(text, allow_internal), text)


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


def _lambdify(exprs: Sequence[sympy.Expr]) -> Callable[[np.ndarray], list[Any]]:
    return sympy.lambdify(T, list(exprs), modules="numpy", printer=_NumPyPrinter, docstring_limit=0)


def _format_t(t: float) -> str:
    s = repr(float(t))
    return s[:-2] if s.endswith(".0") else s


class _Compiled:
    """The lambdified function of a list of expressions, run on a 1-D array of t: returns the
    values as an array of shape (blocks, len(t), n) (the list split into `blocks` of n)."""

    __slots__ = ("blocks", "fn", "n")

    def __init__(self, exprs: Sequence[sympy.Expr], blocks: int = 1) -> None:
        self.fn = _lambdify(exprs)
        self.blocks = blocks
        self.n = len(exprs) // blocks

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
