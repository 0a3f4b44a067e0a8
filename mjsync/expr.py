"""A small, safe expression language in one variable `t`, with exact symbolic derivatives.

Scenario files give time-varying quantities (leader trajectories q_L(t), ...) as text such as
``"2*sin(2*t)"``. The text is parsed with :func:`ast.parse` and the syntax tree is walked with a
whitelist; nothing of the user's text is ever handed to ``eval``/``exec``/``compile``.

Accepted:

* numeric literals (int or float; not bool, complex or strings), the variable ``t`` and the
  constants ``pi`` and ``e``;
* unary ``+``/``-`` and binary ``+ - * / **``;
* calls by bare name of ``sin cos tan exp log sqrt abs`` (one argument) and ``atan2(y, x)``.

Everything else is an :class:`ExprError` whose one-line message quotes the expression and gives
the (1-based) column of the offending part, e.g.
``in "2*sin(2*t) + foo(t)": unknown function 'foo' at column 14``.

The parsed expression is an immutable tree of :class:`Node` dataclasses. :meth:`Node.diff` builds
the exact d/dt tree (sum, product, quotient, power and chain rules) with light constant folding,
so that e.g. d/dt ``2*sin(2*t)`` is ``4*cos(2*t)``. The derivative of ``abs(u)`` is
``sign(u)*u'``; ``sign`` is internal (not user-callable) and its derivative is taken as 0, so
expressions with ``abs`` are only piecewise smooth.

For evaluation, a tree is turned once into a nested closure of :mod:`math` calls (scalar ``t``)
or of numpy ufuncs (array ``t``). Evaluation errors (log of a negative number, division by zero,
overflow, a non-finite result) raise :class:`ExprError`.
"""

from __future__ import annotations

import ast
import math
import numbers
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

__all__ = [
    "MAX_DEPTH",
    "MAX_LENGTH",
    "Add",
    "Call",
    "Const",
    "Div",
    "Expr",
    "ExprError",
    "Mul",
    "Neg",
    "Node",
    "Pow",
    "Sub",
    "Var",
    "VectorExpr",
    "parse",
    "scalar_list_fn",
]

MAX_LENGTH = 10_000  # characters of one expression
MAX_DEPTH = 100  # nesting levels of one parsed expression

ScalarFn = Callable[[float], float]
ArrayFn = Callable[[np.ndarray], "np.ndarray | float"]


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


def _one_line(text: str) -> str:
    """`text` with whitespace characters as spaces (same length: columns are kept)."""
    return text.translate(_WHITESPACE)


def _display(text: str) -> str:
    """`text` for a one-line message: also other unprintable characters as '?'."""
    return "".join(c if c.isprintable() else "?" for c in _one_line(text))


_WHITESPACE = {ord(c): " " for c in "\t\n\r\f\v"}


# ---------------------------------------------------------------------------------------------
# Node tree
# ---------------------------------------------------------------------------------------------

# Printing precedences (higher binds tighter).
_P_ADD, _P_MUL, _P_UNARY, _P_POW, _P_ATOM = 1, 2, 3, 4, 5


class Node:
    """Base of the immutable expression tree."""

    __slots__ = ()

    def diff(self) -> Node:
        """d/dt of this node, as a new (simplified) tree."""
        raise NotImplementedError

    def _fmt(self) -> tuple[str, int]:
        """(text, precedence) of this node."""
        raise NotImplementedError

    def _scalar(self) -> ScalarFn:
        """A closure evaluating this node at a float t with `math` functions."""
        raise NotImplementedError

    def _array(self) -> ArrayFn:
        """A closure evaluating this node at an array of t with numpy ufuncs."""
        raise NotImplementedError

    def children(self) -> tuple[Node, ...]:
        return ()

    def size(self) -> int:
        """Number of nodes of the tree."""
        return 1 + sum(c.size() for c in self.children())

    def depth(self) -> int:
        """Nesting depth of the tree (a leaf has depth 1)."""
        return 1 + max((c.depth() for c in self.children()), default=0)

    def evaluate(self, t: float | np.ndarray) -> float | np.ndarray:
        """Value at `t` (a float, or an array of t); see :meth:`Expr.evaluate`."""
        return Expr(self).evaluate(t)

    def __str__(self) -> str:
        return self._fmt()[0]


