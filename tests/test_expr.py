"""Tests of mjsync.expr (safe expressions in t, exact derivatives) and mjsync.leaders."""

from __future__ import annotations

import ast
import builtins
import math
import os
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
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
    ("t if t else 1", "conditional", 1),
    ("(t := 1)", "assignment", 2),
    ("t < 1", "comparison", 1),
    ("not t", "'not'", 1),
    ("~t", "'~'", 1),
    ("sin", "'sin' must be called", 1),
    ("sign(t)", "unknown function 'sign'", 1),
    ("atan2(t)", "atan2() takes 2 arguments, got 1", 1),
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


def test_rejected_code_is_not_run(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[object] = []
    monkeypatch.setattr(os, "system", lambda *a: calls.append(a) or 0)
    for text in ("__import__('os').system('true')", "().__class__.__base__.__subclasses__()"):
        with pytest.raises(ExprError):
            parse(text)
    assert calls == []


def test_parse_never_calls_eval_or_exec(monkeypatch: pytest.MonkeyPatch) -> None:
    real_compile = builtins.compile

    def forbidden(*args: object, **kwargs: object) -> object:
        raise AssertionError("eval/exec must not be used")

    def ast_only_compile(source: Any, filename: Any, mode: Any, flags: int = 0, **kw: Any) -> Any:
        # ast.parse is compile(..., flags=PyCF_ONLY_AST): allowed; compiling to code is not.
        if not flags & ast.PyCF_ONLY_AST:
            raise AssertionError("compile to code must not be used")
        return real_compile(source, filename, mode, flags, **kw)

    monkeypatch.setattr(builtins, "eval", forbidden)
    monkeypatch.setattr(builtins, "exec", forbidden)
    monkeypatch.setattr(builtins, "compile", ast_only_compile)
    for text in SEED:
        e = parse(text)
        e.diff().diff().evaluate(np.linspace(0, 1, 5))
        assert math.isfinite(e.evaluate(0.3))
    v = VectorExpr.from_strings(list(SEED))
    v.value(1.0), v.d1(1.0), v.d2(1.0), v.sample(np.linspace(0, 1, 3))
    with pytest.raises(ExprError):
        parse("__import__('os').system('true')")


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


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="t0123456789.+-*/()e pisncoaxlgqrb,_[]'\"=:", max_size=30))
def test_fuzz_only_expr_errors(text: str) -> None:
    """Arbitrary text either parses or raises ExprError; evaluation likewise."""
    try:
        e = parse(text)
    except ExprError:
        return
    for x in (e, e.diff()):
        try:
            x.evaluate(0.7)
            x.evaluate(np.array([0.1, 0.7]))
        except ExprError:
            pass


# ---------------------------------------------------------------------------------------------
# Seed expressions: values and exact derivatives
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("text", list(SEED))
def test_seed_values_agree_with_numpy(text: str) -> None:
    e = parse(text)
    assert e.text == text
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
    assert str(parse("sqrt(1 + t**2)").diff()) == "t/sqrt(1 + t**2)"
    for text in SEED:
        d2 = parse(text).diff().diff()
        assert d2.node.size() <= (150 if text.startswith("atan2") else 8), (text, str(d2))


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
        ("(2 + sin(t))**cos(t)", None),  # filled below
        ("t/(1 + t**2)", lambda t: (1 - t**2) / (1 + t**2) ** 2),
        ("3**t", lambda t: np.log(3) * 3**t),
        ("(1 + t**2)**-1.5", lambda t: -3 * t * (1 + t**2) ** -2.5),
        ("-t**2 + e*t - pi", lambda t: -2 * t + np.e),
    ]

    def gpow(t: Any) -> Any:
        u, v = 2 + np.sin(t), np.cos(t)
        return u**v * (-np.sin(t) * np.log(u) + v * np.cos(t) / u)

    cases[7] = ("(2 + sin(t))**cos(t)", gpow)
    for text, ref in cases:
        np.testing.assert_allclose(
            parse(text).diff().evaluate(ts), ref(ts), rtol=1e-12, atol=1e-12, err_msg=text
        )
    # abs'' is 0 away from the kink; sign's derivative is 0.
    assert str(parse("abs(t)").diff().diff()) == "0"


# ---------------------------------------------------------------------------------------------
# Finite-difference checks
# ---------------------------------------------------------------------------------------------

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
        np.testing.assert_allclose(arr, scal, rtol=1e-12, atol=1e-12)
        # __str__ re-parses to the identical tree (derivatives may contain internal sign()).
        assert parse(str(x), allow_internal=True) == x


@pytest.mark.parametrize("text", list(SEED))
def test_seed_str_reparses(text: str) -> None:
    e = parse(text)
    for x in (e, e.diff(), e.diff().diff()):
        y = parse(str(x))
        assert y == x
        np.testing.assert_array_equal(y.evaluate(T_POINTS), x.evaluate(T_POINTS))


