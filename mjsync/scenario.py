"""Scenario files: a strict, versioned schema and its loader.

A scenario is YAML validated by pydantic models with `extra="forbid"` (a typo is an error, not a
silent default). After the structural check, `load` resolves names and expressions against the
plant, controller and graph, so every error names the file, the key path and the reason:

    scenarios/x.yaml: network.edges[2]: unknown follower 'f9' (followers: f1, f2, f3, f4)

The schema is documented in docs/scenario.md; `SCHEMA_VERSION` is bumped on breaking changes.
"""

from __future__ import annotations

import json
import math
import re
import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

import numpy as np
import pydantic
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from mjsync import sensing
from mjsync.channels import (
    CHANNEL_MODELS,
    CHANNELS,
    AnyChannelSpec,
    ChannelSpec,
    IdealSpec,
    get_channel,
)
from mjsync.controllers import Gains, Law, PluginError, get_law
from mjsync.controllers.base import Wiring
from mjsync.disturbances import DISTURBANCES, DisturbanceModel, DisturbanceParams
from mjsync.disturbances import Source as DisturbanceSource
from mjsync.expr import ExprError, VectorExpr
from mjsync.expr import parse as parse_expr
from mjsync.expr.affine import affine
from mjsync.expr.integrate import from_acceleration
from mjsync.graph import Graph, GraphError, generate
from mjsync.hardware import Actuation, ActuatorSpec, Sensing, SensorSpec
from mjsync.leaders import ExprTrajectory
from mjsync.lines import line_of, merged_lines
from mjsync.metric_base import METRIC_PLUGINS
from mjsync.names import closest, did_you_mean, unknown
from mjsync.paths import extended, scenarios_dir
from mjsync.plants import Plant, get_plant
from mjsync.plants.base import PlantParams
from mjsync.rng import stream

SCHEMA_VERSION = 1
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_]*$"
METRIC_NAMES = (
    "J", "max_u_norm", "max_abs_u", "final_tracking_error", "diverged_at",
    "effort_rms", "effort_tv", "chattering",
)  # fmt: skip
# metrics of plants with position and angle coordinates (`Plant.position_coords`, ...)
FORMATION_METRICS = (
    "formation_error_pos", "formation_error_yaw", "min_separation", "contacts",
    "max_force_norm", "max_moment", "max_moment_norm",
)  # fmt: skip
VECTOR_METRICS = ("max_abs_u",)  # one value per coordinate
# computed only when `metrics:` names them (as themselves or as an instance's metric)
ON_REQUEST_METRICS = ("error_norm_rms",)
# metrics of which a scenario may declare named instances (own window, own followers)
INSTANCE_METRICS = METRIC_NAMES + ON_REQUEST_METRICS


CONTAINMENT_METRICS = ("hull_distance", "equilibrium_distance")  # of a containment law
BUILTIN_METRICS = frozenset(
    METRIC_NAMES + FORMATION_METRICS + ON_REQUEST_METRICS + CONTAINMENT_METRICS
)


def is_vector(base: str) -> bool:
    """Whether the metric `base` (a built-in's name, or a user's) is one value per
    coordinate (a built-in's name never asks the installed entry points)."""
    if base in BUILTIN_METRICS:
        return base in VECTOR_METRICS
    return METRIC_PLUGINS.is_plugin(base) and bool(METRIC_PLUGINS.get(base).vector)


def metric_names(plant: Plant, controller: str | None = None) -> tuple[str, ...]:
    """The metrics a run of this plant (and controller type) reports."""
    vehicle = bool(plant.position_coords) and bool(plant.angle_coords)
    try:
        contained = controller is not None and get_law(controller).containment
    except PluginError:
        contained = False
    return (
        METRIC_NAMES
        + (FORMATION_METRICS if vehicle else ())
        + (CONTAINMENT_METRICS if contained else ())
    )


MAX_FILE_BYTES = 4 * 2**20  # a scenario or sweep file
MAX_SHOWN = 300  # characters of a key path or reason an error shows


def cut(text: str, most: int = MAX_SHOWN) -> str:
    """`text`, or its start and how much was left out when it is longer than `most`."""
    if len(text) <= most:
        return text
    return f"{text[:most]}... ({len(text) - most} more characters)"