@dataclass(frozen=True, slots=True)
class Const(Node):
    value: float
    name: str | None = None  # "pi" or "e" for the named constants

    def diff(self) -> Node:
        return ZERO

    def _fmt(self) -> tuple[str, int]:
        if self.name is not None:
            return self.name, _P_ATOM
        v = self.value
        s = str(int(v)) if v.is_integer() and abs(v) < 1e15 else repr(v)
        return s, (_P_UNARY if s.startswith("-") else _P_ATOM)

    def _scalar(self) -> ScalarFn:
        c = self.value
        return lambda t: c

    def _array(self) -> ArrayFn:
        c = self.value
        return lambda t: c


@dataclass(frozen=True, slots=True)
class Var(Node):
    """The variable t."""

    def diff(self) -> Node:
        return ONE

    def _fmt(self) -> tuple[str, int]:
        return "t", _P_ATOM

    def _scalar(self) -> ScalarFn:
        return _identity

    def _array(self) -> ArrayFn:
        return _identity


def _identity(t: float) -> float:
    return t


@dataclass(frozen=True, slots=True)
class Neg(Node):
    arg: Node

    def children(self) -> tuple[Node, ...]:
        return (self.arg,)

    def diff(self) -> Node:
        return neg(self.arg.diff())

    def _fmt(self) -> tuple[str, int]:
        s, p = self.arg._fmt()
        return "-" + (f"({s})" if p < _P_UNARY else s), _P_UNARY

    def _scalar(self) -> ScalarFn:
        f = self.arg._scalar()
        return lambda t: -f(t)

    def _array(self) -> ArrayFn:
        f = self.arg._array()
        return lambda t: -f(t)


class _Binary(Node):
    """Shared printing and compilation of the binary operators."""

    __slots__ = ()
    left: Node
    right: Node
    symbol: ClassVar[str]
    prec: ClassVar[int]

    def children(self) -> tuple[Node, ...]:
        return (self.left, self.right)

    def _fmt(self) -> tuple[str, int]:
        ls, lp = self.left._fmt()
        rs, rp = self.right._fmt()
        if self.prec == _P_POW:  # right-associative; a negative constant base needs parens
            lpar, rpar = lp <= _P_POW, rp < _P_POW
        else:  # left-associative: parenthesise so that the tree re-parses exactly
            lpar, rpar = lp < self.prec, rp <= self.prec
        ls = f"({ls})" if lpar else ls
        rs = f"({rs})" if rpar else rs
        sep = f" {self.symbol} " if self.prec == _P_ADD else self.symbol
        return ls + sep + rs, self.prec

    def _scalar(self) -> ScalarFn:
        return _compile_binary(self.symbol, self.left, self.right, scalar=True)

    def _array(self) -> ArrayFn:
        return _compile_binary(self.symbol, self.left, self.right, scalar=False)


@dataclass(frozen=True, slots=True)
class Add(_Binary):
    left: Node
    right: Node
    symbol: ClassVar[str] = "+"
    prec: ClassVar[int] = _P_ADD

    def diff(self) -> Node:
        return add(self.left.diff(), self.right.diff())


@dataclass(frozen=True, slots=True)
class Sub(_Binary):
    left: Node
    right: Node
    symbol: ClassVar[str] = "-"
    prec: ClassVar[int] = _P_ADD

    def diff(self) -> Node:
        return sub(self.left.diff(), self.right.diff())


@dataclass(frozen=True, slots=True)
class Mul(_Binary):
    left: Node
    right: Node
    symbol: ClassVar[str] = "*"
    prec: ClassVar[int] = _P_MUL

    def diff(self) -> Node:
        a, b = self.left, self.right
        return add(mul(a.diff(), b), mul(a, b.diff()))


@dataclass(frozen=True, slots=True)
class Div(_Binary):
    left: Node
    right: Node
    symbol: ClassVar[str] = "/"
    prec: ClassVar[int] = _P_MUL

    def diff(self) -> Node:
        a, b = self.left, self.right
        da, db = a.diff(), b.diff()
        if _is_const(db, 0.0):
            return div(da, b)
        if _is_const(da, 0.0):
            return neg(div(mul(a, db), pow_(b, TWO)))
        return div(sub(mul(da, b), mul(a, db)), pow_(b, TWO))


