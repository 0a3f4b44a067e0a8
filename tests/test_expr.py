"""Tests of mjsync.expr (safe expressions in t as sympy expressions, exact derivatives,
vectorised evaluation) and mjsync.leaders."""

from __future__ import annotations

import ast
import builtins
import contextlib
import math
import os
import re
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from mjsync.expr import MAX_DEPTH, Expr, ExprError, VectorExpr, parse
from mjsync.leaders import ExprTrajectory, LeaderState, LeaderTrajectory

W = 2 * np.pi / 40  # the seed's slow circle frequency

# The seed's expressions and numpy references for value, first and second derivative.
SEED: dict[str, tuple[Callable[[Any], Any], Callable[[Any], Any], Callable[[Any], Any]]] = {
    "2*sin(2*t)": (
        lambda t: 2 * np.sin(2 * t),
        lambda t: 4 * np.cos(2 * t),
        lambda t: -8 * np.sin(2 * t),
    ),
    "cos(3*t)": (
        lambda t: np.cos(3 * t),
        lambda t: -3 * np.sin(3 * t),
        lambda t: -9 * np.cos(3 * t),
    ),
    "10*cos(2*pi*t/40)": (
        lambda t: 10 * np.cos(W * t),
        lambda t: -10 * W * np.sin(W * t),
        lambda t: -10 * W**2 * np.cos(W * t),
    ),
    "5*sin(2*pi*t/40)": (
        lambda t: 5 * np.sin(W * t),
        lambda t: 5 * W * np.cos(W * t),
        lambda t: -5 * W**2 * np.sin(W * t),
    ),
    "2*sin(0.1*t)": (
        lambda t: 2 * np.sin(0.1 * t),
        lambda t: 0.2 * np.cos(0.1 * t),
        lambda t: -0.02 * np.sin(0.1 * t),
    ),
    "2*cos(0.1*t) - 2": (
        lambda t: 2 * np.cos(0.1 * t) - 2,
        lambda t: -0.2 * np.sin(0.1 * t),
        lambda t: -0.02 * np.cos(0.1 * t),
    ),
    "0.05*t": (
        lambda t: 0.05 * t,
        lambda t: 0.05 + 0 * t,
        lambda t: 0 * t,
    ),
    "-0.1*t": (
        lambda t: -0.1 * t,
        lambda t: -0.1 + 0 * t,
        lambda t: 0 * t,
    ),
    # Heading of the ellipse (10 cos wt, 5 sin wt): d/dt = 50 w / (100 sin^2 + 25 cos^2).
    "atan2(5*cos(2*pi*t/40), -10*sin(2*pi*t/40))": (
        lambda t: np.arctan2(5 * np.cos(W * t), -10 * np.sin(W * t)),
        lambda t: 50 * W / (100 * np.sin(W * t) ** 2 + 25 * np.cos(W * t) ** 2),
        lambda t: (
            -7500
            * W**2
            * np.sin(W * t)
            * np.cos(W * t)
            / (100 * np.sin(W * t) ** 2 + 25 * np.cos(W * t) ** 2) ** 2
        ),
    ),
}
T_POINTS = np.array([-37.1, -3.0, -0.4, 0.0, 0.25, 1.0, 2.5, 7.3, 19.9, 40.0, 123.456])


# The expressions of scenarios/*.yaml (leader and disturbances) as (a, b) of a*sin(b*t) or
# a*cos(b*t): committed results were computed with them, so their values must not move.
SCENARIO_SIN: dict[str, tuple[float, float]] = {
    "2*sin(2*t)": (2, 2),
    "2*sin(1*t)": (2, 1),
    "1*sin(4*t)": (1, 4),
    "4*sin(2*t)": (4, 2),
    "3*sin(3*t)": (3, 3),
    "5*sin(5*t)": (5, 5),
    "4*sin(1*t)": (4, 1),
    "0.5*sin(0.2*t)": (0.5, 0.2),  # float coefficients, as in the 256-agent ring's leader
}
SCENARIO_COS: dict[str, tuple[float, float]] = {"cos(3*t)": (1, 3), "0.5*cos(0.2*t)": (0.5, 0.2)}
GRID = np.array([k * 0.001 for k in range(10001)])  # the loop's time grid, k * dt, dt = 1 ms


def _nodes(e: Expr) -> int:
    return sum(1 for _ in sympy.preorder_traversal(e.sympy))


# ---------------------------------------------------------------------------------------------
# Rejection
# ---------------------------------------------------------------------------------------------

REJECTED = [
    # (text, a fragment the message must contain, 1-based column or None)
    ("__import__('os').system('true')", "'.system'", 17),
    ("().__class__", "'.__class__'", 3),
    ("t.real", "'.real'", 2),
    ("x + 1", "'x'", 1),
    ("foo(t)", "'foo'", 1),
    ("[1][0]", "[1][0]", 1),
    ("lambda: 1", "lambda", 1),
    ("'a'", "'a'", 1),
    ("sin(t, t)", "sin() takes 1 argument, got 2", 1),
    ("sin(t=1)", "'t=1'", 5),
    ("", "empty expression", 1),
    ("2*(t", "'(' was never closed", 3),
    ("2*sin(2*t) + foo(t)", "unknown function 'foo'", 14),
    ("t // 2", "'//'", 3),
    ("t % 2", "'%'", 3),
    ("True", "boolean", 1),
    ("1j", "complex", 1),
    ("None", "None", 1),
    ("t if t else 1", "use where(c, a, b)", 1),
    ("(t := 1)", "assignment", 2),
    ("t < 1", "comparison 't < 1' is only allowed as the condition of where()", 1),
    ("2 + (t < 1)", "comparison", 6),
    ("3*(0 < t < 1)", "comparison", 4),
    ("t < 1 and t > 0", "boolean operator", 1),
    ("not t", "'not'", 1),
    ("~t", "'~'", 1),
    ("sin", "'sin' must be called", 1),
    ("sign(t)", "unknown function 'sign'", 1),
    ("atan2(t)", "atan2() takes 2 arguments, got 1", 1),
    ("min(t)", "min() takes at least 2 arguments, got 1", 1),
    ("max()", "max() takes at least 2 arguments, got 0", 1),
    ("step(t, 1)", "step() takes 1 argument, got 2", 1),
    ("where(t < 1, 2)", "where() takes 3 arguments, got 2", 1),
    ("where(t, 1, 2)", "the condition of where() must be a comparison", 7),
    ("where(True, 1, 2)", "the condition of where() must be a comparison", 7),
    ("1 + where(t - 1, 1, 2)", "condition of where()", 11),
    ("where(t in t, 1, 2)", "operator 'in' is not allowed", 7),
    ("where(t is t, 1, 2)", "operator 'is' is not allowed", 7),
    ("where(t < 1, t < 2, 0)", "comparison", 14),
    ("where(t < y, 1, 2)", "unknown name 'y'", 11),
    ("sin(*t)", "unpacking", 5),
    ("2(t)", "not '2'", 1),
    ("1e400", "non-finite", 1),
    ("[t for t in t]", "comprehension", 1),
    ("  sin(t) + y", "'y'", 12),
    ("f'{t}'", "f-string", 1),
    ("t\x00", "null", None),
    ("(t,)", "tuple", 1),
    ("{t: 1}", "dict", 1),
]