class ScenarioError(Exception):
    """Bad input: `str(err)` is one line `file:line: key.path: reason` (the line where the key,
    or its nearest written ancestor, is; long values cut)."""

    def __init__(self, file: str | Path, path: str, reason: str, line: int | None = None) -> None:
        self._given = (path, reason)
        path, reason = cut(path), cut(" ".join(str(reason).split("\n")))
        self.file, self.path, self.reason, self.line = str(file), path, reason, line
        where = f"{self.file}:{line}" if line is not None else self.file
        super().__init__(f"{where}: {path}: {reason}" if path else f"{where}: {reason}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (ScenarioError, (self.file, *self._given, self.line))


def locate(err: ScenarioError, follow_extends: bool = True) -> ScenarioError:
    """`err` with the file and line where its key path is written (as is if it has a line, or
    the key is not written anywhere)."""
    if err.line is not None or not err.path:
        return err
    lines = merged_lines(
        Path(err.file), read_text, _StrictLoader, REPLACED_WHOLE, follow_extends=follow_extends
    )
    found = line_of(err.path, lines)
    if found is None:
        return err
    return ScenarioError(found[0], *err._given, found[1])


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


Expr = str | float | int


V = TypeVar("V")
MAX_STEPS = 100_000_000  # physics steps of one run (27.8 h at 1 ms): its tables fit in memory


class TimeSpec(Strict):
    duration: float = Field(gt=0, allow_inf_nan=False, description="s")
    dt: float = Field(0.001, gt=0, le=0.1, description="physics step, s")
    control_every: int = Field(
        1, ge=1, le=1_000_000, description="physics steps per control step (ZOH)"
    )
    integrator: Literal["Euler", "implicitfast", "implicit", "RK4"] = "Euler"


class PlantSpec(Strict):
    kind: str
    contacts: bool = Field(False, description="the plant's hull geoms of different agents collide")

    @field_validator("kind")
    @classmethod
    def _known(cls, v: str) -> str:
        try:
            get_plant(v)
        except PluginError as e:
            raise ValueError(str(e)) from None
        return v


class AgentSpec(Strict):
    name: str = Field(pattern=NAME_PATTERN)
    params: dict[str, Any] = Field(default_factory=dict)
    q0: list[float] | None = None
    qd0: list[float] | None = None
    offset: list[float] | None = Field(
        None, description="q_diL of (2-38): the agent's place relative to the leader"
    )


class FormationSpec(Strict):
    """Formation offsets of generated agents, in the plant's position coordinates."""

    kind: Literal["grid", "circle"]
    columns: int | None = Field(None, ge=1, description="grid: agents per row")
    spacing: float | None = Field(None, gt=0, allow_inf_nan=False, description="grid: m apart")
    behind: float = Field(0.0, allow_inf_nan=False, description="grid: m from the leader back")
    radius: float | None = Field(None, gt=0, allow_inf_nan=False, description="circle: m")


class AgentsGenerator(Strict):
    """`count` followers named <prefix>1 .. <prefix>count, parameters spread at random."""

    count: int = Field(ge=1, le=100_000)
    prefix: str = Field("f", pattern=NAME_PATTERN)
    params: dict[str, float] = Field(default_factory=dict)
    spread: dict[str, float] = Field(
        default_factory=dict,
        description="relative spread s: the parameter is drawn uniformly in p (1 +- s)",
    )
    q0: list[float] | Literal["slot"] | None = Field(
        None, description="every agent's q(0), or \"slot\": the leader's q(0) plus the offset"
    )
    qd0: list[float] | None = None
    offsets: FormationSpec | None = None
    scatter: list[float] | None = Field(
        None, description="q(0) drawn uniformly in q0 +- scatter per coordinate"
    )


class TrajectorySpec(Strict):
    """q_L(t) as expressions, or from its start and an acceleration (integrated exactly)."""

    expr: list[Expr] | None = Field(None, min_length=1, description="q_L(t) per coordinate")
    acceleration: list[Expr] | None = Field(None, min_length=1, description="q_L''(t)")
    q0: list[float] | None = Field(None, description="q_L(0) with `acceleration` (zeros)")
    qd0: list[float] | None = Field(None, description="q_L'(0) with `acceleration` (zeros)")


class LeaderSpec(Strict):
    name: str = Field(pattern=NAME_PATTERN)
    trajectory: TrajectorySpec


class WeightsSpec(Strict):
    a: float = Field(1.0, gt=0, allow_inf_nan=False, description="a_ij of unweighted edges")


class GeneratorSpec(Strict):
    """Edges from a named graph generator (mjsync.graph.generate), seeded by the scenario."""

    kind: Literal["ring", "grid", "random_geometric", "erdos_renyi"]
    neighbours: int = Field(1, ge=1, description="ring: i ~ i +- 1..neighbours")
    chords: int = Field(0, ge=0, description="ring: random chords added")
    rows: int | None = Field(None, ge=1, description="grid: rows (count must divide)")
    radius: float | None = Field(None, gt=0, description="random_geometric: edge distance")
    p: float | None = Field(None, gt=0, le=1, description="erdos_renyi: edge probability")


class NetworkSpec(Strict):
    edges: list[tuple[str, str] | tuple[str, str, float]] = Field(default_factory=list)
    generator: GeneratorSpec | None = None
    directed: bool = Field(False, description="if true, [j, i] means i hears j only")
    pins: dict[str, dict[str, float]] = Field(default_factory=dict, description="{i: {l: b_il}}")
    weights: WeightsSpec = Field(default_factory=WeightsSpec)


class DisturbanceSpec(Strict):
    type: str = Field(
        "expr", description="expr, or a disturbance model: an entry point or package.module:Class"
    )
    expr: list[Expr] | None = Field(
        None, min_length=1, description="d_i(t), enters M q'' + ... + d = u"
    )
    params: dict[str, Any] | None = Field(None, description="a disturbance model's parameters")
    frame: Literal["generalized", "body"] = Field(
        "generalized",
        description="body: a body-frame wrench of a vehicle, affine in its body velocities, "
        "rand() allowed",
    )


class LocalizationSpec(Strict):
    error: list[Expr] = Field(
        min_length=1,
        description="Delta x_i(t): the agent believes, uses and broadcasts x_i + Delta x_i (and "
        "x_i' + Delta x_i')",
    )


class SensingSpec(Strict):
    rate_hz: float = Field(gt=0, allow_inf_nan=False, description="sensor ticks per second")
    probability: float = Field(ge=0, le=1, description="of sensing one neighbour at a tick")


class LinkSpec(Strict):
    """The channel model of one directed link sender -> receiver (a follower or a leader)."""

    sender: str = Field(alias="from")
    receiver: str = Field(alias="to")
    channel: AnyChannelSpec


class CommsSpec(Strict):
    default: AnyChannelSpec = Field(default_factory=IdealSpec)
    links: list[LinkSpec] = Field(default_factory=list)


class ControllerSpec(Strict):
    type: str
    gains: dict[str, Any] = Field(default_factory=dict)
    per_agent: dict[str, dict[str, Any]] = Field(default_factory=dict)


class WindowSpec(Strict):
    window: tuple[float, float] | None = None
    metric: str | None = Field(None, description="the metric an instance computes (its key)")
    agents: list[str] | None = Field(None, description="the followers it is over (all)")


@dataclass(frozen=True)
class MetricInstance:
    """A named instance of a metric: `base` over the followers `agents` (indices; None: all)."""

    base: str
    agents: tuple[int, ...] | None


class CheckSpec(Strict):
    metric: str
    max: float | list[float] | None = None
    min: float | list[float] | None = None
    relative_to: str | None = Field(
        None, description="another metric: the bounds are on metric / relative_to (e.g. the "
        "cost after a fault over the cost before it)"
    )  # fmt: skip


class RecordSpec(Strict):
    rate_hz: float = Field(50.0, gt=0, description="pose frames per second in the recording")
    every: int = Field(
        1, ge=1, description="trajectory.npz and the recording's series keep every k-th step"
    )
    series_rate_hz: float | None = Field(
        None, gt=0, allow_inf_nan=False, description="samples per second of the recording's series"
    )

    def series_every(self, dt_control: float) -> int:
        """The recording's series keep every k-th control step: `every`, or fewer steps for
        `series_rate_hz` (never more than one per control step)."""
        if self.series_rate_hz is None:
            return self.every
        return max(self.every, round(1.0 / (self.series_rate_hz * dt_control)))


class DivergenceSpec(Strict):
    max_abs_state: float = Field(1e4, gt=0, description="bound on |qpos|, |qvel| of any agent")


class Scenario(Strict):
    schema_version: Literal[1]
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    description: str = ""
    seed: int = Field(0, ge=0, description="the scenario's random seed")
    time: TimeSpec
    plant: PlantSpec
    agents: Annotated[list[AgentSpec], Field(min_length=1)] | AgentsGenerator
    leaders: list[LeaderSpec] = Field(min_length=1)
    network: NetworkSpec
    disturbance: dict[str, DisturbanceSpec] = Field(default_factory=dict)
    localization: dict[str, LocalizationSpec] = Field(default_factory=dict)
    actuators: dict[str, ActuatorSpec] = Field(
        default_factory=dict, description='per follower ("*": every other): ideal or a motor'
    )
    sensors: dict[str, SensorSpec] = Field(
        default_factory=dict, description='per follower ("*": every other): noise, quantization'
    )
    sensing: SensingSpec | None = None
    comms: CommsSpec = Field(default_factory=CommsSpec)
    controller: ControllerSpec
    metrics: dict[str, WindowSpec] = Field(
        default_factory=dict, description="windows [t1, t2] (s); defaults: default_windows"
    )
    checks: list[CheckSpec] = Field(default_factory=list)
    record: RecordSpec = Field(default_factory=RecordSpec)
    divergence: DivergenceSpec = Field(default_factory=DivergenceSpec)


def json_schema() -> str:
    """The schema of a scenario file as JSON Schema (2020-12), sorted, as text, for editors.
    It knows `extends`; as a file that extends another inherits keys, only the top-level
    required keys are stated, and only for a file without `extends` (`mjsync validate` checks
    the merged file). It covers the built-in channel models; a user's model is checked by its
    own spec when a file loads."""
    schema = Scenario.model_json_schema()
    for d in schema.get("$defs", {}).values():
        d.pop("required", None)
    schema["properties"]["extends"] = {
        "description": "a parent scenario (a path relative to this file, or a packaged "
        "scenario's name) merged under this one",
        "type": "string",
    }
    schema["if"] = {"not": {"required": ["extends"]}}
    schema["then"] = {"required": schema.pop("required")}
    schema["$comment"] = (
        f"mjsync scenario schema_version {SCHEMA_VERSION}: generated by `mjsync schema` "
        f"(pydantic {pydantic.VERSION})"
    )
    return json.dumps(schema, indent=2, sort_keys=True) + "\n"


def _model_classes(cls: type) -> dict[str, type]:
    """Every subclass of `cls` defined so far, by name (the first of a name wins)."""
    out: dict[str, type] = {}
    for sub in cls.__subclasses__():
        out.setdefault(sub.__name__, sub)
        for name, c in _model_classes(sub).items():
            out.setdefault(name, c)
    return out


_MODEL_NAMES = frozenset(_model_classes(BaseModel))


@dataclass(frozen=True)
class Loaded:
    """A validated scenario with every name and expression resolved."""

    spec: Scenario
    file: Path
    plant: Plant
    params: dict[str, PlantParams]
    q0: dict[str, np.ndarray]
    qd0: dict[str, np.ndarray]
    leaders: dict[str, ExprTrajectory]
    disturbances: dict[str, VectorExpr | DisturbanceSource]  # by follower
    body_disturbances: dict[str, BodyForce]  # body-frame wrenches of vehicles, by follower
    graph: Graph
    offsets: dict[str, np.ndarray]  # q_diL (m,) of every follower (zeros: synchronization)
    links: dict[tuple[str, str], ChannelSpec]  # (sender, receiver) -> its channel model
    gains: dict[str, Gains]
    windows: dict[str, tuple[float, float]]
    # each follower's error of its estimate of its own coordinates, Delta x_i(t) (Chapter 5)
    localization: dict[str, ExprTrajectory] = field(default_factory=dict)
    instances: dict[str, MetricInstance] = field(default_factory=dict)  # by their names
    # each follower's actuators and sensors (mjsync.hardware): ideal where the scenario is silent
    actuation: Actuation | None = None
    sensors: Sensing | None = None

    @property
    def followers(self) -> tuple[str, ...]:
        return self.graph.followers

    def effort_bound(self) -> np.ndarray | None:
        """(m,) the bound on |u| of the scenario's `max_abs_u` check, or None without one."""
        for c in self.spec.checks:
            if c.metric == "max_abs_u" and c.max is not None and c.relative_to is None:
                return np.broadcast_to(np.asarray(c.max, float), (self.plant.m,)).copy()
        return None

    def law(self) -> Law:
        """The scenario's control law, configured with its network's wiring."""
        return get_law(self.spec.controller.type)(self.plant.m, wiring(self.spec, self.graph))


def wiring(spec: Scenario, graph: Graph) -> Wiring:
    """What the scenario's law is configured with besides its gains (`Wiring`)."""
    ts, sn = spec.time, spec.sensing
    dt_c = ts.dt * ts.control_every
    period = None if sn is None else sensing.tick_steps(sn.rate_hz, dt_c) * dt_c
    return Wiring(graph.eoff, graph.senders, dt_c, period)


# ---------------------------------------------------------------- YAML with duplicate-key check
class _StrictLoader(yaml.SafeLoader):
    pass


def _mapping_no_duplicates(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict:
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node)
        if key in seen:
            m = key_node.start_mark
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key '{key}'", m)
        seen[key] = True
    return loader.construct_mapping(node)


_StrictLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_no_duplicates
)


