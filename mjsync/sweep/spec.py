"""Sweep files: a strict, versioned schema for gain-tuning sweeps, and deterministic sampling.

The seed's protocol (Klotz 2015, Sec. 2.4): for each control law, draw 10,000 random gain
vectors inside hand-chosen ranges, simulate each, reject a sample unless its effort stays within
|u| <= [500, 150] N m entry-wise for t in [0.2, 10] s, and keep the feasible sample of least
J, the (2-37) tracking cost over [2, 10] s. A sweep file says exactly that:

    schema_version: 1
    name: ch2_rise
    base: ../ch2_sync_rise.yaml          # relative to this file, or a packaged scenario name
    seed: 2015
    sampler: random                      # random | grid
    budget: 10000
    gains:
      k:      {low: 5, high: 55}         # scale: linear (default) or log
      alpha1: {low: 0.6, high: 15, scale: log}
      chi:    {values: [0, 100, 200]}    # a list of values: uniform choice (random), axis (grid)
    cost: J                              # a metric of mjsync.metrics, minimized (or an
                                         # expression of them: J + 1e-6 * effort_tv)
    constraints:
      - {metric: max_abs_u, max: [500, 150]}

Errors are `mjsync.scenario.ScenarioError`s (file, key path, reason), exactly as for scenario
files. Sample k's gains depend on (seed, k) only (`mjsync.rng.stream(seed, "sweep", k)`), so a
sweep's samples never depend on the worker count, the finishing order, or a resume.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError

from mjsync.controllers import get_law
from mjsync.expr import ExprError
from mjsync.names import did_you_mean, unknown
from mjsync.paths import resolve_scenario, resolve_sweep
from mjsync.rng import stream
from mjsync.scenario import (
    CheckSpec,
    Loaded,
    ScenarioError,
    Strict,
    first_error,
    is_vector,
    load,
    locate,
    metric_names,
    read_yaml,
)
from mjsync.sweep import cost

SWEEP_SCHEMA_VERSION = 1


class GainSpec(Strict):
    """One swept gain: a range [low, high] (random: uniform in `scale`; grid: `num` points, ends
    included), or an explicit list of `values`."""

    low: float | None = None
    high: float | None = None
    scale: Literal["linear", "log"] = "linear"
    num: int | None = Field(None, ge=2, description="grid points over [low, high], ends included")
    values: list[float] | None = Field(None, min_length=1)


class SweepSpec(Strict):
    schema_version: Literal[1]
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    description: str = ""
    base: str = Field(min_length=1, description="base scenario: path relative to this file")
    seed: int = 0
    sampler: Literal["random", "grid"] = "random"
    budget: int | None = Field(None, ge=1, description="samples (random); grid: at most")
    gains: dict[str, GainSpec] = Field(min_length=1)
    cost: str = Field("J", min_length=1, description="a metric, or an expression of metrics")
    constraints: list[CheckSpec] = Field(default_factory=list)


@dataclass(frozen=True)
class Sweep:
    """A validated sweep with its base scenario loaded and its budget settled."""

    spec: SweepSpec
    file: Path
    base_file: Path
    base_raw: dict[str, Any]  # the base scenario as data (workers resolve it themselves)
    base: Loaded
    budget: int  # samples 0 .. budget-1
    grid_size: int | None  # full product size (grid sampler)
    base_digest: str  # sha256 of the resolved base scenario
    integer_gains: frozenset[str] = frozenset()  # gains the controller declares as int

    @property
    def gain_names(self) -> tuple[str, ...]:
        return tuple(self.spec.gains)

    @property
    def controller(self) -> str:
        return self.base.spec.controller.type

    def gains(self, k: int) -> dict[str, float]:
        """The gains of sample k (see `sample_gains`); a gain the controller declares as an
        integer (e.g. a number of hidden units) is rounded to the nearest one."""
        g = sample_gains(self.spec, k)
        for name in self.integer_gains:
            g[name] = round(g[name])
        return g

    def identity(self) -> dict[str, Any]:
        """What must not change between a sweep and its resume: the spec without its budget
        (a resume may extend it), its description and the base's location, plus the base
        scenario's content."""
        d = self.spec.model_dump(mode="json")
        for key in ("budget", "base", "description"):
            d.pop(key)
        d["base_digest"] = self.base_digest
        return d

    def resolved(self) -> dict[str, Any]:
        """The spec as run: base as an absolute path, the effective budget."""
        d = self.spec.model_dump(mode="json", exclude_none=True)
        d["base"] = str(self.base_file.resolve())
        d["budget"] = self.budget
        for g in d["gains"].values():
            if "values" in g:
                g.pop("scale")  # a list of values has no scale (and may not name one)
        return d