@dataclass(frozen=True, slots=True)
class Pow(_Binary):
    left: Node
    right: Node
    symbol: ClassVar[str] = "**"
    prec: ClassVar[int] = _P_POW

    def diff(self) -> Node:
        u, v = self.left, self.right
        du = u.diff()
        if isinstance(v, Const):  # power rule: c*u**(c-1)*u'
            return mul(mul(v, pow_(u, Const(v.value - 1.0))), du)
        dv = v.diff()  # u**v * (v'*log(u) + v*u'/u)
        return mul(self, add(mul(dv, call("log", u)), div(mul(v, du), u)))


@dataclass(frozen=True, slots=True)
class Call(Node):
    func: str
    args: tuple[Node, ...]

    def children(self) -> tuple[Node, ...]:
        return self.args

    def diff(self) -> Node:
        f = self.func
        if f == "atan2":
            y, x = self.args
            dy, dx = y.diff(), x.diff()
            num = sub(mul(x, dy), mul(y, dx))
            return div(num, add(pow_(x, TWO), pow_(y, TWO)))
        (u,) = self.args
        du = u.diff()
        if f == "sin":
            return mul(du, call("cos", u))
        if f == "cos":
            return neg(mul(du, call("sin", u)))
        if f == "tan":
            return div(du, pow_(call("cos", u), TWO))
        if f == "exp":
            return mul(du, self)
        if f == "log":
            return div(du, u)
        if f == "sqrt":
            return div(du, mul(TWO, self))
        if f == "abs":
            return mul(du, call("sign", u))
        if f == "sign":
            return ZERO
        raise AssertionError(f)  # pragma: no cover

    def _fmt(self) -> tuple[str, int]:
        return f"{self.func}({', '.join(str(a) for a in self.args)})", _P_ATOM

    def _scalar(self) -> ScalarFn:
        fn = _SCALAR_FUNCS[self.func]
        if len(self.args) == 2:
            fy, fx = (a._scalar() for a in self.args)
            return lambda t: fn(fy(t), fx(t))
        (arg,) = self.args
        if isinstance(arg, Var):
            return fn
        c = _coefficient_of_t(arg)
        if c is not None:  # fn(c*t), the common sin(w*t): one closure level less
            return lambda t: fn(c * t)
        g = arg._scalar()
        return lambda t: fn(g(t))

    def _array(self) -> ArrayFn:
        fn = _ARRAY_FUNCS[self.func]
        if len(self.args) == 2:
            fy, fx = (a._array() for a in self.args)
            return lambda t: fn(fy(t), fx(t))
        (arg,) = self.args
        if isinstance(arg, Var):
            return fn
        g = arg._array()
        return lambda t: fn(g(t))


def _coefficient_of_t(n: Node) -> float | None:
    """c if `n` is the tree c*t (Mul(Const(c), Var())), else None."""
    if isinstance(n, Mul) and isinstance(n.left, Const) and isinstance(n.right, Var):
        return n.left.value
    return None


def _scalar_sign(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else x * 0.0)  # nan stays nan


# name -> (number of arguments, scalar function, array function); "sign" is internal.
_FUNCS: dict[str, tuple[int, Callable[..., float], Callable[..., np.ndarray]]] = {
    "sin": (1, math.sin, np.sin),
    "cos": (1, math.cos, np.cos),
    "tan": (1, math.tan, np.tan),
    "exp": (1, math.exp, np.exp),
    "log": (1, math.log, np.log),
    "sqrt": (1, math.sqrt, np.sqrt),
    "abs": (1, math.fabs, np.abs),
    "atan2": (2, math.atan2, np.arctan2),
    "sign": (1, _scalar_sign, np.sign),
}
_SCALAR_FUNCS = {k: v[1] for k, v in _FUNCS.items()}
_ARRAY_FUNCS = {k: v[2] for k, v in _FUNCS.items()}
_INTERNAL_FUNCS = frozenset({"sign"})
USER_FUNCTIONS = frozenset(_FUNCS) - _INTERNAL_FUNCS
_CONSTANTS = {"pi": math.pi, "e": math.e}

ZERO = Const(0.0)
ONE = Const(1.0)
TWO = Const(2.0)


# ---------------------------------------------------------------------------------------------
# Compilation of binary operators into closures
# ---------------------------------------------------------------------------------------------