@pytest.mark.parametrize(("text", "fragment", "column"), REJECTED)
def test_rejects(text: str, fragment: str, column: int | None) -> None:
    with pytest.raises(ExprError) as info:
        parse(text)
    msg = str(info.value)
    assert fragment in msg
    assert "\n" not in msg
    assert msg.startswith(f'in "{text.replace(chr(0), "?")}": ')
    if column is not None:
        assert msg.endswith(f"at column {column}")
        assert info.value.column == column
        caret = info.value.caret().splitlines()
        assert caret[1] == " " * (column - 1) + "^"


def test_error_message_format() -> None:
    with pytest.raises(ExprError) as info:
        parse("2*sin(2*t) + foo(t)")
    assert str(info.value) == "in \"2*sin(2*t) + foo(t)\": unknown function 'foo' at column 14"
    assert isinstance(info.value, ValueError)
    assert info.value.reason == "unknown function 'foo'"
    assert info.value.with_index(3).index == 3
    assert str(info.value.with_index(3)).startswith('entry 3: in "2*sin(2*t) + foo(t)": ')


def test_rejected_code_is_not_run(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[object] = []
    monkeypatch.setattr(os, "system", lambda *a: calls.append(a) or 0)
    for text in ("__import__('os').system('true')", "().__class__.__base__.__subclasses__()"):
        with pytest.raises(ExprError):
            parse(text)
    assert calls == []


def _no_code(monkeypatch: pytest.MonkeyPatch) -> None:
    """eval and exec raise; compile only to an AST (what ast.parse does)."""
    real_compile = builtins.compile

    def forbidden(*args: object, **kwargs: object) -> object:
        raise AssertionError("eval/exec must not be used")

    def ast_only_compile(source: Any, filename: Any, mode: Any, flags: int = 0, **kw: Any) -> Any:
        if not flags & ast.PyCF_ONLY_AST:
            raise AssertionError("compile to code must not be used")
        return real_compile(source, filename, mode, flags, **kw)

    monkeypatch.setattr(builtins, "eval", forbidden)
    monkeypatch.setattr(builtins, "exec", forbidden)
    monkeypatch.setattr(builtins, "compile", ast_only_compile)


LANGUAGE_SAMPLES = [
    *SEED,
    "3*step(t - 60) + min(t, 2, sin(t)) - max(cos(t), 0.5)",
    "where(0 <= t < 5 and not t == 2 or t != t, abs(t - 1)/3, sqrt(1 + t**2))",
    "exp(-t/10)*log(2 + t**2) + tan(t/7) + e**t - pi",
]


def test_parse_and_diff_never_run_code(monkeypatch: pytest.MonkeyPatch) -> None:
    """Parsing and differentiating build sympy objects only: no eval, exec or compiled code
    (sympify/parse_expr of a string would need them)."""
    _no_code(monkeypatch)
    for text in LANGUAGE_SAMPLES:
        e = parse(text)
        assert e.diff().diff().sympy is not None
    with pytest.raises(ExprError):
        parse("__import__('os').system('true')")


# Every name that the generated numpy code may contain (besides numbers and operators).
_CODE_NAMES = {
    *("def", "return", "t", "_lambdifygenerated", "numpy", "import", "from", "linalg", "True"),
    *("sin", "cos", "tan", "exp", "log", "sqrt", "arctan2", "arctan", "abs", "sign"),
    *("heaviside", "minimum", "maximum", "where", "logical_and", "logical_or", "logical_not"),
    *("less", "less_equal", "greater", "greater_equal", "equal", "not_equal", "pi", "e"),
}


def test_generated_code_holds_only_whitelisted_names(monkeypatch: pytest.MonkeyPatch) -> None:
    """sympy.lambdify compiles code printed from the sympy tree: it names nothing but t,
    numpy functions and its own common-subexpression temporaries x0, x1, ..., whatever the
    user wrote (names in the text never get that far)."""
    sources: list[str] = []
    real_compile, real_exec = builtins.compile, builtins.exec

    def spy_compile(source: Any, filename: Any, mode: Any, flags: int = 0, **kw: Any) -> Any:
        if isinstance(source, str) and not flags & ast.PyCF_ONLY_AST:  # not ast.parse's
            sources.append(source)
        return real_compile(source, filename, mode, flags, **kw)

    def spy_exec(source: Any, *args: Any, **kw: Any) -> Any:
        if isinstance(source, str):
            sources.append(source)
        return real_exec(source, *args, **kw)

    monkeypatch.setattr(builtins, "compile", spy_compile)
    monkeypatch.setattr(builtins, "exec", spy_exec)
    v = VectorExpr.from_strings(LANGUAGE_SAMPLES)
    v.sample(np.linspace(0.1, 1, 3))
    parse("sin(t)").evaluate(0.5)
    generated = [s for s in sources if "_lambdifygenerated" in s]
    assert len(generated) >= 3  # values; values and derivatives; parse("sin(t)")
    for src in sources:
        names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", re.sub(r"\d[\d.]*e[-+]?\d+", "", src)))
        names = {n for n in names if not re.fullmatch(r"x\d+", n)}  # lambdify's cse temporaries
        assert names <= _CODE_NAMES | {"import", "from"}, (names - _CODE_NAMES, src)


def test_limits() -> None:
    with pytest.raises(ExprError, match="nested"):
        parse("+".join(["t"] * (MAX_DEPTH + 5)))
    with pytest.raises(ExprError):
        parse("(" * 500 + "t" + ")" * 500)
    with pytest.raises(ExprError, match="longer"):
        parse("t+" * 6000 + "t")
    with pytest.raises(ExprError):
        parse("1" * 5000)  # beyond Python's int-string conversion limit
    e = parse("+".join(["t"] * (MAX_DEPTH - 2)))  # just inside the limit: fully usable
    assert e.diff().diff().evaluate(1.0) == 0.0
    assert e.evaluate(2.0) == 2.0 * (MAX_DEPTH - 2)


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="t0123456789.+-*/()e pisncoaxlgqrbmwhd,_[]'\"=<>!:", max_size=30))
def test_fuzz_only_expr_errors(text: str) -> None:
    """Arbitrary text either parses or raises ExprError; derivatives and evaluation likewise."""
    try:
        e = parse(text)
    except ExprError:
        return
    try:
        xs = [e, e.diff(), e.diff().diff()]
    except ExprError:
        return
    for x in xs:
        try:
            x.evaluate(0.7)
            x.evaluate(np.array([0.1, 0.7]))
        except ExprError:
            pass


