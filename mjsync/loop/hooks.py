"""Hooks around the physics step (dm_control composer's before_step / after_step pattern).

A hook is a compiled function with the HOOK signature of `mjsync.loop.abi`, run at one stage
of every control step, plus its data (fdata, idata) and, if it can stop a lane, how its stop
codes read:

    before_substep  before every physics step (generalized forces: the disturbance, ...); these
                    cannot stop a lane (their return value is not read)
    after_control   after the law, before the physics (a non-finite u stops the lane)
    after_step      after the physics steps of the control step (divergence, effort bounds)

A stop is an `outcome`: "diverged" (the run failed) or "aborted" (asked to stop, e.g. a sweep
sample that broke its effort bound). `reason(...)` turns a code into the words of the report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Literal

import mujoco
import numba
import numpy as np

from mjsync.disturbances import DisturbanceModel, Source
from mjsync.expr import ExprError, VectorExpr
from mjsync.loop.abi import HOOK, U8, Compiled

Stage = Literal["before_substep", "after_control", "after_step"]
STAGES: tuple[Stage, ...] = ("before_substep", "after_control", "after_step")
WINDOW_EPS = 1e-9  # closed windows, as metrics.window_mask


@dataclass(frozen=True)
class Divergence:
    t: float
    agent: str
    reason: str

    def __str__(self) -> str:
        return f"diverged at t = {self.t:.4f} s: agent {self.agent}: {self.reason}"


@dataclass(frozen=True)
class StopContext:
    """What a hook's `reason` may look at: the lane's MjData (as it stopped), its control u
    (N, m), the control time t and period, the agents' coordinate maps."""

    data: mujoco.MjData
    u: np.ndarray
    t: float
    dt_control: float
    agents: Sequence[str]
    coords: Sequence[str]
    qadr: np.ndarray  # (N, m)
    dadr: np.ndarray  # (N, m)
    bound: float


class Hook:
    """One hook: its stage, kernel and data."""

    stage: ClassVar[Stage]
    kernel: ClassVar[object]
    outcome: ClassVar[Literal["diverged", "aborted"]] = "diverged"

    def compiled(self) -> Compiled:
        return Compiled(self.kernel, HOOK)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        """(fdata, idata) for control steps k0..k1-1 (constant for most hooks)."""
        return np.zeros((1, 1)), np.zeros(1, dtype=np.int64)

    def reason(self, code: int, ctx: StopContext) -> str | Divergence:
        return f"stopped by {type(self).__name__} (code {code})"