# ---------------------------------------------------------------- sampling
def grid_axis(g: GainSpec) -> list[float]:
    """The grid points of one gain: its values, or `num` points over [low, high]."""
    if g.values is not None:
        return [float(v) for v in g.values]
    assert g.low is not None and g.high is not None and g.num is not None
    pts = (
        np.geomspace(g.low, g.high, g.num)
        if g.scale == "log"
        else np.linspace(g.low, g.high, g.num)
    )
    return [float(v) for v in pts]


def grid_size(spec: SweepSpec) -> int:
    return math.prod(len(grid_axis(g)) for g in spec.gains.values())


def sample_gains(spec: SweepSpec, k: int) -> dict[str, float]:
    """Gains of sample k.

    random: one draw per gain, in the file's order, from `mjsync.rng.stream(seed, "sweep", k)`:
    uniform in [low, high) (linear), log-uniform (log), or a uniform choice among `values`.
    grid: the k-th point of the product of the axes in the file's order, the last gain
    varying fastest."""
    if spec.sampler == "grid":
        axes = [grid_axis(g) for g in spec.gains.values()]
        idx = []
        rest = k
        for ax in reversed(axes):
            rest, i = divmod(rest, len(ax))
            idx.append(i)
        if rest:
            raise IndexError(f"grid sample {k} out of range ({grid_size(spec)} points)")
        return {n: ax[i] for n, ax, i in zip(spec.gains, axes, reversed(idx), strict=True)}
    rng = stream(spec.seed, "sweep", k)
    out: dict[str, float] = {}
    for n, g in spec.gains.items():
        if g.values is not None:
            out[n] = float(g.values[int(rng.integers(len(g.values)))])
            continue
        assert g.low is not None and g.high is not None
        u = float(rng.random())
        if g.scale == "log":
            lo, hi = math.log(g.low), math.log(g.high)
            out[n] = float(min(math.exp(lo + u * (hi - lo)), g.high))
        else:
            out[n] = float(g.low + u * (g.high - g.low))
    return out


# ---------------------------------------------------------------- loading
def _resolve_base(file: Path, base: str) -> Path:
    p = Path(base)
    candidate = Path(os.path.normpath(p if p.is_absolute() else file.parent / p))
    if candidate.is_file():
        return candidate
    packaged = resolve_scenario(base)
    if packaged.is_file():
        return packaged
    raise ScenarioError(
        file,
        "base",
        f"no scenario '{base}' (looked for {candidate} and a packaged scenario of that name)",
    )


def digest(loaded: Loaded) -> str:
    """sha256 of the resolved base scenario, keys at their defaults left out (so that a key the
    schema gains later, with a default, leaves the digests of sweep folders as they were)."""
    data = json.dumps(loaded.spec.model_dump(mode="json", exclude_defaults=True), sort_keys=True)
    return hashlib.sha256(data.encode()).hexdigest()


def _check_gains(file: Path, spec: SweepSpec, base: Loaded) -> None:
    ctl = base.spec.controller
    model = get_law(ctl.type).GainsModel
    known = list(model.model_fields)
    for name, g in spec.gains.items():
        where = f"gains.{name}"
        if name not in known:
            raise ScenarioError(
                file,
                where,
                f"unknown gain of controller '{ctl.type}' ({did_you_mean(name, known)}gains: "
                f"{', '.join(known)})",
            )
        ranged = [k for k in ("low", "high", "num") if getattr(g, k) is not None]
        if "scale" in g.model_fields_set:
            ranged.append("scale")
        if g.values is not None:
            if ranged:
                raise ScenarioError(
                    file, where, f"give values or a range, not both (also has {ranged[0]})"
                )
            candidates = [(f"{where}.values[{i}]", v) for i, v in enumerate(g.values)]
        else:
            for key in ("low", "high"):
                if getattr(g, key) is None:
                    raise ScenarioError(file, f"{where}.{key}", "required key missing")
            assert g.low is not None and g.high is not None
            if spec.sampler == "grid" and g.num is None:
                raise ScenarioError(
                    file, where, "sampler grid needs num (points over [low, high]) or values"
                )
            if spec.sampler == "random" and g.num is not None:
                raise ScenarioError(file, f"{where}.num", "num is for sampler grid only")
            if not g.low < g.high:
                raise ScenarioError(
                    file, where, f"needs low < high, got low {g.low:g}, high {g.high:g}"
                )
            if g.scale == "log" and g.low <= 0:
                raise ScenarioError(file, f"{where}.low", f"scale log needs low > 0, got {g.low:g}")
            candidates = [(f"{where}.low", g.low), (f"{where}.high", g.high)]
        integer = model.model_fields[name].annotation is int
        for path, v in candidates:
            if not math.isfinite(v):
                raise ScenarioError(file, path, f"must be finite, got {v}")
            try:
                # an integer gain gets the sampled value rounded (Sweep.gains)
                model.model_validate({**ctl.gains, name: round(v) if integer else v})
            except ValidationError as err:
                mine = [e for e in err.errors() if e["loc"][:1] == (name,)]
                if mine:
                    raise ScenarioError(
                        file, path, f"{mine[0]['msg']} (gain {name} of '{ctl.type}'), got {v:g}"
                    ) from None


