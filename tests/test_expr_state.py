"""Expressions with a plant's state variables and rand(), and their affine split (for forces
like the seed's Sec. 3.4 AUV disturbance)."""

from __future__ import annotations

import pytest
import sympy

from mjsync.expr import ExprError, parse
from mjsync.expr.affine import affine
from mjsync.expr.core import RAND, T

NU = ("u", "v", "w", "p", "q", "r")


def test_variables_and_rand_parse_only_where_allowed() -> None:
    e = parse("0.2*w*rand()", variables=NU, random=True)
    assert e.sympy.free_symbols == {sympy.Symbol("w", real=True), RAND}
    with pytest.raises(ExprError, match=r"unknown name 'w' \(allowed: t, pi, e\)"):
        parse("0.2*w")
    with pytest.raises(ExprError, match="unknown function 'rand'"):
        parse("rand()", variables=NU)
    with pytest.raises(ExprError, match="rand\\(\\) takes no arguments"):
        parse("rand(1)", random=True)
    with pytest.raises(ExprError, match=r"unknown name 'x' \(allowed: t, u, v, w, p, q, r"):
        parse("x*u", variables=NU)


@pytest.mark.parametrize(
    ("text", "c0", "coefs"),
    [
        ("u*sin(0.5*t)", "0", {"u": "sin(0.5*t)"}),
        ("0.5*v*sin(2.5*t)", "0", {"v": "0.5*sin(2.5*t)"}),
        ("0.2*w*rand()", "0", {"w": "0.2*rand"}),
        ("3 + cos(t)*(u - 2*r)", "3", {"u": "cos(t)", "r": "-2*cos(t)"}),
        ("sin(t)", "sin(t)", {}),
    ],
)
def test_affine_split(text: str, c0: str, coefs: dict) -> None:
    got0, got = affine(parse(text, variables=NU, random=True), NU)
    loc = {"t": T, "rand": RAND}
    assert sympy.simplify(got0 - sympy.sympify(c0, locals=loc)) == 0
    for v, c in zip(NU, got, strict=True):
        want = sympy.sympify(coefs.get(v, "0"), locals=loc)
        assert sympy.simplify(c - want) == 0, (v, c, want)


@pytest.mark.parametrize("text", ["u*v", "u**2", "sin(u)", "abs(w)*w", "exp(t*r)"])
def test_not_affine_is_an_error(text: str) -> None:
    with pytest.raises(ExprError, match="must be affine in u, v, w, p, q, r"):
        affine(parse(text, variables=NU, random=True), NU)