_ATOMS = st.sampled_from(
    ["t", "1", "2.5", "pi", "e", "0", "-1", "1e308", "1e-308", "10**300", "(t - t)", "9**9"]
)


def _language(c: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    cond = st.tuples(c, st.sampled_from(["<", "<=", ">", ">=", "==", "!="]), c).map(" ".join)
    return st.one_of(
        st.tuples(c, st.sampled_from(["+", "-", "*", "/", "**"]), c).map(
            lambda p: f"({p[0]} {p[1]} {p[2]})"
        ),
        st.tuples(
            st.sampled_from(["sin", "cos", "tan", "exp", "log", "sqrt", "abs", "step"]), c
        ).map(lambda p: f"{p[0]}({p[1]})"),
        st.tuples(c, c).map(lambda p: f"atan2({p[0]}, {p[1]})"),
        st.tuples(st.sampled_from(["min", "max"]), st.lists(c, min_size=2, max_size=3)).map(
            lambda p: f"{p[0]}({', '.join(p[1])})"
        ),
        st.tuples(cond, cond, c, c).map(lambda p: f"where({p[0]} or not {p[1]}, {p[2]}, {p[3]})"),
        st.tuples(cond, c, c).map(lambda p: f"where({p[0]}, {p[1]}, {p[2]})"),
    )


@settings(max_examples=300, deadline=None)
@given(st.recursive(_ATOMS, _language, max_leaves=12))
def test_fuzz_language_only_expr_errors_and_fast(text: str) -> None:
    """Random expressions of the whole language, with constants at the float limits, either
    load (value and derivatives) and evaluate, or raise ExprError; never slowly."""
    start = time.perf_counter()
    try:
        v = VectorExpr.from_strings([text])
    except ExprError:
        return
    for f in (v.sample, v.evaluate):
        with contextlib.suppress(ExprError):
            f(np.linspace(-3.0, 3.0, 13))
    assert time.perf_counter() - start < 10.0


# ---------------------------------------------------------------------------------------------
# Load-time guards: constants that are no finite real float, expressions too big to build
# ---------------------------------------------------------------------------------------------

CONSTANT_ERRORS = [
    # (text, a fragment, column)
    ("1/0", "division by zero", 2),
    ("t/0.0", "division by zero", 2),
    ("sin(t)/(t - t)", "division by zero", 7),
    ("9**9**9**9", "'9**9**9' overflows a float", 4),
    ("t + 9**9**9**9**9", "'9**9**9' overflows a float", 11),
    ("10**400", "overflows a float", 1),
    ("2*t + exp(1000)", "'exp(1000)' overflows a float", 7),
    ("1e308*10 + t", "'1e308*10' overflows a float", 1),
    ("e**1000", "overflows a float", 1),
    ("sqrt(-1)", "'sqrt(-1)' is not a real number", 1),
    ("t*log(-2)", "'log(-2)' is not a real number", 3),
    ("(-8)**(1/3)", "is not a real number", 1),
    ("(-2)**(2000000001/2)", "is not a real number", 1),
    ("log(0)", "'log(0)' is not a finite number", 1),
    ("t + log(t - t)", "'log(t - t)' is not a finite number", 5),
    ("0**-1", "is not a finite number", 1),
    ("where(t < 1/0, 1, 2)", "division by zero", 12),
]


@pytest.mark.parametrize(("text", "fragment", "column"), CONSTANT_ERRORS)
def test_constant_errors_at_load(text: str, fragment: str, column: int) -> None:
    start = time.perf_counter()
    with pytest.raises(ExprError) as info:
        parse(text)
    assert time.perf_counter() - start < 2.0  # no giant integer is computed
    assert fragment in info.value.reason
    assert str(info.value).startswith(f'in "{text}": ')
    assert info.value.column == column


def test_vector_constant_errors_name_the_entry() -> None:
    with pytest.raises(ExprError, match=r'^entry 1: in "1/0": division by zero at column 2$'):
        VectorExpr.from_strings(["t", "1/0"])
    with pytest.raises(ExprError, match=r"^entry 0: in \"9\*\*9\*\*9\*\*9\": .*overflows"):
        VectorExpr.from_strings(["9**9**9**9"])


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("(1/3)**(10**9)", 0.0),  # exact: a 1.6e9-bit denominator; in floats: 0
        ("2**-9**9 + 1", 1.0),  # exact: a 387420489-bit denominator
        ("0.5**(10**12)", 0.0),
        ("(-1)**(10**300)", 1.0),
        ("1**(10**300)", 1.0),
        ("exp(10**6*log(1 + 1/10**6))", math.exp(10**6 * math.log1p(1e-6))),
        ("2**1000/2**999", 2.0),  # exact while small
        # functions of constants are their float values (as math computes them), not exact:
        ("sqrt(2)**2 - 2", math.sqrt(2) ** 2 - 2),
        ("sin(pi)", math.sin(math.pi)),
        ("tan(pi/2)", math.tan(math.pi / 2)),
        ("atan2(0, 0)", 0.0),
    ],
)
def test_constant_powers_are_fast_and_finite(text: str, value: float) -> None:
    start = time.perf_counter()
    e = parse(text)
    assert time.perf_counter() - start < 2.0
    assert e.is_constant
    assert e.evaluate(0.0) == pytest.approx(value, rel=1e-9, abs=0.0)