def _packaged_names() -> list[str]:
    """The names of the packaged scenarios and sweeps (`mjsync run NAME`)."""
    root = scenarios_dir()
    return sorted(p.stem for d in (root, root / "sweeps") for p in d.glob("*.yaml"))


def read_text(path: Path) -> str:
    """A scenario or sweep file's text: refused when unreadable, huge or not UTF-8."""
    try:
        with path.open("rb") as f:  # at most one byte past the cap (a device may be endless)
            data = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        reason = f"cannot read file: {e.strerror or e}"
        if isinstance(e, FileNotFoundError) and len(path.parts) == 1:
            hint = did_you_mean(path.name.removesuffix(".yaml"), _packaged_names()).rstrip()
            reason += (
                f" (nor a packaged scenario or sweep of that name{'; ' if hint else ''}{hint})"
            )
        raise ScenarioError(path, "", reason) from None
    if len(data) > MAX_FILE_BYTES:
        raise ScenarioError(path, "", f"larger than {MAX_FILE_BYTES // 2**20} MiB: not a scenario")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise ScenarioError(
            path, "", f"not UTF-8 text: byte 0x{e.object[e.start]:02x} at offset {e.start}", line
        ) from None


def read_yaml(path: Path) -> Any:
    text = read_text(path)
    try:
        return yaml.load(text, Loader=_StrictLoader)
    except RecursionError:  # the parser recurses once per level of nesting
        raise ScenarioError(path, "", "invalid YAML: nested too deeply") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        problem = getattr(e, "problem", None) or str(e)
        where = f" (column {mark.column + 1})" if mark else ""
        raise ScenarioError(
            path, "", f"invalid YAML{where}: {problem}", mark.line + 1 if mark else None
        ) from None


def key_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


# a union's member as pydantic names it in an error's location (not a key of the file)
_TYPE_MISMATCH = ("list_type", "dict_type", "model_type", "model_attributes_type", "float_type")


def _branch(part: object) -> bool:
    return isinstance(part, str) and (
        part.startswith(("tuple[", "function-", "list[", "dict[", "constrained-", "literal["))
        or part in _MODEL_NAMES
    )


# fields holding a union discriminated by `model` (the channel models): pydantic puts the
# member's tag into the error's location after them
_TAGGED_UNIONS = frozenset({"default", "channel"})


def _untagged(loc: tuple[Any, ...]) -> tuple[Any, ...]:
    """loc without the tags pydantic inserts after a discriminated union's field."""
    return tuple(
        p for k, p in enumerate(loc)
        if not (k > 0 and loc[k - 1] in _TAGGED_UNIONS and p in CHANNELS)
    )  # fmt: skip


