"""Metrics of a run and the pass/fail checks on them.

    J                     sum_i sum_j rms_[t1,t2](q_L,j - q_i,j)     the seed's (2-37), [2, 10] s
    max_u_norm            max_{t in [t1,t2]} max_i ||u_i(t)||          Table 2-2, [0.2, 10] s
    max_abs_u             per coordinate: max_{t, i} |u_i,j(t)|        the effort bound of Sec. 2.4
    final_tracking_error  max_{t in [t1,t2]} max_i ||q_L - q_i||       the last second by default
    effort_rms            sqrt(mean_{t, i} ||u_i(t)||^2)                the effort window
    effort_tv             mean_i sum_k ||u_i(t_k+1) - u_i(t_k)||_1 / (t2 - t1): the total
                          variation of u per second (N m/s), what switching costs
    chattering            mean_{i, j} of the fraction of u_i,j's power above 25 Hz (the
                          reports' measure, `report.analysis.hf_power_fraction`), in [0, 1]
    error_norm_rms        sum_i rms over the window of ||q_L - q_i||: the seed's Chapter 5
                          cost J(t1, t2) (Sec. 5.6), on request
    diverged_at           the time the run diverged (null if it did not); a scenario with a
                          check on it expects its run to diverge (e.g. max: 20)

With formation offsets the error is q_L - q_i + q_diL (2-38) throughout; for a containment law
it is q_i* - q_i, the distance to the containment equilibrium (Chapter 3). Vehicles (plants
with position and angle coordinates: the ships) also report

    formation_error_pos   max_{t, i} ||(q_L - q_i + q_diL)_pos|| (m)   the last 5 s by default
    formation_error_yaw   max_{t, i} |(q_L - q_i + q_diL)_angle| (rad)
    min_separation        min_{t, i<j} ||p_i - p_j|| of the agents' origins (m), whole run
    contacts              MuJoCo contact points between different agents' hull geoms, summed
                          over the control steps (the trajectory replayed through collision
                          detection with the hulls made collidable, so it counts overlaps also
                          when contacts are off; NaN for a diverged run)
    max_force_norm        max_{t, i} ||u_i,pos|| (N), the effort window
    max_moment            max_{t, i} |u_i,angle| (N m), the largest entry
    max_moment_norm       max_{t, i} ||u_i,angle|| (N m) (the same for one angle)

and a containment law (Chapter 3) reports, on the plant's positions (all coordinates for a
plant without), over the last 10 s by default

    hull_distance         max_{t, i} distance from q_i to the convex hull of the leaders' q_l
    equilibrium_distance  max_{t, i} ||q_i - q_i*||, q* = (L_F + B)^-1 W q_L the containment
                          equilibrium (E_1 = 0 in (3-4)), W the pin weights

The effort metrics are of the command u, what the controller asks; with motors (`actuators:`)
the joints receive the lagged, limited force `Result.u_applied`. All are computed on the
control-step samples (the sampled trajectory of the seed). Windows are
closed intervals. A metric whose window holds no sample (a run that diverged earlier) is NaN,
written as null in metrics.json, and fails every check on it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsync import geometry
from mjsync.graph import Graph
from mjsync.metric_base import METRIC_PLUGINS, MetricError
from mjsync.plants.base import Plant
from mjsync.runner import Result
from mjsync.scenario import CheckSpec, MetricInstance
from mjsync.world import World, set_contacts

WINDOW_EPS = 1e-9


def window_mask(t: np.ndarray, window: tuple[float, float]) -> np.ndarray:
    return (t >= window[0] - WINDOW_EPS) & (t <= window[1] + WINDOW_EPS)


def J(result: Result, window: tuple[float, float]) -> float:
    e = result.error[window_mask(result.t, window)]
    if len(e) == 0:
        return math.nan
    return float(np.sqrt(np.mean(e**2, axis=0)).sum())


def max_u_norm(result: Result, window: tuple[float, float]) -> float:
    u = result.u[window_mask(result.t, window)]
    return float(np.linalg.norm(u, axis=2).max()) if len(u) else math.nan


def max_abs_u(result: Result, window: tuple[float, float]) -> list[float]:
    u = result.u[window_mask(result.t, window)]
    if len(u) == 0:
        return [math.nan] * result.u.shape[2]
    return [float(v) for v in np.abs(u).max(axis=(0, 1))]


def final_tracking_error(result: Result, window: tuple[float, float]) -> float:
    e = result.error[window_mask(result.t, window)]
    return float(np.linalg.norm(e, axis=2).max()) if len(e) else math.nan


def effort_rms(result: Result, window: tuple[float, float]) -> float:
    u = result.u[window_mask(result.t, window)]
    return float(np.sqrt(np.mean(np.sum(u**2, axis=2)))) if len(u) else math.nan


def effort_tv(result: Result, window: tuple[float, float]) -> float:
    mask = window_mask(result.t, window)
    u, t = result.u[mask], result.t[mask]
    if len(u) < 2:
        return math.nan
    tv = np.abs(np.diff(u, axis=0)).sum(axis=(0, 2))  # per agent
    return float(tv.mean() / (t[-1] - t[0]))


def chattering(result: Result, window: tuple[float, float]) -> float:
    from mjsync.report.analysis import hf_power_fraction  # it builds on this module

    mask = window_mask(result.t, window)
    if mask.sum() < 2:
        return math.nan
    return float(np.mean(hf_power_fraction(result.t[mask], result.u[mask])))


def diverged_at(result: Result, window: tuple[float, float]) -> float:
    """The time the run diverged (NaN if it did not): a check on it expects a divergence."""
    return math.nan if result.divergence is None else float(result.divergence.t)


def error_norm_rms(result: Result, window: tuple[float, float]) -> float:
    """sum_i rms over the window of ||e_i||: the seed's Chapter 5 cost J(t1, t2) (Sec. 5.6)."""
    e = result.error[window_mask(result.t, window)]
    if len(e) == 0:
        return math.nan
    return float(np.sqrt(np.mean(np.sum(e**2, axis=2), axis=0)).sum())