def test_derivatives_too_large_are_refused_quickly() -> None:
    """The product rule makes d2 of a product of n factors ~n^3 big (sympy takes minutes at
    n = 50): such expressions are refused before sympy differentiates them."""
    for text in (
        "*".join(f"sin({k}*t)" for k in range(1, 51)),
        "*".join(f"sin({k}*t)" for k in range(1, 21)),
        "sin(" * 95 + "t" + ")" * 95,
        "min(" + ", ".join(f"sin({k}*t)" for k in range(1, 61)) + ")",
    ):
        start = time.perf_counter()
        with pytest.raises(ExprError, match=r"^entry 0: in .*derivative too large"):
            VectorExpr.from_strings([text])
        assert time.perf_counter() - start < 3.0
        parse(text)  # the expression itself is fine
    VectorExpr.from_strings(["*".join(f"sin({k}*t)" for k in range(1, 11))])  # 10: fine


# ---------------------------------------------------------------------------------------------
# Seed expressions: values and exact derivatives
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("text", list(SEED))
def test_seed_values_agree_with_numpy(text: str) -> None:
    e = parse(text)
    assert e.text == text
    assert isinstance(e.sympy, sympy.Expr)
    assert not e.is_constant
    ref = SEED[text][0](T_POINTS)
    np.testing.assert_allclose(e.evaluate(T_POINTS), ref, rtol=1e-13, atol=1e-13)
    for t, r in zip(T_POINTS, ref, strict=True):
        v = e.evaluate(float(t))
        assert isinstance(v, float)
        assert v == pytest.approx(r, rel=1e-13, abs=1e-13)


@pytest.mark.parametrize("text", list(SEED))
def test_seed_derivatives_exact(text: str) -> None:
    _, r1, r2 = SEED[text]
    d1 = parse(text).diff()
    d2 = d1.diff()
    np.testing.assert_allclose(d1.evaluate(T_POINTS), r1(T_POINTS), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d2.evaluate(T_POINTS), r2(T_POINTS), rtol=1e-12, atol=1e-12)


def test_derivatives_are_simplified() -> None:
    assert str(parse("2*sin(2*t)").diff()) == "4*cos(2*t)"
    assert str(parse("2*sin(2*t)").diff().diff()) == "-8*sin(2*t)"
    assert str(parse("cos(3*t)").diff()) == "-3*sin(3*t)"
    assert str(parse("cos(3*t)").diff().diff()) == "-9*cos(3*t)"
    assert str(parse("0.05*t").diff()) == "0.05"
    assert str(parse("0.05*t").diff().diff()) == "0"
    assert str(parse("2*cos(0.1*t) - 2").diff()) == "-0.2*sin(0.1*t)"
    assert str(parse("7").diff()) == "0"
    assert str(parse("t").diff()) == "1"
    assert str(parse("t**3").diff()) == "3*t**2"
    assert str(parse("sqrt(1 + t**2)").diff()) == "t/sqrt(t**2 + 1)"
    assert str(parse("10*cos(2*pi*t/40)").diff()) == "-pi*sin(pi*t/20)/2"
    assert parse("7").is_constant and parse("7").diff().is_constant
    for text in SEED:
        d2 = parse(text).diff().diff()
        assert _nodes(d2) <= (100 if text.startswith("atan2") else 10), (text, str(d2))


def test_exact_rules() -> None:
    ts = np.linspace(-2.0, 2.0, 9)
    cases: list[tuple[str, Callable[[Any], Any]]] = [
        ("tan(t)", lambda t: 1 / np.cos(t) ** 2),
        ("exp(2*t)", lambda t: 2 * np.exp(2 * t)),
        ("log(2 + t**2)", lambda t: 2 * t / (2 + t**2)),
        ("sqrt(2 + t**2)", lambda t: t / np.sqrt(2 + t**2)),
        ("abs(t - 0.3)", lambda t: np.sign(t - 0.3)),
        ("atan2(t, 2)", lambda t: 2 / (4 + t**2)),
        ("atan2(1, t)", lambda t: -1 / (1 + t**2)),
        ("t/(1 + t**2)", lambda t: (1 - t**2) / (1 + t**2) ** 2),
        ("3**t", lambda t: np.log(3) * 3**t),
        ("(1 + t**2)**-1.5", lambda t: -3 * t * (1 + t**2) ** -2.5),
        ("-t**2 + e*t - pi", lambda t: -2 * t + np.e),
    ]

    def gpow(t: Any) -> Any:
        u, v = 2 + np.sin(t), np.cos(t)
        return u**v * (-np.sin(t) * np.log(u) + v * np.cos(t) / u)

    cases.append(("(2 + sin(t))**cos(t)", gpow))
    for text, ref in cases:
        np.testing.assert_allclose(
            parse(text).diff().evaluate(ts), ref(ts), rtol=1e-12, atol=1e-12, err_msg=text
        )
    # abs(u)' = sign(u) u' for any real u (no re/im of sympy's complex Abs); sign' = 0.
    assert str(parse("abs(t)").diff()) == "sign(t)"
    assert str(parse("abs(t)").diff().diff()) == "0"
    assert str(parse("abs(log(t))").diff()) == "sign(log(t))/t"


H1 = 1e-5  # central difference of the value -> first derivative
H2 = 1e-4  # second difference of the value -> second derivative


def _fd1(f: Callable[[float], float], t: float, h: float = H1) -> float:
    return (f(t + h) - f(t - h)) / (2 * h)


def _fd2(f: Callable[[float], float], t: float, h: float = H2) -> float:
    return (f(t + h) - 2 * f(t) + f(t - h)) / (h * h)