def _compile_binary(symbol: str, left: Node, right: Node, *, scalar: bool) -> Callable[[Any], Any]:
    """A closure for `left <symbol> right`, specialised when a side is a constant or t."""
    if symbol == "**":
        power = math.pow if scalar else np.power
        fa = left._scalar() if scalar else left._array()
        if isinstance(right, Const):
            c = right.value
            return lambda t: power(fa(t), c)
        fb = right._scalar() if scalar else right._array()
        return lambda t: power(fa(t), fb(t))
    if isinstance(left, Const) and isinstance(right, Var):
        return _CV[symbol](left.value)
    if isinstance(left, Var) and isinstance(right, Const):
        return _VC[symbol](right.value)
    if (
        scalar
        and symbol == "*"
        and isinstance(left, Const)
        and isinstance(right, Call)
        and len(right.args) == 1
    ):
        # a*fn(c*t) (e.g. 2*sin(3*t)) in one closure; the same operations in the same order
        a, fn, c = left.value, _SCALAR_FUNCS[right.func], _coefficient_of_t(right.args[0])
        if c is not None:
            return lambda t: a * fn(c * t)
    if isinstance(left, Const):
        return _CN[symbol](left.value, right._scalar() if scalar else right._array())
    if isinstance(right, Const):
        return _NC[symbol](left._scalar() if scalar else left._array(), right.value)
    fa = left._scalar() if scalar else left._array()
    fb = right._scalar() if scalar else right._array()
    return _NN[symbol](fa, fb)


_F = Callable[[float], float]
_CV: dict[str, Callable[[float], _F]] = {
    "+": lambda c: lambda t: c + t,
    "-": lambda c: lambda t: c - t,
    "*": lambda c: lambda t: c * t,
    "/": lambda c: lambda t: c / t,
}
_VC: dict[str, Callable[[float], _F]] = {
    "+": lambda c: lambda t: t + c,
    "-": lambda c: lambda t: t - c,
    "*": lambda c: lambda t: t * c,
    "/": lambda c: lambda t: t / c,
}
_CN: dict[str, Callable[[float, _F], _F]] = {
    "+": lambda c, f: lambda t: c + f(t),
    "-": lambda c, f: lambda t: c - f(t),
    "*": lambda c, f: lambda t: c * f(t),
    "/": lambda c, f: lambda t: c / f(t),
}
_NC: dict[str, Callable[[_F, float], _F]] = {
    "+": lambda f, c: lambda t: f(t) + c,
    "-": lambda f, c: lambda t: f(t) - c,
    "*": lambda f, c: lambda t: f(t) * c,
    "/": lambda f, c: lambda t: f(t) / c,
}
_NN: dict[str, Callable[[_F, _F], _F]] = {
    "+": lambda f, g: lambda t: f(t) + g(t),
    "-": lambda f, g: lambda t: f(t) - g(t),
    "*": lambda f, g: lambda t: f(t) * g(t),
    "/": lambda f, g: lambda t: f(t) / g(t),
}


# ---------------------------------------------------------------------------------------------
# Simplifying constructors
# ---------------------------------------------------------------------------------------------


def _is_const(n: Node, value: float | None = None) -> bool:
    return isinstance(n, Const) and (value is None or n.value == value)


def _is_integer(n: Node) -> bool:
    return isinstance(n, Const) and n.value.is_integer()


def _fold(fn: Callable[..., float], *values: float) -> Const | None:
    """Const(fn(*values)) if that is a finite number, else None (left unevaluated)."""
    try:
        r = float(fn(*values))
    except (ArithmeticError, ValueError):
        return None
    return Const(r) if math.isfinite(r) else None


def _split(n: Node) -> tuple[float, Node]:
    """(c, x) with n == c*x, c a constant coefficient and x free of one (x is ONE for a
    constant n)."""
    if isinstance(n, Const):
        return n.value, ONE
    if isinstance(n, Mul) and isinstance(n.left, Const):
        return n.left.value, n.right
    if isinstance(n, Neg):
        c, x = _split(n.arg)
        return -c, x
    return 1.0, n


def _scale(c: float, x: Node) -> Node:
    """c*x for a coefficient c and an x without one."""
    if c == 0.0:
        return ZERO
    if isinstance(x, Const):
        return _fold(lambda u, v: u * v, c, x.value) or Mul(Const(c), x)
    if c == 1.0:
        return x
    if c == -1.0:
        return neg(x)
    return Mul(Const(c), x)