ON_REQUEST = {"error_norm_rms": error_norm_rms}  # computed when `metrics:` names them

METRICS = {
    "J": J,
    "max_u_norm": max_u_norm,
    "max_abs_u": max_abs_u,
    "final_tracking_error": final_tracking_error,
    "diverged_at": diverged_at,
    "effort_rms": effort_rms,
    "effort_tv": effort_tv,
    "chattering": chattering,
}


def _max_norm(x: np.ndarray) -> float:
    return float(np.linalg.norm(x, axis=-1).max()) if x.size else math.nan


def formation_error_pos(result: Result, window: tuple[float, float], pos: Sequence[int]) -> float:
    return _max_norm(result.error[window_mask(result.t, window)][..., list(pos)])


def formation_error_yaw(result: Result, window: tuple[float, float], ang: Sequence[int]) -> float:
    e = result.error[window_mask(result.t, window)][..., list(ang)]
    return float(np.abs(e).max()) if e.size else math.nan


def min_separation(result: Result, window: tuple[float, float], pos: Sequence[int]) -> float:
    """Smallest distance between two agents' origins (inf for one agent)."""
    p = result.q[window_mask(result.t, window)][..., list(pos)]
    n = p.shape[1]
    if len(p) == 0:
        return math.nan
    best = math.inf
    for i in range(n - 1):
        d = np.linalg.norm(p[:, i + 1 :] - p[:, i : i + 1], axis=-1)
        best = min(best, float(d.min()))
    return best


def max_force_norm(result: Result, window: tuple[float, float], pos: Sequence[int]) -> float:
    return _max_norm(result.u[window_mask(result.t, window)][..., list(pos)])


def max_moment(result: Result, window: tuple[float, float], ang: Sequence[int]) -> float:
    u = result.u[window_mask(result.t, window)][..., list(ang)]
    return float(np.abs(u).max()) if u.size else math.nan


def max_moment_norm(result: Result, window: tuple[float, float], ang: Sequence[int]) -> float:
    return _max_norm(result.u[window_mask(result.t, window)][..., list(ang)])


def contact_counts(result: Result, window: tuple[float, float], world: World) -> np.ndarray:
    """MuJoCo contacts between hull geoms of different agents at each control step in the
    window: the trajectory replayed through mj_collision on the world with its hulls made
    collidable."""
    spec = world.spec.copy()
    set_contacts(spec, world.plant, [a.name for a in world.agents], True)
    model = spec.compile()
    data = mujoco.MjData(model)
    owner = np.full(model.nbody, -1)
    for k, a in enumerate(world.agents):
        owner[a.body_ids] = k
    gowner = owner[model.geom_bodyid]
    rows = result.q[window_mask(result.t, window)]
    out = np.zeros(len(rows), dtype=np.int64)
    for k, q in enumerate(rows):
        data.qpos[world.qadr] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        if data.ncon:
            g = data.contact.geom[: data.ncon]
            out[k] = np.count_nonzero(gowner[g[:, 0]] != gowner[g[:, 1]])
    return out


def contacts(result: Result, window: tuple[float, float], world: World) -> float:
    """Contact points between different agents' hulls, summed over the control steps (NaN
    for a run that diverged: its last states are no configuration to collide)."""
    if result.divergence is not None:
        return math.nan
    return float(contact_counts(result, window, world).sum())


def hull_distance(result: Result, window: tuple[float, float], coords: Sequence[int]) -> float:
    mask = window_mask(result.t, window)
    if not mask.any():
        return math.nan
    c = list(coords)
    return float(
        geometry.hull_distance(result.q_leaders[mask][..., c], result.q[mask][..., c]).max()
    )


def equilibrium(graph: Graph, q_leaders: np.ndarray) -> np.ndarray:
    """q* (..., N, m) = (L_F + B)^-1 W q_L for leaders' q_L (..., L, m) (`Graph`)."""
    return graph.containment_equilibrium(q_leaders)