def _check_fd(e: Expr, t: float, *, guard: bool) -> None:
    """Exact d1, d2 against finite differences at t.

    Tolerances are relative to s = max(1, |f|, |f'|, |f''|) (the finite differences' round-off
    grows with |f|). With `guard`, points where the finite differences are not themselves
    accurate to well within the tolerance (estimated by step doubling) are skipped.
    """
    d1, d2 = e.diff(), e.diff().diff()
    f0, f1, f2 = e.evaluate, d1.evaluate, d2.evaluate
    v, x1, x2 = f0(t), f1(t), f2(t)
    s = max(1.0, abs(v), abs(x1), abs(x2))
    a1, a2, a21 = _fd1(f0, t), _fd2(f0, t), _fd1(f1, t)
    if guard:
        assume(abs(a1 - _fd1(f0, t, 2 * H1)) < 1e-7 * s)
        assume(abs(a2 - _fd2(f0, t, 2 * H2)) < 1e-5 * s)
        assume(abs(a21 - _fd1(f1, t, 2 * H1)) < 1e-7 * s)
    assert abs(a1 - x1) <= 1e-5 * s, (str(e), t, a1, x1)
    assert abs(a2 - x2) <= 1e-3 * s, (str(e), t, a2, x2)
    assert abs(a21 - x2) <= 1e-5 * s, (str(e), t, a21, x2)  # d2 vs difference of d1


@settings(max_examples=200, deadline=None)
@given(text=st.sampled_from(list(SEED)), t=st.floats(-100.0, 100.0))
def test_seed_fd(text: str, t: float) -> None:
    if text.startswith("atan2("):
        # atan2(5 cos wt, -10 sin wt) jumps by 2 pi where its first argument crosses 0 with the
        # second negative (t = 10 + 40 n): a branch cut, where finite differences are no
        # derivative. Stay 1e-2 s away from it.
        assume(abs((t - 10.0 + 20.0) % 40.0 - 20.0) > 1e-2)
    _check_fd(parse(text), t, guard=False)


def test_fd_check_has_teeth() -> None:
    """The finite-difference check rejects derivatives with typical mistakes."""
    wrong = {
        "sin(2*t)": "cos(2*t)",  # chain rule forgotten
        "cos(3*t)": "3*sin(3*t)",  # sign
        "t**3": "3*t**3",  # power rule exponent
        "t/(1 + t**2)": "1/(1 + t**2)**2",  # quotient rule half
        "atan2(t, 2)": "2/(2 + t**2)",  # missing square
    }
    for text, bad in wrong.items():
        f, g = parse(text).evaluate, parse(bad).evaluate
        t = 0.7
        s = max(1.0, abs(f(t)), abs(g(t)))
        assert abs(_fd1(f, t) - g(t)) > 1e-5 * s, text


def _pos(a: str) -> str:
    return f"(2 + sin({a}))"


_CONST = st.floats(-2.0, 2.0, allow_nan=False).map(lambda x: f"{x:.3g}")
_LEAF = st.one_of(
    st.just("t"),
    _CONST.map(lambda c: f"({c}*t)"),
    _CONST.map(lambda c: f"(t - {c})"),
    st.sampled_from(["pi", "e"]),
    _CONST,
)