def neg(a: Node) -> Node:
    """-a, simplified."""
    if isinstance(a, Const):
        return Const(-a.value)
    if isinstance(a, Neg):
        return a.arg
    if isinstance(a, Mul) and isinstance(a.left, Const):
        return _scale(-a.left.value, a.right)
    if isinstance(a, Sub):
        return sub(a.right, a.left)
    return Neg(a)


def add(a: Node, b: Node) -> Node:
    """a + b, simplified; a term with a negative coefficient becomes a subtraction."""
    if _is_const(a, 0.0):
        return b
    if _is_const(b, 0.0):
        return a
    if isinstance(a, Const) and isinstance(b, Const):
        return _fold(lambda x, y: x + y, a.value, b.value) or Add(a, b)
    if _split(b)[0] < 0.0:
        return sub(a, neg(b))
    if _split(a)[0] < 0.0:
        return sub(b, neg(a))
    return Add(a, b)


def sub(a: Node, b: Node) -> Node:
    """a - b, simplified."""
    if _is_const(b, 0.0):
        return a
    if _is_const(a, 0.0):
        return neg(b)
    if isinstance(a, Const) and isinstance(b, Const):
        return _fold(lambda x, y: x - y, a.value, b.value) or Sub(a, b)
    if _split(b)[0] < 0.0:
        return add(a, neg(b))
    if a == b:
        return ZERO
    return Sub(a, b)


def mul(a: Node, b: Node) -> Node:
    """a * b, simplified: constant coefficients are pulled to the left and merged, x*x is
    x**2."""
    if _is_const(a, 0.0) or _is_const(b, 0.0):
        return ZERO
    if isinstance(a, Const) and isinstance(b, Const):
        return _fold(lambda x, y: x * y, a.value, b.value) or Mul(a, b)
    ca, xa = _split(a)
    cb, xb = _split(b)
    c = _fold(lambda x, y: x * y, ca, cb)
    if c is None:  # the coefficients' product overflows: keep as written
        return Mul(a, b)
    if xa == ONE:
        core = xb
    elif xb == ONE:
        core = xa
    elif xa == xb:
        core = pow_(xa, TWO)
    else:
        core = Mul(xa, xb)
    return _scale(c.value, core)


def div(a: Node, b: Node) -> Node:
    """a / b, simplified. A constant divisor is kept as written (t/40 stays t/40); otherwise
    constant coefficients are pulled out and x/x is 1."""
    if _is_const(a, 0.0):
        return ZERO
    if _is_const(b, 1.0):
        return a
    if _is_const(b, -1.0):
        return neg(a)
    if isinstance(b, Const):
        if isinstance(a, Const):
            return _fold(lambda x, y: x / y, a.value, b.value) or Div(a, b)
        return Div(a, b)
    ca, xa = _split(a)
    cb, xb = _split(b)
    c = _fold(lambda x, y: x / y, ca, cb)
    if c is None:
        return Div(a, b)
    if xa == xb:
        return c
    if xa == ONE:  # c/x, not c*(1/x)
        return Div(c, xb)
    return _scale(c.value, Div(xa, xb))


def pow_(a: Node, b: Node) -> Node:
    """a ** b, simplified; (c*x)**n = c**n * x**n for an integer n or a positive c."""
    if _is_const(b, 0.0):
        return ONE
    if _is_const(b, 1.0):
        return a
    if isinstance(a, Const) and isinstance(b, Const):
        return _fold(math.pow, a.value, b.value) or Pow(a, b)
    if isinstance(b, Const):
        if isinstance(a, Pow) and _is_integer(a.right) and b.value.is_integer():
            return pow_(a.left, Const(a.right.value * b.value))  # (x**2)**2 = x**4
        c, x = _split(a)
        if c != 1.0 and (b.value.is_integer() or c > 0.0):
            cn = _fold(math.pow, c, b.value)
            if cn is not None:
                return _scale(cn.value, pow_(x, b))
    return Pow(a, b)


def call(func: str, *args: Node) -> Node:
    """func(*args), folded when every argument is a constant and the value is finite."""
    if all(isinstance(a, Const) for a in args):
        folded = _fold(_SCALAR_FUNCS[func], *(a.value for a in args))  # type: ignore[union-attr]
        if folded is not None:
            return folded
    return Call(func, tuple(args))


