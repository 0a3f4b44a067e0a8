"""A dependency-free progress line on stderr: done/total, samples/s, ETA, best feasible cost.

On a terminal the line is redrawn in place (`\\r`, at most 10 times a second); elsewhere (CI
logs, files) a full line is printed every ~5 % of the samples and at the end.
"""

from __future__ import annotations

import math
import sys
import time
from typing import TextIO


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = round(s)
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class Progress:
    def __init__(
        self,
        total: int,
        done: int = 0,
        label: str = "sweep",
        cost_name: str = "cost",
        stream: TextIO | None = None,
        tty: bool | None = None,
    ) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.label, self.cost_name = label, cost_name
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty() if tty is None else tty
        self.t0 = time.perf_counter()
        self.best: tuple[float, int] | None = None
        self.step = max(1, math.ceil(total / 20))  # ~5 % for logs
        self.next_line = done + self.step
        self._last_draw = 0.0
        self._width = 0

    @property
    def rate(self) -> float:
        dt = time.perf_counter() - self.t0
        n = self.done - self.start_done
        return n / dt if dt > 0 and n > 0 else 0.0

    def line(self) -> str:
        rate = self.rate
        left = self.total - self.done
        eta = left / rate if rate > 0 else (0.0 if left == 0 else math.inf)
        pct = 100.0 * self.done / self.total if self.total else 100.0
        best = (
            f"best {self.cost_name} {self.best[0]:.4g} (#{self.best[1]})"
            if self.best
            else "no feasible sample yet"
        )
        return (
            f"{self.label}: {self.done}/{self.total} ({pct:3.0f}%)  {rate:.2f} samples/s  "
            f"ETA {_duration(eta)}  {best}"
        )

    def update(self, done: int, best: tuple[float, int] | None) -> None:
        self.done, self.best = done, best
        now = time.perf_counter()
        if self.tty:
            if now - self._last_draw >= 0.1 or done >= self.total:
                self._draw()
                self._last_draw = now
        elif done >= self.next_line or done >= self.total:
            print(self.line(), file=self.stream, flush=True)
            while self.next_line <= done:
                self.next_line += self.step

    def _draw(self) -> None:
        text = self.line()
        pad = max(0, self._width - len(text))
        self._width = len(text)
        self.stream.write("\r" + text + " " * pad)
        self.stream.flush()

    def start(self) -> None:
        if self.tty:
            self._draw()
        else:
            print(self.line(), file=self.stream, flush=True)

    def close(self) -> None:
        if self.tty:
            self._draw()
            self.stream.write("\n")
            self.stream.flush()