def equilibrium_distance(
    result: Result, window: tuple[float, float], coords: Sequence[int], graph: Graph
) -> float:
    mask = window_mask(result.t, window)
    if not mask.any():
        return math.nan
    c = list(coords)
    gap = result.q[mask][..., c] - equilibrium(graph, result.q_leaders[mask])[..., c]
    return float(np.linalg.norm(gap, axis=-1).max())


def compute(
    result: Result,
    windows: Mapping[str, tuple[float, float]],
    plant: Plant | None = None,
    world: World | None = None,
    graph: Graph | None = None,
    instances: Mapping[str, MetricInstance] | None = None,
) -> dict[str, object]:
    """Every metric of the run; a vehicle's (`plant` with positions and angles) too, and its
    contacts when the `world` is given (else null); a containment law's with the `graph`;
    then the named `instances`, each its metric over its followers and window."""
    out: dict[str, object] = {name: fn(result, windows[name]) for name, fn in METRICS.items()}
    if plant is not None and "hull_distance" in windows:
        coords = plant.position_coords or tuple(range(plant.m))
        out["hull_distance"] = hull_distance(result, windows["hull_distance"], coords)
        out["equilibrium_distance"] = (
            math.nan if graph is None
            else equilibrium_distance(result, windows["equilibrium_distance"], coords, graph)
        )  # fmt: skip
    if plant is not None and "formation_error_pos" in windows:
        pos, ang = plant.position_coords, plant.angle_coords
        out["formation_error_pos"] = formation_error_pos(
            result, windows["formation_error_pos"], pos
        )
        out["formation_error_yaw"] = formation_error_yaw(
            result, windows["formation_error_yaw"], ang
        )
        out["min_separation"] = min_separation(result, windows["min_separation"], pos)
        out["contacts"] = (
            math.nan if world is None else contacts(result, windows["contacts"], world)
        )
        out["max_force_norm"] = max_force_norm(result, windows["max_force_norm"], pos)
        out["max_moment"] = max_moment(result, windows["max_moment"], ang)
        out["max_moment_norm"] = max_moment_norm(result, windows["max_moment_norm"], ang)
    for name, inst in (instances or {}).items():
        of = result if inst.agents is None else result.of_agents(inst.agents)
        fn = METRICS.get(inst.base) or ON_REQUEST.get(inst.base)
        out[name] = fn(of, windows[name]) if fn else _users(name, inst.base, of, windows[name])
    return out


def _users(name: str, base: str, result: Result, window: tuple[float, float]
           ) -> float | list[float]:  # fmt: skip
    """A user's metric (`mjsync.metric_base.Metric`), its value as numbers: a list when the
    metric is a `vector` one, else one number (MetricError naming it otherwise, or when it
    raises)."""
    metric = METRIC_PLUGINS.get(base)
    try:
        value = metric(result, window)
    except Exception as e:  # a user's code: whatever it raises fails the run, in one line
        raise MetricError(f"metric {name} ({base}) raised {type(e).__name__}: {e}") from None
    try:
        if metric.vector:
            return [float(v) for v in np.asarray(value, dtype=float).reshape(-1)]
        if isinstance(value, list | tuple | np.ndarray | str | bytes):
            raise TypeError("a sequence")
        return float(value)
    except (TypeError, ValueError):
        what = "numbers" if metric.vector else "a number (vector = False)"
        raise MetricError(f"metric {name} ({base}) returned {value!r:.80}, not {what}") from None


@dataclass(frozen=True)
class CheckResult:
    name: str
    value: float | list[float]
    bound: str
    passed: bool

    def as_dict(self) -> dict[str, object]:
        return {"name": self.name, "value": self.value, "bound": self.bound, "passed": self.passed}


def _within(v: float, lo: float | None, hi: float | None) -> bool:
    if not math.isfinite(v):
        return False
    return (lo is None or v >= lo) and (hi is None or v <= hi)


def evaluate(check: CheckSpec, values: Mapping[str, object]) -> CheckResult:
    v = values[check.metric]
    name = check.metric
    if check.relative_to is not None:
        den = float(values[check.relative_to])  # type: ignore[arg-type]
        with np.errstate(divide="ignore", invalid="ignore"):
            v = float(np.float64(v) / den)  # type: ignore[arg-type]
        name = f"{check.metric} / {check.relative_to}"
    vec = list(v) if isinstance(v, list) else [v]

    def per(b: float | list[float] | None) -> list[float | None]:
        if b is None:
            return [None] * len(vec)
        return list(b) if isinstance(b, list) else [b] * len(vec)

    lo, hi = per(check.min), per(check.max)
    passed = all(_within(float(x), a, b) for x, a, b in zip(vec, lo, hi, strict=True))
    parts = []
    if check.min is not None:
        parts.append(f">= {check.min}")
    if check.max is not None:
        parts.append(f"<= {check.max}")
    return CheckResult(name, v, " and ".join(parts), passed)