# ---------------------------------------------------------------------------------------------
# Parsing
# ---------------------------------------------------------------------------------------------

_BINOPS: dict[type[ast.operator], tuple[str, Callable[[Node, Node], Node]]] = {
    ast.Add: ("+", add),
    ast.Sub: ("-", sub),
    ast.Mult: ("*", mul),
    ast.Div: ("/", div),
    ast.Pow: ("**", pow_),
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
    ast.Compare: "comparison",
    ast.BoolOp: "boolean operator",
    ast.IfExp: "conditional expression",
    ast.NamedExpr: "assignment expression",
    ast.JoinedStr: "f-string",
    ast.Starred: "argument unpacking",
    ast.Await: "await",
    ast.Yield: "yield",
    ast.YieldFrom: "yield",
    ast.Slice: "slice",
}


class _Converter:
    """Walks a Python expression tree, accepting only the whitelist."""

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

    def convert(self, node: ast.AST, depth: int = 1) -> Node:
        if depth > MAX_DEPTH:
            raise self.fail(f"expression nested deeper than {MAX_DEPTH} levels", _col(node))
        d = depth + 1
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.UAdd):
                return self.convert(node.operand, d)
            if isinstance(node.op, ast.USub):
                return neg(self.convert(node.operand, d))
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
        kind = _KINDS.get(type(node), type(node).__name__)
        raise self.fail(f"{kind} '{self.segment(node)}' is not allowed", _col(node))

    def constant(self, node: ast.Constant) -> Node:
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
        return Const(x)

    def name(self, node: ast.Name) -> Node:
        if node.id == "t":
            return Var()
        if node.id in _CONSTANTS:
            return Const(_CONSTANTS[node.id], node.id)
        if node.id in self.funcs:
            raise self.fail(f"function '{node.id}' must be called", node.col_offset)
        raise self.fail(f"unknown name '{node.id}' (only t, pi and e are allowed)", node.col_offset)

    def binop(self, node: ast.BinOp, d: int) -> Node:
        op = type(node.op)
        if op in _BINOPS:
            _, make = _BINOPS[op]
            return make(self.convert(node.left, d), self.convert(node.right, d))
        sym = _BAD_BINOPS.get(op, op.__name__)
        raise self.fail(f"operator '{sym}' is not allowed", self.operator_offset(node, sym))

    def operator_offset(self, node: ast.BinOp, sym: str) -> int:
        """Byte offset of the operator symbol between the operands (or of the node)."""
        lo, hi = node.left.end_col_offset, node.right.col_offset
        if lo is not None:
            i = self.raw.find(sym.encode(), lo, hi)
            if i >= 0:
                return i
        return node.col_offset

    def call(self, node: ast.Call, d: int) -> Node:
        func = node.func
        if not isinstance(func, ast.Name):
            if isinstance(func, ast.Attribute):
                return self.convert(func, d)  # reports the attribute access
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
        nargs = _FUNCS[name][0]
        if len(node.args) != nargs:
            plural = "" if nargs == 1 else "s"
            raise self.fail(
                f"{name}() takes {nargs} argument{plural}, got {len(node.args)}",
                node.col_offset,
            )
        return call(name, *(self.convert(a, d) for a in node.args))


def _col(node: ast.AST) -> int:
    return int(getattr(node, "col_offset", 0))


def _parse_node(text: str, allow_internal: bool) -> Node:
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
        return conv.convert(tree.body)
    except ExprError as exc:
        raise ExprError(exc.reason, text=text, column=exc.column) from None
    except RecursionError:
        raise ExprError("expression too deeply nested", text=text) from None


def parse(text: str, *, allow_internal: bool = False) -> Expr:
    """Parse `text` into an :class:`Expr`; raise :class:`ExprError` if it is not allowed.

    `allow_internal` also accepts the internal function ``sign`` (which appears in derivatives
    of ``abs``), so that ``str()`` of any derivative re-parses.
    """
    return Expr(_parse_node(text, allow_internal), text)


# ---------------------------------------------------------------------------------------------
# Public wrappers
# ---------------------------------------------------------------------------------------------


