"""The variable t, the limits of the language, and the error of a bad expression."""

from __future__ import annotations

import sympy

MAX_LENGTH = 10_000  # characters of one expression
MAX_DEPTH = 100  # nesting levels of one parsed expression
MAX_DERIVATIVE_NODES = 10_000  # nodes of one derivative (those of long products grow fast)
_MAX_EXACT_BITS = 100_000  # a constant power is computed exactly only below about this size
_MAX_EXACT_EXPONENT = 1024  # a power of a non-constant with a larger rational exponent: a float
_TINY = 1e-300  # a constant power smaller than this is taken as its float value

T = sympy.Symbol("t", real=True)
RAND = sympy.Symbol("rand", real=True)  # rand(): a uniform draw in [-1, 1] where allowed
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
            msg = f'in "{_shown(text)}": {msg}'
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


_SHOWN = 80  # characters of an expression quoted in an error (the reason follows it)


def _shown(text: str) -> str:
    """`text` for an error line, cut so that the reason after it stays in view."""
    shown = _display(text)
    return shown if len(shown) <= _SHOWN else f"{shown[: _SHOWN - 3]}..."


def _display(text: str) -> str:
    """`text` for a one-line message: also other unprintable characters as '?'."""
    return "".join(c if c.isprintable() else "?" for c in _one_line(text))