# -------------------------------------------------------------------------- disturbance
@numba.njit(HOOK, cache=True)
def _disturb(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """qfrc[dadr] = -d(t): idata = [dadr (N*m) | column of fdata per agent (N), -1: none]."""
    nm = u.shape[0] * u.shape[1]
    m = u.shape[1]
    for i in range(u.shape[0]):
        col = idata[nm + i]
        for c in range(m):  # indices unsigned (mjsync.loop.abi.U8)
            qfrc[U8(idata[i * m + c])] = -fdata[U8(j), U8(col * m + c)] if col >= 0 else 0.0
    return 0


class Disturbance(Hook):
    """d_i(t) applied as the generalized force -d_i before every physics step (the seed's
    M q'' + C q' + F + G + d = u, (2-2)). Agents with the same expressions share one column."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_disturb)

    def __init__(
        self,
        exprs: Sequence[VectorExpr | Source | None],
        dadr: np.ndarray,
        dt: float,
        n_sub: int,
        names: Sequence[str] = (),
    ) -> None:
        self.m = dadr.shape[1]
        self.dt, self.n_sub = dt, n_sub
        self.names = list(names)  # the agents', for errors
        self.unique: list[VectorExpr | DisturbanceModel] = []
        cols, seen = [], {}
        for e in exprs:
            if e is None:
                cols.append(-1)
                continue
            key = e.texts
            if key not in seen:
                seen[key] = len(self.unique)
                self.unique.append(e.make(self.m) if isinstance(e, Source) else e)
            cols.append(seen[key])
        self.cols = np.array(cols, dtype=np.int64)
        self.groups = _groups(self.cols)
        self.idata = np.concatenate([dadr.reshape(-1).astype(np.int64), self.cols])

    def table(self, k0: int, k1: int) -> np.ndarray:
        """d at every physics step of control steps k0..k1-1: (steps, n_unique * m)."""
        j0, j1 = k0 * self.n_sub, k1 * self.n_sub
        if not self.unique:
            return np.zeros((j1 - j0, 1))
        return np.ascontiguousarray(np.concatenate(self._evaluate(j0, j1, 1), axis=1))

    def _evaluate(self, j0: int, j1: int, every: int) -> list[np.ndarray]:
        """Each distinct disturbance at every `every`-th physics step of j0..j1-1 (a model:
        as it was applied, `DisturbanceModel.at_steps`); ExprError naming its agents if one
        is not finite there."""
        t = np.arange(j0, j1, every) * self.dt
        out = []
        for u, e in enumerate(self.unique):
            try:
                if isinstance(e, DisturbanceModel):
                    out.append(e.at_steps(j0, j1, self.dt)[::every])
                else:
                    out.append(e.evaluate(t))
            except ExprError as err:
                who = ", ".join(self.names[i] for i in np.flatnonzero(self.cols == u))
                raise ExprError(f"the disturbance of {who or 'an agent'}: {err}") from None
        return out

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.table(k0, k1), self.idata

    def at_control_steps(self, n: int) -> np.ndarray:
        """(n, N, m) d of every agent at control steps 0..n-1 (their first physics steps, the
        times the loop's tables give them)."""
        out = np.zeros((n, len(self.cols), self.m))
        if not self.unique or n == 0:
            return out
        table = np.concatenate(self._evaluate(0, (n - 1) * self.n_sub + 1, self.n_sub), axis=1)
        for u, agents in self.groups:
            if u >= 0:
                out[:, agents] = table[:, None, u * self.m : (u + 1) * self.m]
        return out


def _groups(cols: np.ndarray) -> list[tuple[int, slice | np.ndarray]]:
    """(column, its agents) for every column of a disturbance table and -1 (no disturbance):
    the agents as a slice when they are consecutive (numpy copies those fastest)."""
    out: list[tuple[int, slice | np.ndarray]] = []
    for u in np.unique(cols):
        idx = np.flatnonzero(cols == u)
        consecutive = bool(np.all(np.diff(idx) == 1))
        out.append((int(u), slice(int(idx[0]), int(idx[-1]) + 1) if consecutive else idx))
    return out


# -------------------------------------------------------------------------- divergence
@numba.njit(HOOK, cache=True)
def _finite_u(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    for i in range(u.shape[0]):
        for c in range(u.shape[1]):
            if not math.isfinite(u[i, c]):
                return 1
    return 0


@numba.njit(HOOK, cache=True)
def _state_bound(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """1: MuJoCo flagged a bad acceleration; 2: |q| or |q'| beyond fdata[0, 0] (or not finite).
    idata = [qadr (N*m) | dadr (N*m)]."""
    if nbad > 0:
        return 1
    bound = fdata[0, 0]
    n = idata.shape[0] // 2
    for a in range(n):  # indices unsigned (mjsync.loop.abi.U8)
        if not (abs(qpos[U8(idata[a])]) <= bound and abs(qvel[U8(idata[n + a])]) <= bound):
            return 2
    return 0


def why_diverged(ctx: StopContext, t: float) -> Divergence:
    """The first agent (in order) whose u, q or q' is not finite or out of bound, or MuJoCo's
    bad-acceleration warning (naming the agent whose dof it flagged)."""
    d = ctx.data
    bad = d.warning[mujoco.mjtWarning.mjWARN_BADQACC]
    if bad.number > 0:  # MuJoCo reset the state; its warning names the dof (lastinfo)
        owner = np.flatnonzero((ctx.dadr == bad.lastinfo).any(axis=1))
        worst = ctx.agents[int(owner[0])] if len(owner) else "?"
        return Divergence(t, worst, "MuJoCo reported a non-finite acceleration")
    for k, name in enumerate(ctx.agents):
        q, qd = d.qpos[ctx.qadr[k]], d.qvel[ctx.dadr[k]]
        for label, vals in (("u", ctx.u[k]), ("q", q), ("qd", qd)):
            if not np.all(np.isfinite(vals)):
                return Divergence(t, name, f"non-finite {label}")
            if label != "u" and np.max(np.abs(vals)) > ctx.bound:
                peak = np.max(np.abs(vals))
                return Divergence(t, name, f"|{label}| = {peak:.3g} exceeds {ctx.bound:g}")
    return Divergence(t, "?", "unknown")  # pragma: no cover  (a code was raised)


class FiniteControl(Hook):
    """A non-finite u stops the lane before it reaches the plant."""

    stage: ClassVar[Stage] = "after_control"
    kernel: ClassVar[object] = staticmethod(_finite_u)

    def reason(self, code: int, ctx: StopContext) -> Divergence:
        return why_diverged(ctx, ctx.t)


class StateBound(Hook):
    """After the physics: every |q|, |q'| finite and <= bound, and no bad acceleration flagged
    by MuJoCo (which would silently reset the state)."""

    stage: ClassVar[Stage] = "after_step"
    kernel: ClassVar[object] = staticmethod(_state_bound)

    def __init__(self, bound: float, qadr: np.ndarray, dadr: np.ndarray) -> None:
        self.fdata = np.array([[bound]], dtype=float)
        self.idata = np.concatenate([qadr.reshape(-1), dadr.reshape(-1)]).astype(np.int64)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata

    def reason(self, code: int, ctx: StopContext) -> Divergence:
        return why_diverged(ctx, ctx.t + ctx.dt_control)


# -------------------------------------------------------------------------- effort bounds
@numba.njit(HOOK, cache=True)
def _effort(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """fdata = [[t1, t2, bounds...]]; idata = [0]: entry-wise |u_i,c| <= bound_c (code 1 + c of the
    first coordinate over), idata = [1]: ||u_i|| <= bound (code 1). Only for t in [t1, t2]."""
    if not (fdata[0, 0] <= t <= fdata[0, 1]):
        return 0
    N, m = u.shape
    if idata[0] == 0:
        for c in range(m):
            for i in range(N):
                if abs(u[i, c]) > fdata[0, 2 + c]:
                    return 1 + c
        return 0
    for i in range(N):
        s = 0.0
        for c in range(m):
            s += u[i, c] * u[i, c]
        if math.sqrt(s) > fdata[0, 2]:
            return 1
    return 0


class EffortBound(Hook):
    """Stop a lane as soon as its u breaks an upper bound of `max_abs_u` (entry-wise, per
    coordinate) or `max_u_norm` inside the metric's window: the metric of the whole run would
    break it too (a sweep rejects such samples; stopping early saves their cost)."""

    stage: ClassVar[Stage] = "after_step"
    kernel: ClassVar[object] = staticmethod(_effort)
    outcome: ClassVar[Literal["diverged", "aborted"]] = "aborted"

    def __init__(
        self,
        metric: Literal["max_abs_u", "max_u_norm"],
        bound: float | Sequence[float],
        window: tuple[float, float],
        coords: Sequence[str],
    ) -> None:
        self.metric, self.coords = metric, list(coords)
        m = len(self.coords)
        if metric == "max_abs_u":
            b = list(bound) if isinstance(bound, Sequence) else [float(bound)] * m
            if len(b) != m:
                raise ValueError(f"max_abs_u bounds: {len(b)} given, one per coordinate ({m})")
            self.idata = np.array([0], dtype=np.int64)
        else:
            b = [float(bound)]  # type: ignore[arg-type]
            self.idata = np.array([1], dtype=np.int64)
        self.bound = np.array(b, dtype=float)
        self.fdata = np.array([[window[0] - WINDOW_EPS, window[1] + WINDOW_EPS, *b]], dtype=float)

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata

    def reason(self, code: int, ctx: StopContext) -> str:
        if self.metric == "max_abs_u":
            c = code - 1
            peak = float(np.abs(ctx.u[:, c]).max())
            why = f"max_abs_u[{self.coords[c]}] = {peak:.4g} > {self.bound[c]:g}"
        else:
            peak = float(np.linalg.norm(ctx.u, axis=-1).max())
            why = f"max_u_norm = {peak:.4g} > {self.bound[0]:g}"
        return f"{why} at t = {ctx.t:.4g} s"


# -------------------------------------------------------------------------- stop at a time
@numba.njit(HOOK, cache=True)
def _stop_at(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """Stop when t >= fdata[0, 0], the lanes listed in idata (all when idata is [-1])."""
    if t < fdata[0, 0]:
        return 0
    if idata[0] == -1:
        return 1
    for a in range(idata.shape[0]):
        if idata[a] == lane:
            return 1
    return 0


class StopAt(Hook):
    """Stop lanes (all, or those listed) after the control step at time >= t."""

    stage: ClassVar[Stage] = "after_step"
    kernel: ClassVar[object] = staticmethod(_stop_at)
    outcome: ClassVar[Literal["diverged", "aborted"]] = "aborted"

    def __init__(self, t: float, lanes: Sequence[int] | None = None, why: str = "asked to stop"):
        self.fdata = np.array([[t]], dtype=float)
        # [-1]: every lane; [-2]: none (an empty list)
        self.idata = np.array([-1] if lanes is None else list(lanes) or [-2], dtype=np.int64)
        self.why = why

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata

    def reason(self, code: int, ctx: StopContext) -> str:
        return self.why