# ---------------------------------------------------------------------------------------------
# Evaluation errors
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "t"), [("log(t)", -1.0), ("1/t", 0.0), ("exp(t)", 1e3)])
def test_evaluation_errors(text: str, t: float) -> None:
    e = parse(text)
    with pytest.raises(ExprError, match=re.escape(f'in "{text}": cannot evaluate at t=')):
        e.evaluate(t)
    with pytest.raises(ExprError, match="cannot evaluate"):
        e.evaluate(np.array([1.0, t]))


# ---------------------------------------------------------------------------------------------
# VectorExpr and leaders
# ---------------------------------------------------------------------------------------------


def test_vector_from_strings() -> None:
    v = VectorExpr.from_strings(["2*sin(2*t)", "cos(3*t)", 1.5, 2, np.float64(-0.25)])
    assert v.dim == len(v) == 5
    assert v.texts[:2] == ("2*sin(2*t)", "cos(3*t)")
    t = 0.9
    np.testing.assert_array_equal(
        v.value(t), [2 * math.sin(2 * t), math.cos(3 * t), 1.5, 2.0, -0.25]
    )
    np.testing.assert_array_equal(v.d1(t), [4 * math.cos(2 * t), -3 * math.sin(3 * t), 0, 0, 0])
    np.testing.assert_array_equal(v.d2(t), [-8 * math.sin(2 * t), -9 * math.cos(3 * t), 0, 0, 0])
    for out in (v.value(t), v.d1(t), v.d2(t), v.value(0)):
        assert out.shape == (5,) and out.dtype == np.float64


@pytest.mark.parametrize(
    ("texts", "index", "fragment"),
    [
        (["sin(t)", "foo(t)"], 1, "unknown function 'foo'"),
        (["x"], 0, "unknown name 'x'"),
        (["t", "t", True], 2, "expected a string or a number"),
        (["t", None], 1, "expected a string or a number"),
        ([float("nan")], 0, "non-finite"),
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
    with pytest.raises(ExprError, match=r"^entry 1: in \"log\(t\)\": cannot evaluate at t=-1"):
        v.value(-1.0)
    with pytest.raises(ExprError, match=r"^entry 1: in \"1/t\"") as info:
        v.d1(0.0)  # d/dt log(t) = 1/t
    assert info.value.index == 1
    with pytest.raises(ExprError, match=r"^entry 1: "):
        v.sample(np.array([1.0, -1.0]))
    # Huge but finite entries are fine (the fast finiteness check may not reject them).
    big = VectorExpr.from_strings(["1e308", "1e308"])
    np.testing.assert_array_equal(big.value(0.0), [1e308, 1e308])


@settings(max_examples=50, deadline=None)
@given(
    texts=st.lists(st.one_of(EXPRS, st.sampled_from(list(SEED))), min_size=1, max_size=5),
    ts=st.lists(st.floats(-2.0, 2.0), min_size=1, max_size=20),
)
def test_sample_equals_scalar(texts: list[str], ts: list[float]) -> None:
    v = VectorExpr.from_strings(texts)
    t = np.array(ts)
    q, qd, qdd = v.sample(t)
    for arr in (q, qd, qdd):
        assert arr.shape == (len(ts), v.dim)
    for k, tk in enumerate(ts):
        np.testing.assert_allclose(q[k], v.value(tk), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(qd[k], v.d1(tk), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(qdd[k], v.d2(tk), rtol=1e-12, atol=1e-12)


def test_sample_seed_and_constants() -> None:
    v = VectorExpr.from_strings(["2*sin(2*t)", "cos(3*t)", 3, "t"])
    t = np.linspace(0.0, 10.0, 1001)
    q, qd, qdd = v.sample(t)
    np.testing.assert_allclose(q[:, 0], 2 * np.sin(2 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(qd[:, 1], -3 * np.sin(3 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(qdd[:, 0], -8 * np.sin(2 * t), rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(q[:, 2], 3.0)
    np.testing.assert_array_equal(q[:, 3], t)
    np.testing.assert_array_equal(qd[:, 3], 1.0)
    q[0, 3] = 99.0  # the output does not alias the input
    assert t[0] == 0.0
    with pytest.raises(ValueError, match="1-D"):
        v.sample(np.zeros((2, 2)))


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
    with pytest.raises(AttributeError):
        s.q = s.qd  # type: ignore[misc]
    q, qd, qdd = leader.sample(np.array([t, 2.0]))
    np.testing.assert_allclose(q[0], s.q, rtol=1e-13)
    np.testing.assert_allclose(qd[0], s.qd, rtol=1e-13)
    np.testing.assert_allclose(qdd[0], s.qdd, rtol=1e-13)
    assert ExprTrajectory(VectorExpr.from_strings(["t"])).state(2.0).qd.tolist() == [1.0]