def _check_metrics(file: Path, spec: SweepSpec, base: Loaded) -> None:
    """The cost and constraints name metrics a sample reports (a vehicle's too, except
    contacts: a sample is not replayed through collision detection; the base scenario's
    named instances, a user's metrics among them)."""
    plant, inst = base.plant, base.instances
    names = [n for n in metric_names(plant, base.spec.controller.type) if n != "contacts"]
    names += [n for n in inst if n not in names]

    def vector(n: str) -> bool:
        return is_vector(inst[n].base if n in inst else n)

    m = plant.m
    scalar = [n for n in names if not vector(n)]
    if not cost.is_metric(spec.cost):
        try:
            cost.check(spec.cost, scalar)
        except (ExprError, ValueError) as e:
            raise ScenarioError(file, "cost", f"{e} (metrics: {', '.join(scalar)})") from None
    elif spec.cost not in names:
        raise ScenarioError(file, "cost", unknown("metric", spec.cost, names, "metrics"))
    elif vector(spec.cost):
        raise ScenarioError(
            file, "cost", f"{spec.cost} is one number per coordinate; the cost must be a number"
        )
    for k, c in enumerate(spec.constraints):
        if c.metric not in names:
            raise ScenarioError(
                file, f"constraints[{k}].metric", unknown("metric", c.metric, names, "metrics")
            )
        if c.max is None and c.min is None:
            raise ScenarioError(file, f"constraints[{k}]", "a constraint needs max, min or both")
        for key in ("max", "min"):
            b = getattr(c, key)
            vec = vector(c.metric)
            if isinstance(b, list) and (not vec or len(b) != m):
                want = f"a list of {m} bounds" if vec else "one number"
                raise ScenarioError(file, f"constraints[{k}].{key}", f"{c.metric} takes {want}")
            for v in b if isinstance(b, list) else [b]:
                if v is not None and not math.isfinite(v):
                    raise ScenarioError(file, f"constraints[{k}].{key}", "bound must be finite")


def parse_sweep(raw: Any, file: Path) -> SweepSpec:
    if not isinstance(raw, dict):
        raise ScenarioError(file, "", "a sweep file must be a YAML mapping")
    try:
        return SweepSpec.model_validate(raw)
    except ValidationError as err:
        raise first_error(file, err) from None


def load_sweep(path: str | Path, budget: int | None = None) -> Sweep:
    """Read and validate a sweep file (a path, or a packaged sweep's name such as `ch2_rise`)
    and its base scenario. `budget` overrides the file's (samples 0 .. budget-1; a grid is
    capped at its size)."""
    file = resolve_sweep(path)
    try:
        return _load_sweep(file, budget)
    except ScenarioError as err:  # the base's errors have their lines already
        raise locate(err, follow_extends=False) from None


def _load_sweep(file: Path, budget: int | None) -> Sweep:
    spec = parse_sweep(read_yaml(file), file)
    base_file = _resolve_base(file, spec.base)
    base = load(base_file)
    # The workers get the base as data (a Ray node elsewhere need not see the file): the
    # validated spec as the user set it, which parses back to the same spec.
    base_raw = base.spec.model_dump(mode="json", exclude_unset=True, by_alias=True)
    _check_gains(file, spec, base)
    _check_metrics(file, spec, base)
    size = None
    if spec.sampler == "grid":
        size = grid_size(spec)
        n = min(budget or spec.budget or size, size)
    else:
        n = budget or spec.budget or 0
        if n < 1:
            raise ScenarioError(file, "budget", "sampler random needs a budget (or --budget N)")
    fields = get_law(base.spec.controller.type).GainsModel.model_fields
    ints = frozenset(n for n in spec.gains if fields[n].annotation is int)
    return Sweep(spec, file, base_file, base_raw, base, n, size, digest(base), ints)


def grid_points(spec: SweepSpec) -> list[dict[str, float]]:
    """Every grid point in sample order (for inspection and tests)."""
    axes = [grid_axis(g) for g in spec.gains.values()]
    return [dict(zip(spec.gains, p, strict=True)) for p in itertools.product(*axes)]
