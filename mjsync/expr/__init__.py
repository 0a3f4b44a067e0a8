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

`parse` can also accept named variables beside t and ``rand()`` (for forces that depend on a
plant's state; :mod:`mjsync.expr.affine` splits them into coefficients of t).

Evaluation runs numpy code from one :func:`sympy.lambdify` per vector of expressions (numbers
printed exactly), on an array of t (a float t is an array of one). A value that is not finite
(``log(1 - t)`` from t = 1 on) is an :class:`ExprError` naming the entry, the expression and the
first such t.
"""

from mjsync.expr.core import MAX_DEPTH, MAX_DERIVATIVE_NODES, MAX_LENGTH, ExprError, T
from mjsync.expr.evaluate import Expr, VectorExpr, parse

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