def _math_error(text: str, t: object, exc: BaseException | None) -> ExprError:
    why = f"{type(exc).__name__}: {exc}" if exc is not None else "non-finite value"
    return ExprError(f"cannot evaluate at t={t!r} ({why})", text=text)


class Expr:
    """A parsed expression in t: its tree `node`, the `text` it came from, and evaluators."""

    __slots__ = ("_array_fn", "_scalar_fn", "node", "text")

    def __init__(self, node: Node, text: str | None = None) -> None:
        self.node = node
        self.text = str(node) if text is None else text
        self._scalar_fn = node._scalar()
        self._array_fn = node._array()

    @property
    def scalar_fn(self) -> ScalarFn:
        """The compiled float -> float evaluator (no error wrapping: math errors propagate)."""
        return self._scalar_fn

    @property
    def array_fn(self) -> ArrayFn:
        """The compiled array evaluator; may return a float for a constant expression."""
        return self._array_fn

    @property
    def is_constant(self) -> bool:
        return isinstance(self.node, Const)

    def diff(self) -> Expr:
        """The exact d/dt (its text is the printed derivative)."""
        return Expr(self.node.diff())

    def evaluate(self, t: float | np.ndarray) -> float | np.ndarray:
        """Value at a float t (math functions), or at every element of an array of t (numpy).

        Raises :class:`ExprError` on a domain error, a division by zero, an overflow or a
        non-finite value.
        """
        if isinstance(t, np.ndarray | list | tuple) and np.ndim(t) > 0:
            ta = np.asarray(t, dtype=float)
            with np.errstate(all="ignore"):
                r = self._array_fn(ta)
            out = np.array(np.broadcast_to(r, ta.shape), dtype=float)
            bad = ~np.isfinite(out)
            if bad.any():
                raise _math_error(self.text, float(ta[bad][0]), None)
            return out
        x = float(t)
        try:
            r = self._scalar_fn(x)
        except (ArithmeticError, ValueError) as exc:
            raise _math_error(self.text, x, exc) from None
        if not math.isfinite(r):
            raise _math_error(self.text, x, None)
        return float(r)

    def __str__(self) -> str:
        return str(self.node)

    def __repr__(self) -> str:
        return f"Expr({str(self.node)!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Expr) and self.node == other.node

    def __hash__(self) -> int:
        return hash(self.node)


