"""The whitelist walk: Python's syntax tree of an expression, node by node, into sympy."""

from __future__ import annotations

import ast
import math
import warnings
from collections.abc import Callable, Mapping
from typing import Any

import sympy

from mjsync.expr.core import (
    _MAX_EXACT_BITS,
    _MAX_EXACT_EXPONENT,
    _NOT_FINITE,
    _S,
    _TINY,
    MAX_DEPTH,
    MAX_LENGTH,
    RAND,
    ExprError,
    T,
    _one_line,
)
from mjsync.expr.functions import RealAbs, RealAtan2, RealMax, RealMin, RealSign
from mjsync.expr.printing import _as_float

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

    def __init__(
        self,
        src: str,
        offset: int,
        allow_internal: bool,
        variables: Mapping[str, sympy.Symbol] | None = None,
        random: bool = False,
    ) -> None:
        self.src = src  # the stripped source given to ast.parse (one line)
        self.raw = src.encode("utf-8")
        self.offset = offset  # characters stripped from the left of the original text
        self.funcs = frozenset(_FUNCS) if allow_internal else USER_FUNCTIONS
        self.variables = dict(variables or {})  # more names than t (a plant's state)
        self.random = random  # rand() allowed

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
        if node.id in self.variables:
            return self.variables[node.id], None
        if node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if node.id in self.funcs or (self.random and node.id == "rand"):
            raise self.fail(f"function '{node.id}' must be called", node.col_offset)
        names = ", ".join(["t", *self.variables, "pi", "e"])
        raise self.fail(f"unknown name '{node.id}' (allowed: {names})", node.col_offset)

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
        if name == "rand" and self.random:
            if node.args or node.keywords:
                raise self.fail("rand() takes no arguments", node.col_offset)
            return RAND, None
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


def _parse_sympy(
    text: str,
    allow_internal: bool,
    variables: Mapping[str, sympy.Symbol] | None = None,
    random: bool = False,
) -> sympy.Expr:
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
    conv = _Converter(src, offset, allow_internal, variables, random)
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