def _extend(c: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    two = st.tuples(c, c)
    return st.one_of(
        two.map(lambda p: f"({p[0]}) + ({p[1]})"),
        two.map(lambda p: f"({p[0]}) - ({p[1]})"),
        two.map(lambda p: f"({p[0]}) * ({p[1]})"),
        two.map(lambda p: f"({p[0]}) / {_pos(p[1])}"),
        two.map(lambda p: f"({p[0]}) / (1 + ({p[1]})**2)"),
        two.map(lambda p: f"{_pos(p[0])}**cos({p[1]})"),  # general u**v
        two.map(lambda p: f"atan2({p[0]}, 2 + cos({p[1]}))"),
        two.map(lambda p: f"atan2({_pos(p[0])}, {p[1]})"),  # x may be negative
        c.map(lambda a: f"-({a})"),
        c.map(lambda a: f"+({a})"),
        c.map(lambda a: f"sin({a})"),
        c.map(lambda a: f"cos({a})"),
        c.map(lambda a: f"tan(0.5*sin({a}))"),
        c.map(lambda a: f"exp(cos({a}))"),
        c.map(lambda a: f"log{_pos(a)}"),
        c.map(lambda a: f"sqrt{_pos(a)}"),
        c.map(lambda a: f"abs(1.5 + sin({a}))"),
        c.map(lambda a: f"abs(sin({a}) - 1.5)"),
        c.map(lambda a: f"({a})**2"),
        c.map(lambda a: f"({a})**3"),
        c.map(lambda a: f"{_pos(a)}**0.5"),
        c.map(lambda a: f"{_pos(a)}**-1.5"),
        c.map(lambda a: f"2**sin({a})"),
    )


EXPRS = st.recursive(_LEAF, _extend, max_leaves=6)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(text=EXPRS, t=st.floats(-2.0, 2.0))
def test_random_expressions_fd(text: str, t: float) -> None:
    _check_fd(parse(text), t, guard=True)


@settings(max_examples=200, deadline=None)
@given(text=EXPRS)
def test_random_expressions_vectorized_and_reparsable(text: str) -> None:
    e = parse(text)
    ts = np.linspace(-2.0, 2.0, 7)
    for x in (e, e.diff(), e.diff().diff()):
        arr = x.evaluate(ts)
        assert isinstance(arr, np.ndarray) and arr.shape == ts.shape
        scal = np.array([x.evaluate(float(t)) for t in ts])
        np.testing.assert_array_equal(arr, scal)  # a float t is an array of one
        # __str__ re-parses (derivatives may contain sign()) to the same function; not always
        # to the same sympy tree: sympy's derivatives keep products like 2*(cos(t) + 2) that
        # parsing distributes.
        y = parse(str(x), allow_internal=True)
        np.testing.assert_allclose(y.evaluate(ts), arr, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("text", list(SEED))
def test_seed_str_reparses(text: str) -> None:
    e = parse(text)
    for x in (e, e.diff(), e.diff().diff()):
        y = parse(str(x))
        assert y == x
        np.testing.assert_array_equal(y.evaluate(T_POINTS), x.evaluate(T_POINTS))


# ---------------------------------------------------------------------------------------------
# step, min, max, where and conditions
# ---------------------------------------------------------------------------------------------


def test_step() -> None:
    e = parse("3*step(t - 60)")
    assert str(e) == "3*step(t - 60)"
    ts = np.array([-1.0, 59.999, 60.0, 60.001, 100.0])
    np.testing.assert_array_equal(e.evaluate(ts), [0, 0, 3, 3, 3])
    assert str(e.diff()) == "0"  # the DiracDelta of the jump is dropped
    assert parse("step(0)").evaluate(5.0) == 1.0  # 1 for x >= 0
    assert parse("step(-1e-300)").evaluate(5.0) == 0.0
    assert parse("step(t)").evaluate(-0.0) == 1.0
    # a fault from 60 s on, on a smooth signal: derivatives of the smooth part only
    v = VectorExpr.from_strings(["sin(t) + 3*step(t - 60)"])
    q, qd, qdd = v.sample(np.array([59.0, 61.0]))
    np.testing.assert_array_equal(q[:, 0], [math.sin(59.0), math.sin(61.0) + 3])
    np.testing.assert_array_equal(qd[:, 0], [math.cos(59.0), math.cos(61.0)])
    np.testing.assert_array_equal(qdd[:, 0], [-math.sin(59.0), -math.sin(61.0)])


def test_min_max() -> None:
    ts = np.linspace(-3.0, 3.0, 61)
    e = parse("min(t, 2*sin(t), 0.5)")
    np.testing.assert_array_equal(e.evaluate(ts), np.minimum(np.minimum(ts, 2 * np.sin(ts)), 0.5))
    e = parse("max(cos(2*t), t**2 - 1, -0.25)")
    ref = np.maximum(np.maximum(np.cos(2 * ts), ts**2 - 1), -0.25)
    np.testing.assert_array_equal(e.evaluate(ts), ref)
    assert str(parse("min(t, 2, 3, t)")) == "min(t, 2)"  # duplicates and beaten constants go
    assert str(parse("min(min(t, 1), min(sin(t), 2))")) == "min(t, 1, sin(t))"  # flattened
    assert str(parse("max(1, 2, pi)")) == "pi"
    assert parse("min(1, 2, pi)").sympy == 1
    assert str(parse("min(t, 2)").diff()) == "where(t <= 2, 1, 0)"
    # d/dt is the derivative of the least argument; at a tie, of the first tied one
    d = parse("min(t, 2)").diff()
    np.testing.assert_array_equal(d.evaluate(np.array([1.0, 2.0, 3.0])), [1, 1, 0])
    d = parse("min(2, t)").diff()
    np.testing.assert_array_equal(d.evaluate(np.array([1.0, 2.0, 3.0])), [1, 0, 0])
    d = parse("max(t, -t)").diff()  # abs(t)
    np.testing.assert_array_equal(d.evaluate(np.array([-1.0, 0.0, 1.0])), [-1, 1, 1])
    assert str(parse("max(t, -t)").diff().diff()) == "0"


def test_where_and_conditions() -> None:
    e = parse("where(t < 1, t**2, 2*t - 1)")
    assert str(e) == "where(t < 1, t**2, 2*t - 1)"
    assert str(e.diff()) == "where(t < 1, 2*t, 2)"
    assert str(e.diff().diff()) == "where(t < 1, 2, 0)"
    ts = np.array([-1.0, 0.5, 1.0, 3.0])
    np.testing.assert_array_equal(e.evaluate(ts), [1.0, 0.25, 1.0, 5.0])
    cases = {
        "where(0 <= t < 5, 1, 0)": [0, 1, 1, 1, 1, 0],  # chained
        "where(t < 0 or t > 4.99, 1, 0)": [1, 0, 0, 0, 1, 1],
        "where(not t < 1, 1, 0)": [0, 0, 0, 1, 1, 1],
        "where(t >= 0 and t <= 1 and not t == 0.5, 1, 0)": [0, 1, 0, 1, 0, 0],
        "where(t == 0.5, 1, where(t != 5, 2, 3))": [2, 2, 1, 2, 2, 3],
        "where(t > 1, 1, 0) + where(1 >= t, 10, 0)": [10, 10, 10, 10, 1, 1],
    }
    ts = np.array([-1.0, 0.0, 0.5, 1.0, 4.999, 5.0])
    for text, ref in cases.items():
        np.testing.assert_array_equal(parse(text).evaluate(ts), ref, err_msg=text)
        assert parse(str(parse(text))) == parse(text), text  # str() re-parses
    # == is exact, in floats
    e = parse("where(t == 0.1 + 0.2, 1, 0)")
    assert e.evaluate(0.3) == 0.0 and e.evaluate(0.1 + 0.2) == 1.0
    # decided conditions fold away; a branch not taken may be undefined there
    assert str(parse("where(1 < 2, t, 3)")) == "t"
    assert parse("where(pi < 22/7, 3, t)").is_constant
    assert parse("where(t > 0, log(t), 0)").evaluate(-1.0) == 0.0


# (expression, its branch at t: the derivative is smooth where the branch does not change)
PIECEWISE: dict[str, Callable[[float], object]] = {
    "3*step(t - 1) + sin(t)": lambda t: t >= 1,
    "min(t, 2*sin(t), 0.5)": lambda t: int(np.argmin([t, 2 * math.sin(t), 0.5])),
    "max(cos(2*t), t**2 - 1)": lambda t: cos_2t_vs(t),
    "where(t < 1, t**2, 2*t - 1) + where(0 <= t < 0.5 or t > 2, cos(t), -t)": lambda t: (
        t < 1,
        0 <= t < 0.5 or t > 2,
    ),
    "abs(sin(2*t))*exp(-t)": lambda t: math.sin(2 * t) > 0,
    "min(max(t, -1), 1)**3": lambda t: (t > -1, t < 1),
    "where(not t >= 0, step(-t)*t**2, max(t, 1)*t)": lambda t: (t < 0, t > 1),
}


def cos_2t_vs(t: float) -> bool:
    return math.cos(2 * t) > t**2 - 1


@settings(max_examples=300, deadline=None)
@given(text=st.sampled_from(list(PIECEWISE)), t=st.floats(-3.0, 3.0))
def test_piecewise_derivatives_fd(text: str, t: float) -> None:
    """Away from switching points, the piecewise derivatives are the exact ones."""
    branch = PIECEWISE[text]
    assume(all(branch(t + h) == branch(t) for h in (-5e-4, -2e-4, 2e-4, 5e-4)))
    _check_fd(parse(text), t, guard=False)


def test_piecewise_fd_check_has_teeth() -> None:
    """Across a switching point the finite differences disagree (so the test above does skip
    what it must skip)."""
    e = parse("min(t, 2*sin(t), 0.5)")
    with pytest.raises(AssertionError):
        _check_fd(e, 0.5, guard=False)


# ---------------------------------------------------------------------------------------------
# Evaluation errors: at run time, with the first t that fails
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "t", "got"), [("log(t)", -1.0, "nan"), ("1/t", 0.0, "inf"), ("exp(t)", 1e3, "inf")]
)
def test_evaluation_errors(text: str, t: float, got: str) -> None:
    e = parse(text)
    msg = f'in "{text}": not finite at t = {t:g} s (got {got})'
    with pytest.raises(ExprError) as info:
        e.evaluate(t)
    assert str(info.value) == msg
    with pytest.raises(ExprError, match=re.escape(msg)):
        e.evaluate(np.array([1.0, t, t]))