class VectorExpr:
    """A vector of expressions in t (e.g. a leader trajectory q_L(t) in R^m) with its exact
    first and second derivatives, built once at construction."""

    __slots__ = (
        "_a0",
        "_a1",
        "_a2",
        "_f0",
        "_f012",
        "_f1",
        "_f2",
        "d1_exprs",
        "d2_exprs",
        "exprs",
    )

    def __init__(self, exprs: Sequence[Expr]) -> None:
        if len(exprs) == 0:
            raise ExprError("a vector of expressions needs at least one entry")
        self.exprs: tuple[Expr, ...] = tuple(exprs)
        self.d1_exprs: tuple[Expr, ...] = tuple(e.diff() for e in self.exprs)
        self.d2_exprs: tuple[Expr, ...] = tuple(e.diff() for e in self.d1_exprs)
        self._f0 = _vector_fn(self.exprs)
        self._f1 = _vector_fn(self.d1_exprs)
        self._f2 = _vector_fn(self.d2_exprs)
        self._f012 = _vector_fn(self.exprs + self.d1_exprs + self.d2_exprs)
        self._a0 = tuple(e.array_fn for e in self.exprs)
        self._a1 = tuple(e.array_fn for e in self.d1_exprs)
        self._a2 = tuple(e.array_fn for e in self.d2_exprs)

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
        return self._eval(self._f0, self.exprs, t)

    def d1(self, t: float) -> np.ndarray:
        """Exact dq/dt at t, shape (dim,)."""
        return self._eval(self._f1, self.d1_exprs, t)

    def d2(self, t: float) -> np.ndarray:
        """Exact d^2q/dt^2 at t, shape (dim,)."""
        return self._eval(self._f2, self.d2_exprs, t)

    def values(self, t: float) -> list[float]:
        """q(t) as a list of floats (checked like :meth:`value`; no array is built)."""
        return self._eval_list(self._f0, self.exprs, t)

    def d1_values(self, t: float) -> list[float]:
        """dq/dt at t as a list of floats."""
        return self._eval_list(self._f1, self.d1_exprs, t)

    def d2_values(self, t: float) -> list[float]:
        """d^2q/dt^2 at t as a list of floats."""
        return self._eval_list(self._f2, self.d2_exprs, t)

    def state_values(self, t: float) -> list[float]:
        """q(t), q'(t) and q''(t) concatenated (3 * dim floats), in one evaluation and one
        check; an error is reported as :meth:`value`, :meth:`d1`, :meth:`d2` (in that order)
        would report it."""
        try:
            vals = self._f012(t)
            s = sum(vals)
            if s - s == 0.0:
                return vals
        except (ArithmeticError, ValueError):
            pass
        return self.values(t) + self.d1_values(t) + self.d2_values(t)

    @staticmethod
    def _eval(fn: Callable[[float], list[float]], exprs: tuple[Expr, ...], t: float) -> np.ndarray:
        return np.array(VectorExpr._eval_list(fn, exprs, t), dtype=float)

    @staticmethod
    def _eval_list(
        fn: Callable[[float], list[float]], exprs: tuple[Expr, ...], t: float
    ) -> list[float]:
        try:
            vals = fn(t)
            s = sum(vals)
            if s - s == 0.0:  # every entry finite (or a rare overflow of the sum; see below)
                return vals
        except (ArithmeticError, ValueError):
            pass
        # Slow path: find the failing entry and report it (or, if the check above was a false
        # alarm from an overflowing sum of finite values, return the values).
        out = []
        for i, e in enumerate(exprs):
            try:
                out.append(float(e.evaluate(t)))
            except ExprError as exc:
                raise exc.with_index(i) from None
        return out

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) at every element of the 1-D array `t`, each of shape (len(t), dim)."""
        ta = np.asarray(t, dtype=float)
        if ta.ndim != 1:
            raise ValueError(f"sample() needs a 1-D array of t, got shape {ta.shape}")
        return (
            self._sample(self._a0, self.exprs, ta),
            self._sample(self._a1, self.d1_exprs, ta),
            self._sample(self._a2, self.d2_exprs, ta),
        )

    @staticmethod
    def _sample(fns: tuple[ArrayFn, ...], exprs: tuple[Expr, ...], t: np.ndarray) -> np.ndarray:
        out = np.empty((t.shape[0], len(fns)))
        with np.errstate(all="ignore"):
            for i, f in enumerate(fns):
                out[:, i] = f(t)
        bad = ~np.isfinite(out)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            raise _math_error(exprs[col].text, float(t[row]), None).with_index(int(col))
        return out

    def __repr__(self) -> str:
        return f"VectorExpr({list(self.texts)!r})"


def _entry(item: object) -> Expr:
    if isinstance(item, str):
        return parse(item)
    if isinstance(item, numbers.Real) and not isinstance(item, bool | np.bool_):
        x = float(item)
        if not math.isfinite(x):
            raise ExprError(f"non-finite constant {item!r}")
        return Expr(Const(x), repr(item))
    raise ExprError(f"expected a string or a number, got {type(item).__name__} {item!r}")


def _vector_fn(exprs: tuple[Expr, ...]) -> Callable[[float], list[float]]:
    """One closure returning the list of the entries' values at a float t."""
    return scalar_list_fn(tuple(e.scalar_fn for e in exprs))


def scalar_list_fn(fns: Sequence[ScalarFn]) -> Callable[[float], list[float]]:
    """One closure t -> [f(t) for f in fns]: unrolled up to 4 entries, longer lists as
    concatenated halves (a list display is much cheaper than a comprehension at this size)."""
    fns = tuple(fns)
    n = len(fns)
    if n == 0:
        return lambda t: []
    if n == 1:
        (f0,) = fns
        return lambda t: [f0(t)]
    if n == 2:
        f0, f1 = fns
        return lambda t: [f0(t), f1(t)]
    if n == 3:
        f0, f1, f2 = fns
        return lambda t: [f0(t), f1(t), f2(t)]
    if n == 4:
        f0, f1, f2, f3 = fns
        return lambda t: [f0(t), f1(t), f2(t), f3(t)]
    if n <= 16:
        head, tail = scalar_list_fn(fns[: n // 2]), scalar_list_fn(fns[n // 2 :])
        return lambda t: head(t) + tail(t)
    return lambda t: [f(t) for f in fns]