def members(tp: Any) -> list[Any]:
    """The types a field's annotation may hold: unions and Annotated opened."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return members(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return [m for a in typing.get_args(tp) for m in members(a)]
    return [tp]


def _fields_at(model: type, loc: tuple[Any, ...], classes: dict[str, type]) -> list[str]:
    """The keys a mapping at `loc` (a validation error's location) may hold, best effort;
    `classes` the models by name (a union's branch in the location names its model)."""
    current: list[Any] = [model]
    for part in loc:
        if _branch(part):  # a union member's label: what follows is inside that member
            current = [classes[part]] if part in classes else current
            continue
        tagged = [
            tp for tp in current
            if isinstance(tp, type) and issubclass(tp, BaseModel)
            and "model" in tp.model_fields and tp.model_fields["model"].default == part
        ]  # fmt: skip
        if tagged:  # a discriminated union's tag (a channel model's name)
            current = tagged
            continue
        nxt: list[Any] = []
        for tp in current:
            origin = typing.get_origin(tp)
            if isinstance(tp, type) and issubclass(tp, BaseModel):
                f = tp.model_fields.get(part) if isinstance(part, str) else None
                if f is None and isinstance(part, str):  # an alias
                    f = next((v for v in tp.model_fields.values() if v.alias == part), None)
                if f is not None:
                    nxt += members(f.annotation)
                elif isinstance(part, str) and part in classes:  # a union's branch
                    nxt.append(classes[part])
            elif origin in (list, tuple) and isinstance(part, int):
                nxt += [m for a in typing.get_args(tp)[:1] for m in members(a)]
            elif origin is dict and isinstance(part, str):
                nxt += [m for a in typing.get_args(tp)[1:] for m in members(a)]
        current = nxt
    names: list[str] = []
    for tp in current:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            names += [f.alias or n for n, f in tp.model_fields.items()]
    return names


def _suggestion(title: str, loc: tuple[Any, ...]) -> str | None:
    """The known key closest to a misspelled one at `loc`, if one is close."""
    classes = _model_classes(BaseModel)
    model = classes.get(title)
    if model is None or not loc or not isinstance(loc[-1], str):
        return None
    return closest(loc[-1], _fields_at(model, loc[:-1], classes))


def _did_you_mean(title: str, loc: tuple[Any, ...]) -> str:
    """' (did you mean 'x'?)' for a misspelled key, when a known key is close."""
    hint = _suggestion(title, loc)
    return f" (did you mean '{hint}'?)" if hint else ""


def _keys(loc: tuple[Any, ...]) -> tuple[Any, ...]:
    return tuple(p for p in loc if not _branch(p))


def first_error(file: Path, err: ValidationError, prefix: str = "") -> ScenarioError:
    """The error to report: the first, preferring (in a union: `agents` is a list or a
    generator) a member whose type the input has over 'should be a valid list'."""
    errors = err.errors()
    fitting = [e for e in errors if e["type"] not in _TYPE_MISMATCH]
    # no member fits: the deepest error is the one inside the member the input was meant for
    e = fitting[0] if fitting else max(errors, key=lambda x: len(_keys(x["loc"])))
    missing = {x["loc"] for x in fitting if x["type"] == "missing"}
    same_fault = 0  # 'alhpa' unknown and 'alpha' missing: one misspelling, reported as such
    for x in fitting:
        if x["type"] == "extra_forbidden" and isinstance(x["loc"][-1], str):
            hint = _suggestion(err.title, x["loc"])
            if hint and (*x["loc"][:-1], hint) in missing:
                e, same_fault = x, 1
                break
    loc = _untagged(tuple(p for p in e["loc"] if not _branch(p)))
    if e["type"] in ("union_tag_invalid", "union_tag_not_found"):  # its key is at fault
        loc = (*loc, e["ctx"]["discriminator"].strip("'"))
    path = key_path(loc)
    if prefix:
        path = prefix + ("." + path if path and not path.startswith("[") else path)
    kind = e["type"]
    if kind == "extra_forbidden":
        reason = "unknown key" + _did_you_mean(err.title, e["loc"])
    elif kind in ("missing", "union_tag_not_found"):
        reason = "required key missing"
    elif kind == "union_tag_invalid":  # a channel model's name: the built-ins, the installed
        tags = [t.strip(" '") for t in e["ctx"]["expected_tags"].split(",")]
        tags += [n for n in CHANNEL_MODELS.names() if n not in tags]
        reason = unknown(loc[-1], e["ctx"]["tag"], tags).removesuffix(")")
        reason += "; or package.module:Class)"
    else:
        reason = e["msg"].removeprefix("Value error, ")
        if (
            "input" in e
            and kind not in ("value_error",)
            and not isinstance(e["input"], dict | list)
        ):
            reason += f" (got {cut(repr(e['input']), 80)})"
    more = len(fitting if fitting else errors) - 1 - same_fault
    if more:
        reason += f" (and {more} more error{'s' if more > 1 else ''})"
    return ScenarioError(file, path, reason)


def parse(raw: Any, file: Path) -> Scenario:
    if not isinstance(raw, dict):
        raise ScenarioError(file, "", "a scenario file must be a YAML mapping")
    try:
        return Scenario.model_validate(raw)
    except ValidationError as err:
        raise first_error(file, err) from None


def default_windows(duration: float) -> dict[str, tuple[float, float]]:
    """J over [2, T] (the seed's (2-37) on [2, 10]); efforts over [0.2, T] (Sec. 2.4);
    final tracking error over the last second; formation errors over the last 5 s;
    separation and contacts over the whole run; containment over the last 10 s."""
    effort = (min(0.2, duration / 50), duration)
    last5 = (max(0.0, duration - 5.0), duration)
    return {
        "J": (min(2.0, duration / 5), duration),
        "max_u_norm": effort,
        "max_abs_u": effort,
        "final_tracking_error": (max(0.0, duration - 1.0), duration),
        "diverged_at": (0.0, duration),
        "effort_rms": effort,
        "effort_tv": effort,
        "chattering": effort,
        "error_norm_rms": (min(2.0, duration / 5), duration),
        "formation_error_pos": last5,
        "formation_error_yaw": last5,
        "min_separation": (0.0, duration),
        "contacts": (0.0, duration),
        "max_force_norm": effort,
        "max_moment": effort,
        "max_moment_norm": effort,
        "hull_distance": (max(0.0, duration - 10.0), duration),
        "equilibrium_distance": (max(0.0, duration - 10.0), duration),
    }


def _vector(file: Path, path: str, texts: list[Expr], m: int) -> VectorExpr:
    if len(texts) != m:
        raise ScenarioError(
            file, path, f"needs {m} expressions (one per coordinate), got {len(texts)}"
        )
    try:
        return VectorExpr.from_strings(texts)
    except ExprError as e:
        raise ScenarioError(file, path, str(e)) from None


@dataclass(frozen=True)
class BodyForce:
    """A body-frame wrench c_0 + sum_k c_k nu_k per entry: `texts` as written, `c0` (n,) and
    `coefs` (n, len(velocities)) sympy expressions of t and rand (`mjsync.expr.affine`)."""

    texts: tuple[str, ...]
    c0: tuple[Any, ...]
    coefs: tuple[tuple[Any, ...], ...]


def _disturbance_model(
    file: Path, path: str, d: DisturbanceSpec
) -> tuple[type[DisturbanceModel], DisturbanceParams] | None:
    """A user's disturbance model and its validated parameters; None for `expr`."""
    if d.type == "expr":
        if d.expr is None:
            raise ScenarioError(file, f"{path}.expr", "required key missing")
        if d.params is not None:
            raise ScenarioError(file, f"{path}.params", "belongs to a disturbance model, not expr")
        return None
    try:
        cls = DISTURBANCES.get(d.type)
    except PluginError as e:
        raise ScenarioError(file, f"{path}.type", str(e)) from None
    if d.expr is not None:
        raise ScenarioError(file, f"{path}.expr", f"belongs to expr, not to {d.type!r}")
    if d.frame != "generalized":
        raise ScenarioError(file, f"{path}.frame", "a disturbance model is generalized")
    try:
        return cls, cls.Params.model_validate(d.params or {})
    except ValidationError as e:
        raise first_error(file, e, f"{path}.params") from None


def _body_force(file: Path, path: str, d: DisturbanceSpec, plant: Plant) -> BodyForce:
    assert d.expr is not None
    names = plant.body_velocities
    if not names:
        raise ScenarioError(file, f"{path}.frame", f"the {plant.kind} plant has no body frame")
    if len(d.expr) != plant.m:
        raise ScenarioError(file, f"{path}.expr", f"needs {plant.m} expressions (a wrench)")
    c0, coefs = [], []
    for k, item in enumerate(d.expr):
        try:
            e = parse_expr(item, variables=names, random=True) if isinstance(item, str) else None
            if e is None:
                e = VectorExpr.from_strings([item]).exprs[0]
            a, cs = affine(e, names)
        except ExprError as exc:
            raise ScenarioError(file, f"{path}.expr", str(exc.with_index(k))) from None
        c0.append(a)
        coefs.append(tuple(cs))
    return BodyForce(tuple(str(x) for x in d.expr), tuple(c0), tuple(coefs))


def _trajectory(file: Path, path: str, tr: TrajectorySpec, m: int) -> ExprTrajectory:
    """A leader's trajectory: its expressions, or its start and acceleration integrated."""
    if (tr.expr is None) == (tr.acceleration is None):
        raise ScenarioError(file, path, "give either expr or acceleration (with q0, qd0)")
    if tr.expr is not None:
        for key in ("q0", "qd0"):
            if getattr(tr, key) is not None:
                raise ScenarioError(file, f"{path}.{key}", "only with acceleration")
        return ExprTrajectory(_vector(file, f"{path}.expr", tr.expr, m))
    acc = _vector(file, f"{path}.acceleration", tr.acceleration, m)
    starts = []
    for key in ("q0", "qd0"):
        val = getattr(tr, key)
        if val is not None and (len(val) != m or not all(math.isfinite(v) for v in val)):
            raise ScenarioError(file, f"{path}.{key}", f"needs {m} finite values")
        starts.append(val if val is not None else [0.0] * m)
    exprs = []
    for i, (a, q0, qd0) in enumerate(zip(acc.exprs, *starts, strict=True)):
        try:
            exprs.append(from_acceleration(a, q0, qd0))
        except ExprError as e:
            raise ScenarioError(file, f"{path}.acceleration", str(e.with_index(i))) from None
    return ExprTrajectory(VectorExpr(exprs))


def resolve(spec: Scenario, file: Path) -> Loaded:
    """Cross-reference names, parse expressions and check the graph (see module docstring)."""
    plant = get_plant(spec.plant.kind)
    m = plant.m

    def fail(path: str, reason: str) -> ScenarioError:
        return ScenarioError(file, path, reason)

    steps = spec.time.duration / spec.time.dt
    if spec.time.dt * spec.time.control_every > spec.time.duration:
        raise fail(
            "time.control_every",
            f"a control period of {spec.time.dt * spec.time.control_every:g} s is longer than "
            f"the run ({spec.time.duration:g} s)",
        )
    if steps > MAX_STEPS:
        raise fail(
            "time.duration",
            f"{spec.time.duration:g} s at dt {spec.time.dt:g} s is {steps:.3g} physics steps, "
            f"more than the {MAX_STEPS:,} one run holds",
        )
    if spec.time.integrator == "RK4" and not plant.rk4:
        raise fail(
            "time.integrator",
            f"the {plant.kind} plant's forces are set once per physics step and RK4's inner "
            "stages would not see them: use Euler, implicitfast or implicit",
        )
    if spec.plant.contacts and not plant.hull_geoms:
        raise fail("plant.contacts", f"the {plant.kind} plant has no hull geoms to collide")
    agents, slots = _agents(spec, plant, file)
    names = [a.name for a, _ in agents]
    known = set(names)
    if len(known) < len(names):
        seen: set[str] = set()
        for (_, where), n in zip(agents, names, strict=True):
            if n in seen:
                raise fail(f"{where}.name", f"duplicate agent name '{n}'")
            seen.add(n)
    lnames = [ldr.name for ldr in spec.leaders]
    for k, n in enumerate(lnames):
        if n in lnames[:k] or n in known:
            raise fail(f"leaders[{k}].name", f"duplicate name '{n}'")

    params, q0, qd0 = {}, {}, {}
    for a, where in agents:
        try:
            params[a.name] = plant.parse_params(a.params)
        except ValidationError as err:
            raise first_error(file, err, prefix=f"{where}.params") from None
        try:
            # realizability (e.g. positive inertias), and MuJoCo's own rules (mjMINVAL)
            plant.spec(params[a.name]).compile()
        except ValueError as e:
            raise fail(f"{where}.params", str(e).removeprefix("Error: ").split("\n")[0]) from None
        except ArithmeticError:  # e.g. a square of 1e308
            raise fail(f"{where}.params", "values out of range: no body has them") from None
        for key, val in (("q0", a.q0), ("qd0", a.qd0), ("offset", a.offset)):
            if val is not None and len(val) != m:
                raise fail(f"{where}.{key}", f"needs {m} values ({', '.join(plant.coords)})")
            if val is not None and not all(math.isfinite(v) for v in val):
                raise fail(f"{where}.{key}", "values must be finite")
            bound = spec.divergence.max_abs_state
            if key != "offset" and val is not None and max(map(abs, val), default=0) > bound:
                raise fail(
                    f"{where}.{key}",
                    f"beyond divergence.max_abs_state = {bound:g}: the run would stop as "
                    "diverged at t = 0",
                )
        q0[a.name] = np.array(a.q0 if a.q0 is not None else np.zeros(m), dtype=float)
        qd0[a.name] = np.array(a.qd0 if a.qd0 is not None else np.zeros(m), dtype=float)
    offsets = {
        a.name: np.array(a.offset if a.offset is not None else np.zeros(m), dtype=float)
        for a, _ in agents
    }

    leaders = {
        ldr.name: _trajectory(file, f"leaders[{k}].trajectory", ldr.trajectory, m)
        for k, ldr in enumerate(spec.leaders)
    }
    if slots:  # generated agents starting at their slot: q_L(0) + q_diL + scatter
        try:
            qL0 = next(iter(leaders.values())).sample(np.zeros(1))[0][0]
        except ExprError as e:
            raise fail("agents.q0", f"slot: the leader at t = 0: {e}") from None
        for name, jitter in slots.items():
            q0[name] = qL0 + offsets[name] + jitter

    net = spec.network
    edges = []
    if net.generator is not None:
        edges = _generated_edges(spec, names, file)
    n_generated = len(edges)
    for k, e in enumerate(net.edges):
        for end in e[:2]:
            if end not in known:
                raise fail(f"network.edges[{k}]", unknown("follower", end, names, "followers"))
        w = e[2] if len(e) == 3 else net.weights.a
        if not (0 < w < math.inf):
            raise fail(f"network.edges[{k}]", f"weight must be finite and > 0, got {w}")
        edges.append((e[0], e[1], float(w)))
    for i, row in net.pins.items():
        if i not in known:
            raise fail(f"network.pins.{i}", unknown("follower", i, names, "followers"))
        for ldr, w in row.items():
            if ldr not in lnames:
                raise fail(
                    f"network.pins.{i}.{ldr}",
                    unknown("leader", ldr, lnames, "leaders"),
                )
            if not (0 < w < math.inf):
                raise fail(f"network.pins.{i}.{ldr}", f"pin weight must be finite and > 0, got {w}")
    try:
        graph = Graph.build(names, lnames, edges, net.pins, directed=net.directed)
    except GraphError as e:
        where = "network"
        if e.edge is not None:  # the generated edges come first
            k = e.edge - n_generated
            where = f"network.edges[{k}]" if k >= 0 else "network.generator"
        raise fail(where, str(e)) from None

    disturbances: dict[str, VectorExpr | DisturbanceSource] = {}
    body: dict[str, BodyForce] = {}
    models: dict[str, tuple[type[DisturbanceModel], DisturbanceParams]] = {}
    for i, d in spec.disturbance.items():
        if i != ALL and i not in known:
            raise fail(f"disturbance.{i}", unknown("follower", i, names, "followers"))
        model = _disturbance_model(file, f"disturbance.{i}", d)
        if model is not None:
            models[i] = model
        elif d.frame == "generalized":
            disturbances[i] = _vector(file, f"disturbance.{i}.expr", d.expr or [], m)
        else:
            body[i] = _body_force(file, f"disturbance.{i}", d, plant)
    for table in (disturbances, body, models):
        if ALL in table:
            every = table.pop(ALL)
            for i in names:
                if i not in disturbances and i not in body and i not in models:
                    table[i] = every  # type: ignore[assignment]
    for i, (cls, given) in models.items():  # each follower its own, from its own stream
        disturbances[i] = DisturbanceSource(cls, given, spec.seed, i)
    links = _links(spec, graph, file)
    localization = {
        i: ExprTrajectory(_vector(file, f"localization.{i}.error", loc.error, m))
        for i, loc in per_follower(spec.localization, "localization", names, fail).items()
    }
    actuators = per_follower(spec.actuators, "actuators", names, fail)
    sensors = per_follower(spec.sensors, "sensors", names, fail)
    try:
        actuation = Actuation.of([actuators.get(i) for i in names], m)
    except ValueError as e:
        raise fail("actuators", str(e)) from None
    if not actuation.ideal and not plant.motors:
        raise fail("actuators", f"the {plant.kind} plant takes ideal actuators only (its hooks "
                   "read the command as the applied force)")  # fmt: skip
    try:
        sensing = Sensing.of([sensors.get(i) for i in names], m)
    except ValueError as e:
        raise fail("sensors", str(e)) from None

    ctl = spec.controller
    try:
        cls = get_law(ctl.type)
    except PluginError as e:
        raise fail("controller.type", str(e)) from None
    _check_sensing(spec, cls, fail)
    for i in ctl.per_agent:
        if i not in known:
            raise fail(f"controller.per_agent.{i}", unknown("follower", i, names, "followers"))
    gains = {}
    for i in names:
        raw = {**ctl.gains, **ctl.per_agent.get(i, {})}
        try:
            gains[i] = cls.GainsModel.model_validate(raw)
        except ValidationError as err:
            where = f"controller.per_agent.{i}" if i in ctl.per_agent else "controller.gains"
            raise first_error(file, err, prefix=where) from None
    if any(np.any(d != 0) for d in offsets.values()) and not cls.formation:
        where = "agents.offsets" if not isinstance(spec.agents, list) else "agents"
        raise fail(where, f"the {ctl.type} controller has no formation error (offsets need rise)")
    law = cls(m, wiring(spec, graph))
    for i in names:
        try:
            law.gain_row(gains[i])
        except ValueError as e:
            where = f"controller.per_agent.{i}" if i in ctl.per_agent else "controller.gains"
            raise fail(where, str(e)) from None
    try:
        law.check_gains([gains[i] for i in names])
    except ValueError as e:
        raise fail(
            "controller.per_agent" if ctl.per_agent else "controller.gains", str(e)
        ) from None
    if cls.containment:
        try:
            graph.check_assumption_3_5()
        except GraphError as e:
            raise fail("network", str(e)) from None
    if cls.sync_to_one_leader:
        if len(lnames) != 1:
            raise fail(
                "leaders",
                f"the {ctl.type} controller synchronizes to one leader, got {len(lnames)}",
            )
        try:
            graph.check_assumption_2_5()
        except GraphError as e:
            raise fail("network", f"{e} (Assumption 2.5 of the seed)") from None

    T = spec.time.duration
    defaults = default_windows(T)
    known_metrics = metric_names(plant, ctl.type)
    windows = {k: v for k, v in defaults.items() if k in known_metrics}
    instances = _instances(spec, names, known_metrics, fail)

    # a metric's own window first: an instance of it without a window takes that one
    def base_of(name: str) -> str:  # the metric an instance computes (a metric: itself)
        return instances[name].base if name in instances else name

    for name, ws in sorted(spec.metrics.items(), key=lambda kv: kv[0] in instances):
        base = base_of(name)
        if base not in defaults:  # a user's metric: the default window of the one it names
            base = METRIC_PLUGINS.get(base).window
        windows[name] = windows.get(base, defaults[base])
        w = ws.window
        if w is not None:
            if not (0 <= w[0] < w[1] <= T + 1e-12):
                raise fail(
                    f"metrics.{name}.window", f"needs 0 <= t1 < t2 <= duration ({T}), got {list(w)}"
                )
            windows[name] = (float(w[0]), float(w[1]))
    known_metrics += tuple(n for n in instances if n not in known_metrics)
    for k, c in enumerate(spec.checks):
        if c.metric not in known_metrics:
            raise fail(
                f"checks[{k}].metric",
                unknown("metric", c.metric, known_metrics, f"known for {plant.kind}"),
            )
        if c.max is None and c.min is None:
            raise fail(f"checks[{k}]", "a check needs a bound: max, min or both")
        if c.relative_to is not None:
            if c.relative_to not in known_metrics:
                raise fail(
                    f"checks[{k}].relative_to",
                    unknown("metric", c.relative_to, known_metrics, f"known for {plant.kind}"),
                )
            if any(is_vector(base_of(n)) for n in (c.metric, c.relative_to)):
                raise fail(f"checks[{k}].relative_to", "a ratio of two metrics of one number each")
        for key in ("max", "min"):
            b = getattr(c, key)
            base = base_of(c.metric)
            vector_metric = is_vector(base)
            if isinstance(b, list) and (not vector_metric or len(b) != m):
                want = f"a list of {m} bounds" if vector_metric else "one number"
                raise fail(f"checks[{k}].{key}", f"{c.metric} takes {want}")
            if not all(
                math.isfinite(v) for v in (b if isinstance(b, list) else [b] * (b is not None))
            ):
                raise fail(f"checks[{k}].{key}", "bound must be finite")
    if spec.time.dt * spec.time.control_every > T:
        raise fail("time", "control period dt * control_every exceeds the duration")
    return Loaded(
        spec, file, plant, params, q0, qd0, leaders, disturbances, body, graph, offsets, links,
        gains, windows, localization, instances, actuation, sensing,
    )  # fmt: skip


def per_follower(table: dict[str, V], key: str, names: Sequence[str], fail: Any) -> dict[str, V]:
    """A per-follower table of the scenario (`key`) resolved: "*" gives every follower without
    an entry of its own; a name that is no follower fails (ScenarioError at key.name)."""
    known = set(names)
    for i in table:
        if i != ALL and i not in known:
            raise fail(f"{key}.{i}", unknown("follower", i, list(names), "followers"))
    out = {i: v for i, v in table.items() if i != ALL}
    if ALL in table:
        out = {i: out.get(i, table[ALL]) for i in names}
    return out


def _check_sensing(spec: Scenario, law: type, fail: Any) -> None:
    """`sensing` is given exactly for a law that senses, its period a multiple of the control
    period (its ticks fall on control steps)."""
    ts, sn = spec.time, spec.sensing
    if sn is None:
        if law.senses:
            raise fail("sensing", f"the {spec.controller.type} controller needs sensing")
        return
    if not law.senses:
        raise fail("sensing", f"the {spec.controller.type} controller does not use sensing")
    dt_c = ts.dt * ts.control_every
    every = 1.0 / (sn.rate_hz * dt_c)
    if round(every) < 1 or abs(every - round(every)) > 1e-6 * every:
        raise fail(
            "sensing.rate_hz",
            f"a sensor period of {1 / sn.rate_hz:g} s is not a multiple of the control "
            f"period {dt_c:g} s",
        )


def _instances(
    spec: Scenario, names: list[str], known: tuple[str, ...], fail: Any
) -> dict[str, MetricInstance]:
    """The named metric instances of `metrics:` (an entry with a `metric`, `agents`, or a
    metric computed only on request); every other entry only sets a known metric's window."""
    out: dict[str, MetricInstance] = {}
    index = {n: k for k, n in enumerate(names)}
    for name, ws in spec.metrics.items():
        base = ws.metric or name
        at = f"metrics.{name}.metric" if ws.metric else f"metrics.{name}"
        if ws.metric and name != base and name in known + ON_REQUEST_METRICS:
            raise fail(f"metrics.{name}", f"'{name}' is a metric's name: an instance needs its own")
        if base not in known + ON_REQUEST_METRICS and METRIC_PLUGINS.is_plugin(base):
            try:
                METRIC_PLUGINS.get(base)
            except PluginError as e:
                raise fail(at, str(e)) from None
            if not re.match(NAME_PATTERN, name):
                raise fail(f"metrics.{name}", f"a metric's key must match {NAME_PATTERN}")
            out[name] = MetricInstance(base, _instance_agents(name, ws, index, names, fail))
            continue
        if base not in known + ON_REQUEST_METRICS:
            raise fail(at, unknown("metric", base, known + ON_REQUEST_METRICS, "known"))
        if ws.metric and not re.match(NAME_PATTERN, name):
            raise fail(f"metrics.{name}", f"an instance's name must match {NAME_PATTERN}")
        if not (ws.metric or ws.agents is not None or base in ON_REQUEST_METRICS):
            continue
        if base not in INSTANCE_METRICS:
            raise fail(at, f"{base} has no instances (they are of {', '.join(INSTANCE_METRICS)})")
        out[name] = MetricInstance(base, _instance_agents(name, ws, index, names, fail))
    return out


def _instance_agents(
    name: str, ws: WindowSpec, index: dict[str, int], names: list[str], fail: Any
) -> tuple[int, ...] | None:
    """The follower indices of an instance's `agents` (None: all)."""
    if ws.agents is None:
        return None
    for k, a in enumerate(ws.agents):
        if a not in index:
            raise fail(f"metrics.{name}.agents[{k}]", unknown("follower", a, names, "followers"))
        if a in ws.agents[:k]:
            raise fail(f"metrics.{name}.agents[{k}]", f"'{a}' listed twice")
    if not ws.agents:
        raise fail(f"metrics.{name}.agents", "needs at least one follower")
    return tuple(index[a] for a in ws.agents)


ALL = "*"  # disturbance, localization key: every follower without an entry of its own


def _agents(
    spec: Scenario, plant: Plant, file: Path
) -> tuple[list[tuple[AgentSpec, str]], dict[str, np.ndarray]]:
    """The followers as (AgentSpec, key path), listed or generated (parameters drawn from the
    scenario's stream "agents": p (1 + s U(-1, 1)) for each parameter with a spread s, then
    the initial scatter U(-1, 1) s per coordinate), and for generated agents that start at
    their slot, their scatter (resolved against the leader by `resolve`)."""
    if isinstance(spec.agents, list):
        return [(a, f"agents[{k}]") for k, a in enumerate(spec.agents)], {}
    gen = spec.agents
    m = plant.m
    for key in gen.spread:
        if key not in gen.params:
            raise ScenarioError(file, f"agents.spread.{key}", "no such entry in agents.params")
        if not (0 <= gen.spread[key] < 1):
            raise ScenarioError(file, f"agents.spread.{key}", "must be in [0, 1)")
    for key in ("q0", "qd0", "scatter"):
        val = getattr(gen, key)
        if isinstance(val, list) and len(val) != m:
            raise ScenarioError(
                file, f"agents.{key}", f"needs {m} values ({', '.join(plant.coords)})"
            )
        if isinstance(val, list) and not all(math.isfinite(v) for v in val):
            raise ScenarioError(file, f"agents.{key}", "values must be finite")
    offsets = _formation(gen, plant, file)
    rng = stream(spec.seed, "agents")
    keys = list(gen.spread)
    u = rng.uniform(-1.0, 1.0, (gen.count, len(keys)))
    scatter = np.zeros((gen.count, m))
    if gen.scatter is not None:
        scatter = rng.uniform(-1.0, 1.0, (gen.count, m)) * np.asarray(gen.scatter, float)
    out, slots = [], {}
    for k in range(gen.count):
        params = dict(gen.params)
        for j, key in enumerate(keys):
            params[key] = gen.params[key] * (1.0 + gen.spread[key] * u[k, j])
        name = f"{gen.prefix}{k + 1}"
        q0 = gen.q0
        if q0 == "slot":
            slots[name], q0 = scatter[k], None
        elif gen.scatter is not None:
            q0 = list(np.asarray(q0 if q0 is not None else np.zeros(m), float) + scatter[k])
        off = None if offsets is None else list(offsets[k])
        a = AgentSpec(name=name, params=params, q0=q0, qd0=gen.qd0, offset=off)
        out.append((a, "agents"))
    return out, slots


def _formation(gen: AgentsGenerator, plant: Plant, file: Path) -> np.ndarray | None:
    """(count, m) offsets q_diL of generated agents from `agents.offsets`, or None."""
    f = gen.offsets
    if f is None:
        if gen.q0 == "slot":
            raise ScenarioError(file, "agents.q0", '"slot" needs agents.offsets')
        return None
    pos = plant.position_coords
    if len(pos) < 2:
        raise ScenarioError(file, "agents.offsets", f"the {plant.kind} plant has no positions")
    out = np.zeros((gen.count, plant.m))
    k = np.arange(gen.count)
    unused = ("radius",) if f.kind == "grid" else ("columns", "spacing")
    for key in unused:
        if getattr(f, key) is not None:
            raise ScenarioError(file, f"agents.offsets.{key}", f"not a key of a {f.kind}")
    if f.kind == "grid":
        for key in ("columns", "spacing"):
            if getattr(f, key) is None:
                raise ScenarioError(file, f"agents.offsets.{key}", "required for a grid")
        assert f.columns is not None and f.spacing is not None
        row, col = np.divmod(k, f.columns)
        out[:, pos[0]] = -f.behind - row * f.spacing
        out[:, pos[1]] = ((f.columns - 1) / 2 - col) * f.spacing
    else:
        if f.radius is None:
            raise ScenarioError(file, "agents.offsets.radius", "required for a circle")
        ang = 2 * np.pi * k / gen.count
        out[:, pos[0]], out[:, pos[1]] = f.radius * np.cos(ang), f.radius * np.sin(ang)
    return out


def _generated_edges(spec: Scenario, names: list[str], file: Path) -> list[tuple[str, str, float]]:
    gen = spec.network.generator
    assert gen is not None
    n = len(names)
    opts: dict[str, float] = {"neighbours": gen.neighbours, "chords": gen.chords}
    need = {"grid": "rows", "random_geometric": "radius", "erdos_renyi": "p"}.get(gen.kind)
    if need is not None:
        val = getattr(gen, need)
        if val is None:
            raise ScenarioError(file, f"network.generator.{need}", f"required for {gen.kind}")
        opts[need] = val
    if gen.kind == "grid" and n % int(opts["rows"]) != 0:
        raise ScenarioError(
            file, "network.generator.rows", f"{n} followers do not fill {opts['rows']} rows"
        )
    if gen.kind == "ring" and gen.neighbours >= max(n / 2, 1):
        raise ScenarioError(
            file, "network.generator.neighbours", f"must be < {n} / 2 for a ring of {n}"
        )
    seed = int(stream(spec.seed, "network").integers(2**31))
    w = spec.network.weights.a
    return [(names[j], names[i], w) for j, i in generate(gen.kind, n, opts, seed)]


def _links(spec: Scenario, graph: Graph, file: Path) -> dict[tuple[str, str], ChannelSpec]:
    """The channel model of every directed link: comms.default unless comms.links names it."""
    out: dict[tuple[str, str], ChannelSpec] = dict.fromkeys(
        graph.links() + graph.pin_edges(), spec.comms.default
    )
    t = control_times(spec.time)
    _check_channel(file, "comms.default", spec.comms.default, t)
    given: set[tuple[str, str]] = set()
    for k, link in enumerate(spec.comms.links):
        _check_channel(file, f"comms.links[{k}].channel", link.channel, t)
        key = (link.sender, link.receiver)
        if key not in out:
            raise ScenarioError(
                file,
                f"comms.links[{k}]",
                f"no link {link.sender} -> {link.receiver} in the network",
            )
        if key in given:
            raise ScenarioError(file, f"comms.links[{k}]", "this link is given twice")
        given.add(key)
        out[key] = link.channel
    return out


def control_times(time: TimeSpec) -> np.ndarray:
    """(n,) the times of a run's control steps."""
    dt_c = time.dt * time.control_every
    return np.arange(round(time.duration / dt_c)) * dt_c


def _check_channel(file: Path, path: str, channel: ChannelSpec, t: np.ndarray) -> None:
    try:
        get_channel(channel.model).check(channel, t)
    except ValueError as e:
        raise ScenarioError(file, path, str(e)) from None


# Top-level keys that a child replaces as a whole: gains belong to one controller type.
REPLACED_WHOLE = frozenset({"controller"})


def merge(base: dict[str, Any], over: dict[str, Any], top: bool = True) -> dict[str, Any]:
    """`over` on top of `base`: mappings merge key by key, anything else (lists too) replaces,
    and so do the top-level keys in REPLACED_WHOLE."""
    out = dict(base)
    for k, v in over.items():
        nested = isinstance(v, dict) and isinstance(out.get(k), dict)
        out[k] = merge(out[k], v, top=False) if nested and not (top and k in REPLACED_WHOLE) else v
    return out


def read_scenario(file: Path, _chain: tuple[Path, ...] = ()) -> Any:
    """The scenario's YAML with `extends: PARENT.yaml` (relative to the file) merged in, so a
    variant states only what differs from the experiment it refines."""
    raw = read_yaml(file)
    if not isinstance(raw, dict) or "extends" not in raw:
        return raw
    parent_ref = raw.pop("extends")
    if not isinstance(parent_ref, str):
        raise ScenarioError(file, "extends", "must be a path to a scenario file")
    parent = extended(file, parent_ref).resolve()
    if parent in _chain or parent == file.resolve():
        raise ScenarioError(file, "extends", f"circular: {parent_ref} extends this file again")
    if not parent.is_file():
        raise ScenarioError(file, "extends", f"no such scenario file '{parent_ref}'")
    base = read_scenario(parent, (*_chain, file.resolve()))
    if not isinstance(base, dict):
        raise ScenarioError(parent, "", "a scenario file must be a YAML mapping")
    return merge(base, raw)


def load(path: str | Path, seed: int | None = None) -> Loaded:
    """Read, validate and resolve a scenario file; `seed` overrides the file's seed."""
    file = Path(path)
    if seed is not None and seed < 0:  # not the file's: no line
        raise ScenarioError(file, "seed", f"--seed must be >= 0, got {seed}")
    try:
        spec = parse(read_scenario(file), file)
        if seed is not None:
            spec = spec.model_copy(update={"seed": int(seed)})
        return resolve(spec, file)
    except ScenarioError as err:
        raise locate(err) from None