def test_run_time_errors_name_entry_expression_and_first_time() -> None:
    v = VectorExpr.from_strings(["2*sin(2*t)", "log(1 - t)"])
    msg = 'entry 1: in "log(1 - t)": not finite at t = 1 s (got -inf)'
    with pytest.raises(ExprError) as info:
        v.sample(GRID)
    assert str(info.value) == msg
    assert info.value.index == 1
    with pytest.raises(ExprError, match=re.escape(msg)):
        v.evaluate(GRID)
    v.sample(GRID[GRID < 1.0])  # fine before 1 s
    # the first t over all entries
    v = VectorExpr.from_strings(["log(3 - t)", "log(2 - t)"])
    with pytest.raises(ExprError, match=r'^entry 1: in "log\(2 - t\)": not finite at t = 2 s'):
        v.evaluate(GRID)
    v = VectorExpr.from_strings(["sqrt(t - 2)"])
    with pytest.raises(ExprError, match=r"not finite at t = 0 s \(got nan\)$"):
        v.sample(GRID)
    # from 2 s on the value is finite, but not the first derivative at 2 s; evaluate() computes
    # values only
    later = 2.0 + GRID
    assert v.evaluate(later)[0, 0] == 0.0
    with pytest.raises(ExprError) as info:
        v.sample(later)
    assert str(info.value) == (
        "entry 0: in \"sqrt(t - 2)\": first derivative '1/sqrt(t - 2)/2' not finite at t = 2 s"
        " (got inf)"
    )


# ---------------------------------------------------------------------------------------------
# VectorExpr and leaders
# ---------------------------------------------------------------------------------------------


def test_vector_from_strings() -> None:
    v = VectorExpr.from_strings(["2*sin(2*t)", "cos(3*t)", 1.5, 2, np.float64(-0.25)])
    assert v.dim == len(v) == 5
    assert v.texts == ("2*sin(2*t)", "cos(3*t)", "1.5", "2", "-0.25")
    assert all(isinstance(e, Expr) for e in v.exprs)
    t = 0.9
    np.testing.assert_array_equal(
        v.value(t), [2 * math.sin(2 * t), math.cos(3 * t), 1.5, 2.0, -0.25]
    )
    np.testing.assert_array_equal(v.d1(t), [4 * math.cos(2 * t), -3 * math.sin(3 * t), 0, 0, 0])
    np.testing.assert_array_equal(v.d2(t), [-8 * math.sin(2 * t), -9 * math.cos(3 * t), 0, 0, 0])
    for out in (v.value(t), v.d1(t), v.d2(t), v.value(0)):
        assert out.shape == (5,) and out.dtype == np.float64
    ts = np.array([0.0, 0.5, 0.9])
    values = v.evaluate(ts)
    assert values.shape == (3, 5) and values.dtype == np.float64
    np.testing.assert_array_equal(values[:, 2:], [[1.5, 2.0, -0.25]] * 3)  # broadcast
    np.testing.assert_array_equal(values[2], v.value(t))


@pytest.mark.parametrize(
    ("texts", "index", "fragment"),
    [
        (["sin(t)", "foo(t)"], 1, "unknown function 'foo'"),
        (["x"], 0, "unknown name 'x'"),
        (["t", "t", True], 2, "expected a string or a number"),
        (["t", np.bool_(False)], 1, "expected a string or a number"),
        (["t", None], 1, "expected a string or a number"),
        ([float("nan")], 0, "non-finite"),
        ([10**400], 0, "too large"),
        (["t", ""], 1, "empty expression"),
    ],
)
def test_vector_entry_errors(texts: list[Any], index: int, fragment: str) -> None:
    with pytest.raises(ExprError) as info:
        VectorExpr.from_strings(texts)
    assert info.value.index == index
    assert str(info.value).startswith(f"entry {index}: ")
    assert fragment in str(info.value)


def test_vector_rejects_non_lists() -> None:
    with pytest.raises(ExprError, match="list"):
        VectorExpr.from_strings("sin(t)")  # type: ignore[arg-type]
    with pytest.raises(ExprError, match="at least one"):
        VectorExpr.from_strings([])


def test_vector_evaluation_error_names_entry() -> None:
    v = VectorExpr.from_strings(["t", "log(t)"])
    with pytest.raises(ExprError, match=r'^entry 1: in "log\(t\)": not finite at t = -1 s'):
        v.value(-1.0)
    with pytest.raises(ExprError) as info:
        v.d1(0.0)  # d/dt log(t) = 1/t (the value, -inf, is not what d1 reports)
    assert str(info.value) == (
        "entry 1: in \"log(t)\": first derivative '1/t' not finite at t = 0 s (got inf)"
    )
    assert info.value.index == 1
    with pytest.raises(ExprError, match=r"^entry 1: .*second derivative '-1/t\*\*2'"):
        v.d2(0.0)
    with pytest.raises(ExprError, match=r"^entry 1: "):
        v.sample(np.array([1.0, -1.0]))
    # Huge but finite entries are fine.
    big = VectorExpr.from_strings(["1e308", "1e308"])
    np.testing.assert_array_equal(big.value(0.0), [1e308, 1e308])


@settings(max_examples=50, deadline=None)
@given(
    texts=st.lists(st.one_of(EXPRS, st.sampled_from(list(SEED))), min_size=1, max_size=5),
    ts=st.lists(st.floats(-2.0, 2.0), min_size=1, max_size=20),
)
def test_sample_equals_scalar(texts: list[str], ts: list[float]) -> None:
    """sample(), evaluate() and the scalar value/d1/d2 run the same numpy code: the same bits
    (numpy's loops give the same result for an element whatever the array's length)."""
    v = VectorExpr.from_strings(texts)
    t = np.array(ts)
    q, qd, qdd = v.sample(t)
    for arr in (q, qd, qdd):
        assert arr.shape == (len(ts), v.dim) and arr.dtype == np.float64
    np.testing.assert_array_equal(v.evaluate(t), q)
    for k, tk in enumerate(ts):
        np.testing.assert_array_equal(q[k], v.value(tk))
        np.testing.assert_array_equal(qd[k], v.d1(tk))
        np.testing.assert_array_equal(qdd[k], v.d2(tk))
    for i, e in enumerate(v.exprs):
        np.testing.assert_allclose(q[:, i], e.evaluate(t), rtol=1e-12, atol=1e-12)


def test_sample_seed_and_constants() -> None:
    v = VectorExpr.from_strings(["2*sin(2*t)", "cos(3*t)", 3, "t"])
    t = np.linspace(0.0, 10.0, 1001)
    q, qd, qdd = v.sample(t)
    np.testing.assert_allclose(q[:, 0], 2 * np.sin(2 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(qd[:, 1], -3 * np.sin(3 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(qdd[:, 0], -8 * np.sin(2 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(q[:, 2], 3.0)
    np.testing.assert_array_equal(qd[:, 2], 0.0)
    np.testing.assert_array_equal(q[:, 3], t)
    np.testing.assert_array_equal(qd[:, 3], 1.0)
    np.testing.assert_array_equal(qdd[:, 3], 0.0)
    q[0, 3] = 99.0  # the output does not alias the input
    assert t[0] == 0.0
    for arr in (q, qd, qdd):
        assert arr.flags.c_contiguous
    with pytest.raises(ValueError, match="1-D"):
        v.sample(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="1-D"):
        v.evaluate(np.float64(1.0))  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Bit identity of the scenarios' expressions
# ---------------------------------------------------------------------------------------------


def test_numpy_sin_cos_are_math_sin_cos() -> None:
    """An assumption that the bit identity below rests on: numpy's float64 sin and cos of an
    array give, element for element, the bits of math.sin and math.cos (the C library's). numpy
    may dispatch SIMD versions by CPU; were they different on some machine, this fails first."""
    for c in (1.0, 2.0, 3.0, 4.0, 5.0, 0.1, 2 * math.pi / 40):
        x = c * GRID
        sin_ref = np.array([math.sin(v) for v in x])
        cos_ref = np.array([math.cos(v) for v in x])
        np.testing.assert_array_equal(np.sin(x), sin_ref, err_msg=f"sin({c}*t)")
        np.testing.assert_array_equal(np.cos(x), cos_ref, err_msg=f"cos({c}*t)")


def test_scenario_expressions_bit_identical() -> None:
    """The expressions of scenarios/*.yaml give, on the loop's grid, the bits of the previous
    (hand-written) implementation, which computed a*sin(b*t) and its derivatives as
    (constant) * math.sin((constant) * t) with the constants folded: a*b, -a*b*b."""
    texts = [*SCENARIO_SIN, *SCENARIO_COS]
    v = VectorExpr.from_strings(texts)
    q, qd, qdd = v.sample(GRID)
    np.testing.assert_array_equal(v.evaluate(GRID), q)
    for i, text in enumerate(texts):
        if text in SCENARIO_SIN:
            a, b = SCENARIO_SIN[text]
            f0, f1, f2 = math.sin, math.cos, math.sin
            c0, c1, c2 = float(a), float(a * b), float(-a * b * b)
        else:
            a, b = SCENARIO_COS[text]
            f0, f1, f2 = math.cos, math.sin, math.cos
            c0, c1, c2 = float(a), float(-a * b), float(-a * b * b)
        bt = [float(b) * t for t in GRID]
        ref0 = [c0 * f0(x) for x in bt]
        ref1 = [c1 * f1(x) for x in bt]
        ref2 = [c2 * f2(x) for x in bt]
        np.testing.assert_array_equal(q[:, i], ref0, err_msg=text)
        np.testing.assert_array_equal(qd[:, i], ref1, err_msg=text)
        np.testing.assert_array_equal(qdd[:, i], ref2, err_msg=text)
    leader = ExprTrajectory.from_strings(["2*sin(2*t)", "cos(3*t)"])
    lq, lqd, lqdd = leader.sample(GRID)
    for k in range(0, len(GRID), 997):
        s = leader.state(float(GRID[k]))
        np.testing.assert_array_equal(s.q, lq[k])
        np.testing.assert_array_equal(s.qd, lqd[k])
        np.testing.assert_array_equal(s.qdd, lqdd[k])


def test_expr_trajectory() -> None:
    leader = ExprTrajectory.from_strings(["2*sin(2*t)", "cos(3*t)"])  # seed Sec. 2.4
    assert isinstance(leader, LeaderTrajectory)
    assert leader.dim == 2
    t = 1.3
    s = leader.state(t)
    assert isinstance(s, LeaderState)
    np.testing.assert_array_equal(s.q, [2 * math.sin(2 * t), math.cos(3 * t)])
    np.testing.assert_array_equal(s.qd, [4 * math.cos(2 * t), -3 * math.sin(3 * t)])
    np.testing.assert_array_equal(s.qdd, [-8 * math.sin(2 * t), -9 * math.cos(3 * t)])
    for x in (s.q, s.qd, s.qdd):
        assert x.shape == (2,) and x.dtype == np.float64
    with pytest.raises(AttributeError):
        s.q = s.qd  # type: ignore[misc]
    q, qd, qdd = leader.sample(np.array([t, 2.0]))
    np.testing.assert_array_equal(q[0], s.q)
    np.testing.assert_array_equal(qd[0], s.qd)
    np.testing.assert_array_equal(qdd[0], s.qdd)
    assert ExprTrajectory(VectorExpr.from_strings(["t"])).state(2.0).qd.tolist() == [1.0]
    assert repr(leader) == "ExprTrajectory(['2*sin(2*t)', 'cos(3*t)'])"
    with pytest.raises(ExprError, match=r"^entry 1: in \"log\(t\)\": not finite at t = 0 s"):
        leader_log = ExprTrajectory.from_strings(["t", "log(t)"])
        leader_log.state(0.0)
