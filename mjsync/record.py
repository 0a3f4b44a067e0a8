"""Write a Rerun ``.rrd`` recording of a finished simulation run.

Everything is written in bulk *after* the run, as three Arrow record batches
(``send_record_batch``) that Rerun splits into one chunk per entity: the time series, the body
poses (columns on ``sim_time``), and the static data (geoms, series styles, network, labels).
Their arrays come from Rerun's component batches, built once for all entities of a kind
(``rr.components.*Batch``, ``<Archetype>(...).as_component_batches()``) and sliced per entity;
no ``log`` call per entity or time step. The blueprint goes last (``send_blueprint``, as the
default), so that the file sink is already encoding the series while the rest is built.

Layout of the recording (timeline ``sim_time``, a duration in seconds):

* ``world/agents/<agent>/<body>`` -- ``Transform3D`` column (translation and xyzw quaternion
  together) of each body of each agent, body names without the ``"<agent>/"`` prefix; its geoms
  are static children ``world/agents/<agent>/<body>/<geom>`` in the body frame.
* ``world/agents/<agent>/label`` -- a labelled point at the agent's base.
* ``world/leaders/<leader>/ghost/<body>`` -- the leader's reference as a translucent copy of an
  agent model, same scheme; ``world/leaders/<leader>/label`` is the leader marker.
* ``world/network/edges`` -- follower-follower edges as arcs between bases, bowed away from
  the network's centre; ``world/network/pins`` -- lines from each leader marker to its pinned
  followers.
* ``plots/error/<agent>/<coord>``, ``plots/effort/<agent>/<coord>`` -- ``Scalars`` columns,
  one entity per coordinate (the entity paths name agent and coordinate), styled once with a
  static ``SeriesLines`` (aggregation MinMax: a zoomed-out plot is the envelope);
  ``more_series`` (``AgentSeries``: q and q_L, the consensus error, ||e_i||, the effort bound)
  the same way under ``plots/<kind>/...``; ``extra_series`` entries go under ``plots/<path>``,
  ``events`` (series of isolated events, e.g. sensing) too, on their own times, drawn as
  ``SeriesPoints``.

The default blueprint (sent into the file) puts a 3D view whose eye frames the bounding box
of every agent over all frames next to the plots, each spanning the whole run: two views
(tracking error, control effort), or with ``more_series`` rows of tabs, one tab per
coordinate (the effort's y range from ``clip_before`` on, the bound drawn); plus "other
series" when ``extra_series`` is not empty, or one tab per ``extra_views`` entry.

Geometry: a small hand-written mapping from the arrays, not ``rerun-loader-mjcf``. Measured here
(4 two-link arms + one ghost, F=500 frames, rerun-sdk 0.41.0, mujoco 4.0.1, geometry and poses
only, best of two runs): loader 44 ms / 0.49 MB (its ``MJCFRecorder`` wants an ``MjData``-like
object per frame, so the arrays are fed back frame by frame), this module 27 ms / 0.35 MB (with
one ``log`` per geom then; 18 ms now). Speed alone would not decide it; the layout does: the
loader fixes it to ``<prefix>/bodies/<body>`` plus ``<prefix>/visual_geometries/<body>/<geom>``
tied together by ``CoordinateFrame`` (so ``world/bodies/f1/link1`` and
``world/visual_geometries/f1/link1/f1/link1_geom``), not the
``world/agents/<agent>/<body>/<geom>`` tree that tests and docs name; it logs primitive geoms as
temporal data at the current time rather than static, adds a qpos0 pose row for every body from
``log_model``, logs the world body, and a ghost in a distinct colour would need its per-body
colour override, which logs each geom again. The mapping below covers capsule, cylinder, sphere,
ellipsoid, box and mesh geoms of groups 0-2 (planes, height fields and SDFs are skipped; so are
fully transparent geoms).

Cost, default scenario (4 arms, F=500 frames, 16 series of N=10,000; rerun-sdk 0.41.0, a
2-vCPU VM shared with other jobs, interleaved runs): warm median 20 ms (one ``log`` or
``send_columns`` call per entity before: 38 ms), first call in a process about 45 ms (before:
about 56 ms; ~7 ms of it is ``numpy.ma``, which pyarrow imports on its first numpy array). What
is left is mostly Rerun's own work: building chunks and row ids, and LZ4-compressing and
writing the ~4 MB file on the sink thread (the 16 series are ~90% of it).
"""

from __future__ import annotations

import functools
import uuid
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb

from mjsync import record_vehicles

__all__ = [
    "AgentTrack",
    "GhostTrack",
    "RecordingInput",
    "blueprint",
    "write_recording",
]

APP_ID = "mjsync"
LABELS_MAX = 16  # agents' labels shown in the 3D view up to this many agents (else on hover)
TIMELINE = "sim_time"
GHOST_ALPHA = 0.35

# Distinct colours (RGB 0-255): agents' plot lines, ghosts, network.
_PALETTE: tuple[tuple[int, int, int], ...] = (
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (148, 103, 189),
    (255, 127, 14),
    (23, 190, 207),
    (227, 119, 194),
    (140, 86, 75),
    (188, 189, 34),
    (127, 127, 127),
)
_GHOST_RGB: tuple[tuple[int, int, int], ...] = ((255, 200, 0), (0, 220, 180), (255, 90, 200))
_EDGE_RGBA = (90, 90, 90, 255)
_PIN_RGBA = (230, 160, 0, 255)
_MARK_RGB = (230, 0, 0)  # a marked (faulty) agent's label
_LEADER_MARKER_LIFT = 0.3  # metres above the ghost's base (or the pinned followers' bases)

# Framing of the 3D view: Rerun's default vertical field of view of the eye (55 degrees), the
# width/height ratio assumed for the view (it takes 3/5 of a landscape window), a margin, and
# the direction the eye looks from, relative to the scene centre (front right, above).
_FOV_Y = np.deg2rad(55.0)
_VIEW_ASPECT = 1.0
_FRAME_MARGIN = 1.0
_EYE_DIR = np.array([0.2, -1.0, 1.1])
_TOP_DIR = np.array([0.0, -0.12, 1.0])  # nearly straight down (an orbit eye needs a tilt)
_GEOM_PAD = 0.08  # metres added around body origins (geoms stick out of them)


@dataclass
class AgentTrack:
    name: str  # e.g. "f1"
    body_ids: list[int]  # body ids in `model` of this agent (names prefixed "f1/")
    base: np.ndarray  # (3,) world position of the agent's base, for network edges


@dataclass
class GhostTrack:  # a leader's reference drawn as a translucent "ghost" copy of an agent model
    name: str  # leader name, e.g. "L"
    model: mujoco.MjModel  # single-agent model (bodies not prefixed), kinematics only
    xpos: np.ndarray  # (F, model.nbody, 3) body positions at frame times
    xquat: np.ndarray  # (F, model.nbody, 4) MuJoCo wxyz quaternions


@dataclass
class AgentSeries:
    """One quantity of several agents (or leaders) as series ``plots/<kind>/<name>/<coord>``
    (values (N, n, m)) or, for a norm, ``plots/<kind>/<name>`` (values (N, n)), one line each
    in the name's colour, legend "<symbol> <name> <coord> (<unit>)"."""

    kind: str  # e.g. "q"
    symbol: str  # e.g. "q"
    values: np.ndarray
    names: list[str]
    colors: list[tuple[int, int, int]]
    units: list[str] = field(default_factory=list)  # per coordinate (or one, for a norm)
    t: np.ndarray | None = None  # its own times (e.g. a constant bound: [0, T]); None: the run's


@dataclass
class RecordingInput:
    name: str  # the recording's name as the viewer lists it (app id "mjsync")
    model: mujoco.MjModel  # the composed world model holding every agent
    frame_t: np.ndarray  # (F,) times of the pose frames (display rate, e.g. 50 Hz)
    xpos: np.ndarray  # (F, model.nbody, 3)
    xquat: np.ndarray  # (F, model.nbody, 4) wxyz
    agents: list[AgentTrack]
    ghosts: list[GhostTrack]
    edges: list[tuple[str, str]]  # follower-follower edges (agent names)
    pins: list[tuple[str, str]]  # (leader name, follower name)
    t: np.ndarray  # (N,) control-step times
    coord_names: list[str]  # e.g. ["q1", "q2"]
    error: np.ndarray  # (N, n_agents, m) tracking error q_L - q_i
    effort: np.ndarray  # (N, n_agents, m) control effort u_i
    # optional: entity path -> (N, k) more time series (e.g. "delay/f1"), under plots/<path>
    extra_series: dict[str, np.ndarray] = field(default_factory=dict)
    # agents that move in one shared frame (ships): their origins at the frame times (F, n, 3),
    # drawn with moving edges, labels and trails instead of the static network at the bases
    # (mjsync.record_vehicles); their desired places (F, n, 3) and the leaders' paths (K, 3)
    tracks: np.ndarray | None = None
    slots: np.ndarray | None = None
    leader_paths: dict[str, np.ndarray] = field(default_factory=dict)
    error_label: str = "tracking error"  # the error view's title ("formation error")
    extra_label: str = "other series"  # the extra series' view title
    # views of parts of extra_series instead of one: (path under plots/, title), shown as tabs
    extra_views: list[tuple[str, str]] = field(default_factory=list)
    # series of isolated events, drawn as points: path under plots/ -> (times (K,), values (K,))
    events: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # agents marked in the 3D view: name -> note added to its label (drawn in red)
    marked: dict[str, str] = field(default_factory=dict)
    recording_id: str | None = None  # None: a fresh uuid4
    units: list[str] = field(default_factory=list)  # of each coordinate ("rad"), or none
    effort_units: list[str] = field(default_factory=list)  # of each effort ("N m")
    # more per-agent series (q and q_L, the consensus error, ||e||, the effort bound): with
    # them, the plots are one panel per coordinate (tabs), the effort's clipped to
    # t >= clip_before
    more_series: list[AgentSeries] = field(default_factory=list)
    clip_before: float = 0.0


# --------------------------------------------------------------------------------------------
# small helpers


def _wxyz_to_xyzw(q: np.ndarray) -> np.ndarray:
    """MuJoCo (w, x, y, z) quaternions -> Rerun (x, y, z, w), along the last axis."""
    return np.concatenate([q[..., 1:4], q[..., 0:1]], axis=-1)


def _rgba_u8(rgba: np.ndarray, alpha: float | None = None) -> np.ndarray:
    """(..., 4) RGBA in [0, 1] -> uint8, with an optional alpha override."""
    c = np.clip(np.asarray(rgba, dtype=np.float64), 0.0, 1.0)
    if alpha is not None:
        c = c.copy()
        c[..., 3] = alpha
    return np.round(c * 255).astype(np.uint8)


def _entity_part(name: str) -> str:
    """A name usable as one entity-path part (Rerun splits on '/', spaces are fine)."""
    return name.strip("/").replace("/", "_") or "_"


def _strip_prefix(name: str, prefix: str) -> str:
    return name[len(prefix) :] if prefix and name.startswith(prefix) else name


def _geom_rgba(model: mujoco.MjModel) -> np.ndarray:
    """(ngeom, 4) colour of every geom: its material's if it has one."""
    rgba = np.array(model.geom_rgba, dtype=np.float64)
    mat = np.asarray(model.geom_matid)
    has = mat >= 0
    if has.any():
        rgba[has] = model.mat_rgba[mat[has]]
    return rgba


class _Batch:
    """Component columns of many entities on one index (or none: static), sent as one Arrow
    record batch that Rerun splits into one chunk per entity (``send_record_batch``)."""

    def __init__(self, times: pa.Array | None = None) -> None:
        self.times = times
        self.cols: dict[tuple[str, str], tuple[rr.ComponentDescriptor, pa.Array]] = {}
        self.more: _Batch | None = None  # temporal columns of an entity path seen twice

    def add(self, entity: str, descr: rr.ComponentDescriptor, arr: pa.Array) -> None:
        """``arr``: one component per row, or a list array (a batch of components per row)."""
        key = (entity, descr.component)
        if key in self.cols and self.times is not None:
            self.more = self.more or _Batch(self.times)
            self.more.add(entity, descr, arr)
        else:
            self.cols[key] = (descr, arr)  # static: the later value wins, as with rr.log

    def split(
        self, entities: Sequence[str], batches: Iterable[rr.DescribedComponentBatch], rows: int = 1
    ) -> None:
        """Batches of ``len(entities) * rows`` components (or of one, shared by all): components
        ``k*rows .. (k+1)*rows`` become the rows of entity k, one component per row."""
        n = len(entities)
        for batch in batches:
            arr, descr = batch.as_arrow_array(), batch.component_descriptor()
            if len(arr) == 1 and rows == 1:
                pieces = [arr] * n
            elif len(arr) == n * rows:
                pieces = [arr.slice(k * rows, rows) for k in range(n)]
            else:
                raise ValueError(f"{descr.component}: {len(arr)} values for {n} x {rows} rows")
            if _is_list(arr.type):  # a list-typed column would be read as one batch per row
                pieces = [_unit_rows(pa.concat_arrays([p])) for p in pieces]
            for entity, piece in zip(entities, pieces, strict=True):
                self.add(entity, descr, piece)

    def add_row(self, entity: str, archetype: rr.AsComponents) -> None:
        """One archetype as the single row of ``entity``, as ``rr.log`` would log it."""
        for batch in archetype.as_component_batches():
            arr = batch.as_arrow_array()
            if arr is not None:
                self.add(entity, batch.component_descriptor(), _one_row(arr))

    def send(self, rec: rr.RecordingStream) -> None:
        if not self.cols:
            return
        fields, arrays = [], []
        if self.times is not None:
            fields.append(pa.field(TIMELINE, self.times.type, metadata=_INDEX_META))
            arrays.append(self.times)
        for (entity, component), (descr, arr) in self.cols.items():
            meta = {b"rerun:entity_path": entity.encode(), **_descriptor_meta(descr)}
            fields.append(pa.field(f"/{entity}:{component}", arr.type, metadata=meta))
            arrays.append(arr)
        batch = pa.RecordBatch.from_arrays(arrays, schema=pa.schema(fields))
        rec.send_record_batch(batch, index=None if self.times is None else TIMELINE)
        if self.more is not None:
            self.more.send(rec)


_INDEX_META = {b"rerun:kind": b"index", b"rerun:index_name": TIMELINE.encode()}


@functools.cache
def _descriptor_meta(descr: rr.ComponentDescriptor) -> dict[bytes, bytes]:
    """Arrow field metadata naming a component column's descriptor."""
    meta = {b"rerun:kind": b"data", b"rerun:component": descr.component.encode()}
    if descr.archetype:
        meta[b"rerun:archetype"] = descr.archetype.encode()
    if descr.component_type:
        meta[b"rerun:component_type"] = descr.component_type.encode()
    return meta


def _is_list(t: pa.DataType) -> bool:
    return pa.types.is_list(t) or pa.types.is_large_list(t) or pa.types.is_list_view(t)


def _unit_rows(arr: pa.Array) -> pa.Array:
    """A list array with one element of ``arr`` per row."""
    offsets = pa.array(np.arange(len(arr) + 1, dtype=np.int32))
    return pa.ListArray.from_arrays(offsets, arr)


def _one_row(arr: pa.Array) -> pa.Array:
    """A list array of one row holding all of ``arr``."""
    return pa.ListArray.from_arrays(pa.array([0, len(arr)], type=pa.int32()), arr)


class _Geoms:
    """Drawn geoms of several models, gathered so that each shape type makes one archetype;
    emitted as static rows ``<body>/<geom>``."""

    def __init__(self) -> None:
        self.paths: list[str] = []
        self.kind: list[int] = []
        self.pos: list[np.ndarray] = []
        self.quat: list[np.ndarray] = []
        self.size: list[np.ndarray] = []
        self.rgba: list[np.ndarray] = []
        self.mesh: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # index -> (vertices, faces)
        self._models: dict[int, tuple[Any, ...]] = {}  # id(model) -> (model, its geom tables)

    def _tables(self, model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
        """(geom types, RGBA, drawn mask, geoms by body) of `model`, computed once: `add` is
        called once per agent on the same world model."""
        if id(model) not in self._models:
            rgba = _geom_rgba(model)
            drawn = (np.asarray(model.geom_group) < 3) & (rgba[:, 3] > 0.0)
            geoms_of: dict[int, list[int]] = {}
            for gid, bid in enumerate(np.asarray(model.geom_bodyid).tolist()):
                geoms_of.setdefault(bid, []).append(gid)
            tables = (np.asarray(model.geom_type), rgba, drawn, geoms_of)
            self._models[id(model)] = (model, *tables)  # the model kept: its id stays its own
        return self._models[id(model)][1:]  # type: ignore[return-value]

    def add(
        self,
        root: str,
        model: mujoco.MjModel,
        body_ids: Iterable[int],
        prefix: str,
        rgb: tuple[int, int, int] | Sequence[tuple[int, int, int]] | None = None,
        alpha: float | None = None,
    ) -> list[str]:
        """Gather the geoms of ``body_ids``; return the body entity paths ``root/<body>``.

        ``rgb``/``alpha`` override the geoms' own colour/opacity: one colour (ghosts), or one
        per body of ``body_ids`` (an agent in its own colour, its links in shades of it)."""
        gtype, rgba, drawn, geoms_of = self._tables(model)
        body_ids = list(body_ids)
        per_body: list[np.ndarray | None] = [None] * len(body_ids)
        if rgb is not None:
            cols = [rgb] * len(body_ids) if isinstance(rgb[0], int | float) else list(rgb)
            per_body = [np.asarray(c, dtype=np.float64) / 255.0 for c in cols]
        mesh = int(mujoco.mjtGeom.mjGEOM_MESH)
        bodies = []
        for bid, override in zip(body_ids, per_body, strict=True):
            body = _entity_part(_strip_prefix(model.body(bid).name or f"body{bid}", prefix))
            path = f"{root}/{body}"
            bodies.append(path)
            for k, gid in enumerate(geoms_of.get(bid, [])):
                t = int(gtype[gid])
                if not drawn[gid] or t not in _DRAWN_TYPES:
                    continue
                if t == mesh:
                    mid = int(model.geom_dataid[gid])
                    if mid < 0:
                        continue
                    v0, nv = int(model.mesh_vertadr[mid]), int(model.mesh_vertnum[mid])
                    f0, nf = int(model.mesh_faceadr[mid]), int(model.mesh_facenum[mid])
                    self.mesh[len(self.paths)] = (
                        model.mesh_vert[v0 : v0 + nv],
                        model.mesh_face[f0 : f0 + nf],
                    )
                gname = _strip_prefix(model.geom(gid).name, prefix)
                self.paths.append(f"{path}/{_entity_part(gname) if gname else f'geom{k}'}")
                self.kind.append(t)
                self.pos.append(model.geom_pos[gid])
                self.quat.append(model.geom_quat[gid])
                self.size.append(model.geom_size[gid])
                color = rgba[gid].copy()
                if override is not None:
                    color[:3] = override
                self.rgba.append(_rgba_u8(color, alpha))
        return bodies

    def emit(self, static: _Batch) -> None:
        if not self.paths:
            return
        t3 = rr.Transform3D
        static.split(
            self.paths,
            [
                rr.components.Translation3DBatch(np.array(self.pos)).described(
                    t3.descriptor_translation()
                ),
                rr.components.RotationQuatBatch(
                    _wxyz_to_xyzw(np.array(self.quat, dtype=np.float64))
                ).described(t3.descriptor_quaternion()),
            ],
        )
        g = mujoco.mjtGeom
        kind = np.array(self.kind)
        size = np.array(self.size, dtype=np.float64)
        rgba = np.array(self.rgba)
        solid = rr.components.FillMode.Solid
        for t in _DRAWN_TYPES:
            idx = np.flatnonzero(kind == t)
            if not len(idx):
                continue
            paths = [self.paths[i] for i in idx]
            s, col = size[idx], rgba[idx]
            if t == g.mjGEOM_CAPSULE:
                # MuJoCo's capsule is centred on its frame; Rerun's runs from 0 to +length
                # along +Z.
                z = np.zeros(len(idx))
                shape: rr.AsComponents = rr.Capsules3D(
                    lengths=2.0 * s[:, 1],
                    radii=s[:, 0],
                    translations=np.stack([z, z, -s[:, 1]], axis=1),
                    colors=col,
                    fill_mode=solid,
                )
            elif t == g.mjGEOM_CYLINDER:
                shape = rr.Cylinders3D(
                    lengths=2.0 * s[:, 1],
                    radii=s[:, 0],
                    centers=np.zeros((len(idx), 3)),
                    colors=col,
                    fill_mode=solid,
                )
            elif t == g.mjGEOM_SPHERE:
                half = np.repeat(s[:, :1], 3, axis=1)
                shape = rr.Ellipsoids3D(half_sizes=half, colors=col, fill_mode=solid)
            elif t == g.mjGEOM_ELLIPSOID:
                shape = rr.Ellipsoids3D(half_sizes=s, colors=col, fill_mode=solid)
            elif t == g.mjGEOM_BOX:
                shape = rr.Boxes3D(half_sizes=s, colors=col, fill_mode=solid)
            else:  # meshes: vertex and face counts differ from geom to geom
                for i, path in zip(idx, paths, strict=True):
                    verts, faces = self.mesh[i]
                    mesh = rr.Mesh3D(
                        vertex_positions=verts, triangle_indices=faces, albedo_factor=rgba[i]
                    )
                    static.add_row(path, mesh)
                continue
            static.split(paths, shape.as_component_batches())


# geom types that are drawn, in a fixed order (planes, height fields, SDFs, ... are not)
_DRAWN_TYPES = tuple(
    int(t)
    for t in (
        mujoco.mjtGeom.mjGEOM_CAPSULE,
        mujoco.mjtGeom.mjGEOM_CYLINDER,
        mujoco.mjtGeom.mjGEOM_SPHERE,
        mujoco.mjtGeom.mjGEOM_ELLIPSOID,
        mujoco.mjtGeom.mjGEOM_BOX,
        mujoco.mjtGeom.mjGEOM_MESH,
    )
)


def _body_shades(base: tuple[int, int, int], n: int) -> list[tuple[int, int, int]]:
    """n shades of one agent colour for its bodies (its base darker, distal links lighter)."""
    return [
        tuple(round(c * (1 - 0.45 * (n - 1 - k) / max(n - 1, 1))) for c in base)  # type: ignore[misc]
        for k in range(n)
    ]


def _series_colors(base: tuple[int, int, int], m: int) -> list[list[int]]:
    """m shades of one agent colour: coordinate 0 as is, later ones lighter."""
    out = []
    for j in range(m):
        f = 0.45 * j / max(m - 1, 1)
        out.append([round(c + (255 - c) * f) for c in base])
    return out


def _unit(units: Sequence[str], j: int) -> str:
    """ " (<unit>)" of coordinate j, or "" without one."""
    return f" ({units[j]})" if j < len(units) and units[j] else ""


def _all_series(rec_in: RecordingInput) -> list[AgentSeries]:
    """The tracking error and the effort of every agent, then `more_series`."""
    names = [a.name for a in rec_in.agents]
    colors = [_PALETTE[i % len(_PALETTE)] for i in range(len(names))]
    return [
        AgentSeries("error", "e", np.asarray(rec_in.error), names, colors, rec_in.units),
        AgentSeries("effort", "u", np.asarray(rec_in.effort), names, colors,
                    rec_in.effort_units),
        *rec_in.more_series,
    ]  # fmt: skip


def _series_rows(
    one: AgentSeries, coords: Sequence[str]
) -> tuple[list[str], list[str], list[list[int]], np.ndarray]:
    """(entity paths, legend names, colours, values (rows, N)) of one AgentSeries, name-major:
    a name's coordinates in its colour's shades (coordinate 0 as is, later ones lighter)."""
    v = np.asarray(one.values, np.float64)
    per_coord = v.ndim == 3
    m = len(coords) if per_coord else 1
    plots, names, colors = [], [], []
    for name, base in zip(one.names, one.colors, strict=True):
        shades = _series_colors(base, m)
        for j in range(m):
            where = f"plots/{one.kind}/{_entity_part(name)}"
            if per_coord:
                plots.append(f"{where}/{_entity_part(coords[j])}")
                names.append(f"{one.symbol} {name} {coords[j]}{_unit(one.units, j)}")
            else:
                plots.append(where)
                names.append(f"{one.symbol} {name}{_unit(one.units, j)}")
            colors.append(shades[j])
    return plots, names, colors, v.reshape(len(v), int(np.prod(v.shape[1:]))).T


def _leader_markers(rec_in: RecordingInput) -> dict[str, np.ndarray]:
    """World position of each leader's marker: above its ghost's base, else above its
    pinned followers' mean base."""
    bases = {a.name: np.asarray(a.base, dtype=np.float64) for a in rec_in.agents}
    lift = np.array([0.0, 0.0, _LEADER_MARKER_LIFT])
    out: dict[str, np.ndarray] = {}
    for g in rec_in.ghosts:
        if g.model.nbody > 1 and len(g.xpos):
            out[g.name] = np.asarray(g.xpos[0, 1], dtype=np.float64) + lift
    for leader, follower in rec_in.pins:
        if leader not in out:
            pinned = [bases[f] for ld, f in rec_in.pins if ld == leader and f in bases]
            if pinned:
                out[leader] = np.mean(pinned, axis=0) + lift
            elif follower in bases:
                out[leader] = bases[follower] + lift
    return out


_ARC_BOW = 0.2  # an edge's arc bows out from the network's centre by this share of its length


def _arc(a: np.ndarray, b: np.ndarray, centre: np.ndarray, n: int = 16) -> np.ndarray:
    """(n + 1, 3) points of an edge drawn as a quadratic Bezier arc from a to b, bowed in the
    horizontal plane away from `centre`, so that edges through the middle of the network
    (where the leader's ghost and pin lines are) curve around it."""
    mid, d = 0.5 * (a + b), b - a
    side = np.array([-d[1], d[0], 0.0])
    if np.linalg.norm(side) < 1e-12:
        return np.stack([a, b])
    side /= np.linalg.norm(side)
    if np.dot(side, mid - centre) < 0:
        side = -side
    ctrl = mid + _ARC_BOW * np.linalg.norm(d) * side
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    return (1 - s) ** 2 * a + 2 * (1 - s) * s * ctrl + s**2 * b


def _network(static: _Batch, rec_in: RecordingInput) -> None:
    """Edges, pins and labelled points of agents and leaders (static)."""
    bases = {a.name: np.asarray(a.base, dtype=np.float64) for a in rec_in.agents}
    centre = np.mean(list(bases.values()), axis=0) if bases else np.zeros(3)
    strips = [_arc(bases[a], bases[b], centre) for a, b in rec_in.edges
              if a in bases and b in bases]  # fmt: skip
    static.add_row("world/network/edges", rr.LineStrips3D(strips, radii=0.008, colors=[_EDGE_RGBA]))
    markers = _leader_markers(rec_in)
    pins = [[markers[ld], bases[f]] for ld, f in rec_in.pins if ld in markers and f in bases]
    static.add_row("world/network/pins", rr.LineStrips3D(pins, radii=0.006, colors=[_PIN_RGBA]))
    agents = [a.name for a in rec_in.agents]
    for kind, names, pos, radius, palette in (
        ("agents", agents, [bases[a] for a in agents], 0.025, _PALETTE),
        ("leaders", list(markers), list(markers.values()), 0.04, _GHOST_RGB),
    ):
        if not names:
            continue
        marked = rec_in.marked if kind == "agents" else {}
        points = rr.Points3D(
            np.reshape(pos, (len(names), 3)),
            radii=[2 * radius if n in marked else radius for n in names],
            colors=[
                _MARK_RGB if n in marked else palette[i % len(palette)] for i, n in enumerate(names)
            ],
            labels=[f"{n} {marked[n]}" if n in marked else n for n in names],
            show_labels=kind == "leaders" or len(names) <= LABELS_MAX,  # else: on hover
        )
        paths = [f"world/{kind}/{_entity_part(name)}/label" for name in names]
        static.split(paths, points.as_component_batches())


def _scene_bounds(rec_in: RecordingInput) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned box around every agent and ghost body over all frames (and the bases);
    points with a non-finite coordinate are left out."""
    pts: list[np.ndarray] = []
    ids = [b for a in rec_in.agents for b in a.body_ids if b != 0]
    if ids and len(rec_in.xpos):
        pts.append(np.asarray(rec_in.xpos)[:, ids])
    pts.extend(np.asarray(g.xpos)[:, 1:] for g in rec_in.ghosts if g.model.nbody > 1)
    pts.extend(np.asarray(a.base, dtype=np.float64) for a in rec_in.agents)
    pts.extend(_leader_markers(rec_in).values())
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for p in pts:
        p = np.reshape(p, (-1, 3))
        if not np.isfinite(p).all():
            p = p[np.isfinite(p).all(axis=1)]
        if len(p):
            pt = np.ascontiguousarray(p.T)  # reductions along a contiguous axis are faster
            lo, hi = np.minimum(lo, pt.min(axis=1)), np.maximum(hi, pt.max(axis=1))
    if not np.isfinite(lo).all():
        return np.zeros(3), np.zeros(3)
    return lo, hi


def _eye(rec_in: RecordingInput) -> rrb.EyeControls3D:
    """An orbit eye that looks at the centre of the scene box from ``_EYE_DIR`` (from above,
    ``_TOP_DIR``, for agents moving in a shared frame), as close as possible while every corner
    of the box stays inside the field of view."""
    lo, hi = _scene_bounds(rec_in)
    lo, hi = lo - _GEOM_PAD, hi + _GEOM_PAD
    centre = (lo + hi) / 2.0
    view = _EYE_DIR if rec_in.tracks is None else _TOP_DIR
    back = view / np.linalg.norm(view)  # from the centre towards the eye
    up = np.array([0.0, 0.0, 1.0])
    right = np.cross(-back, up)
    right /= np.linalg.norm(right)
    cam_up = np.cross(right, -back)
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    rel = corners - centre
    tan_y = np.tan(_FOV_Y / 2.0)
    tan_x = _VIEW_ASPECT * tan_y
    # a corner at (x, y) across and z towards the eye is in view when |y| <= tan_y (D - z)
    need = rel @ back + np.maximum(np.abs(rel @ cam_up) / tan_y, np.abs(rel @ right) / tan_x)
    dist = _FRAME_MARGIN * max(float(need.max()), 0.5)
    return rrb.EyeControls3D(
        kind=rrb.Eye3DKind.Orbital,
        position=centre + dist * back,
        look_target=centre,
        eye_up=up,
    )


# --------------------------------------------------------------------------------------------
# public API


def _units(units: Sequence[str]) -> str:
    """' (rad)', ' (N, N m)' for a view title: the distinct units in order; '' for none."""
    seen = list(dict.fromkeys(u for u in units if u))
    return f" ({', '.join(seen)})" if seen else ""


def blueprint(rec_in: RecordingInput) -> rrb.Blueprint:
    """Default layout: 3D view framing all agents | the plots, each time axis spanning the whole
    run: tracking error over control effort (and the extra series), or, with `more_series`,
    one tab per coordinate of each quantity."""
    t_end = float(rec_in.t[-1]) if len(rec_in.t) else 0.0
    whole = rrb.TimeAxis(
        view_range=rrb.TimeRange(
            start=rrb.TimeRangeBoundary.absolute(seconds=0.0),
            end=rrb.TimeRangeBoundary.absolute(seconds=t_end),
        )
    )

    def view(origin: str, name: str, contents: list[str] | None = None, **kw: Any) -> Any:
        more = {} if contents is None else {"contents": contents}
        return rrb.TimeSeriesView(origin=origin, name=name, axis_x=whole, **more, **kw)

    if rec_in.more_series:
        plots = _coordinate_tabs(rec_in, view)
    else:
        plots = [
            view("plots/error", f"{rec_in.error_label} e{_units(rec_in.units)}"),
            view("plots/effort", f"control effort u{_units(rec_in.effort_units)}"),
        ]
    if rec_in.extra_views:
        tabs = [view(f"plots/{o}", n) for o, n in rec_in.extra_views]
        plots.append(rrb.Tabs(*tabs, name=rec_in.extra_label))
    elif rec_in.extra_series:
        contents = ["+ plots/**", *(f"- plots/{o.kind}/**" for o in _all_series(rec_in))]
        plots.append(view("plots", rec_in.extra_label, contents))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="network", eye_controls=_eye(rec_in)),
            rrb.Vertical(*plots),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _coordinate_tabs(rec_in: RecordingInput, view: Any) -> list[Any]:
    """Three rows of tabs: the error per coordinate and its norm; the effort per coordinate
    (y range from t >= clip_before, the bound drawn) and over the whole run; the other
    quantities per coordinate."""
    coords = rec_in.coord_names
    kinds = {one.kind: one for one in _all_series(rec_in)}

    def paths(kind: str, j: int) -> list[str]:
        one = kinds.get(kind)
        if one is None:
            return []
        return [f"+ plots/{kind}/{_entity_part(n)}/{_entity_part(coords[j])}" for n in one.names]

    errors = [view("plots/error", f"e {c}{_unit(rec_in.units, j)}", paths("error", j))
              for j, c in enumerate(coords)]  # fmt: skip
    if "error_norm" in kinds:
        errors.append(view("plots/error_norm", "||e_i||"))
    keep = np.asarray(rec_in.t) >= rec_in.clip_before - 1e-12
    efforts = []
    for j, c in enumerate(coords):
        u = np.asarray(rec_in.effort)[keep, :, j]
        axis = {}
        if u.size:
            bound = kinds.get("effort_bound")
            lo, hi = float(u.min()), float(u.max())
            if bound is not None:
                b = np.asarray(bound.values)[:, :, j]
                lo, hi = min(lo, float(b.min())), max(hi, float(b.max()))
            pad = 0.05 * (hi - lo if hi > lo else 1.0)
            axis = {"axis_y": rrb.ScalarAxis(range=(lo - pad, hi + pad))}
        title = f"u {c}{_unit(rec_in.effort_units, j)}, t >= {rec_in.clip_before:g} s"
        shown = paths("effort", j) + paths("applied", j) + paths("effort_bound", j)
        efforts.append(view("plots", title, shown, **axis))
    whole = ["+ plots/effort/**", "+ plots/applied/**", "+ plots/effort_bound/**"]
    efforts.append(view("plots", f"u, whole run{_units(rec_in.effort_units)}", whole))
    others = []
    for kind, title in (("q", "q and q_L"), ("consensus", "consensus error e1 (2-5)")):
        if kind in kinds:
            for j, c in enumerate(coords):
                extra = paths("q_leader", j) if kind == "q" else []
                others.append(view("plots", f"{title} {c}{_unit(rec_in.units, j)}",
                                   paths(kind, j) + extra))  # fmt: skip
    rows = [rrb.Tabs(*errors, name=rec_in.error_label), rrb.Tabs(*efforts, name="control effort")]
    return rows + ([rrb.Tabs(*others, name="states")] if others else [])


# a zoomed-out plot shows each pixel column's min and max (the envelope): the viewer's default,
# the average, flattens a control that switches sign every step to 0 and halves a short peak
AGGREGATION = rr.components.AggregationPolicy.MinMax


def write_recording(path: Path, rec_in: RecordingInput) -> None:
    """Write ``rec_in`` to the ``.rrd`` file ``path`` with its default blueprint."""
    path = Path(path)
    n_steps, n_frames = len(rec_in.t), len(rec_in.frame_t)
    n_agents, m = len(rec_in.agents), len(rec_in.coord_names)
    for label, arr in (("error", rec_in.error), ("effort", rec_in.effort)):
        if np.shape(arr) != (n_steps, n_agents, m):
            raise ValueError(
                f"{label} has shape {np.shape(arr)}, expected {(n_steps, n_agents, m)}"
            )
    nbody = rec_in.model.nbody
    if np.shape(rec_in.xpos) != (n_frames, nbody, 3) or np.shape(rec_in.xquat) != (
        n_frames,
        nbody,
        4,
    ):
        raise ValueError("xpos/xquat must be (F, model.nbody, 3/4) with F = len(frame_t)")
    for g in rec_in.ghosts:
        if np.shape(g.xpos)[:2] != (n_frames, g.model.nbody):
            raise ValueError(f"ghost {g.name}: xpos must be (F, model.nbody, 3)")
    for sub, arr in rec_in.extra_series.items():
        if np.ndim(arr) not in (1, 2) or len(arr) != n_steps:
            raise ValueError(f"extra series {sub!r} must be (N,) or (N, k) with N = len(t)")
    for one in rec_in.more_series:
        rows = n_steps if one.t is None else len(one.t)
        want = (rows, len(one.names), m) if np.ndim(one.values) == 3 else (rows, len(one.names))
        if np.shape(one.values) != want:
            raise ValueError(
                f"series {one.kind!r} has shape {np.shape(one.values)}, expected {want}"
            )
    path.parent.mkdir(parents=True, exist_ok=True)

    if path.is_file() and not path.is_symlink():
        # replace, not truncate: on ext4, truncating a just-written file flushes it first
        path.unlink()
    # a fresh id per recording: two runs of one scenario opened together stay two recordings
    rec = rr.RecordingStream(APP_ID, recording_id=rec_in.recording_id or str(uuid.uuid4()))
    rec.save(path)  # the blueprint goes last, so that the file sink starts on the data
    rec.send_recording_name(rec_in.name)

    # Time series first: they are most of the bytes, and the file sink encodes them on its
    # own thread while the rest is assembled here.
    series = _Batch(
        rr.TimeColumn(TIMELINE, duration=np.asarray(rec_in.t, np.float64)).as_arrow_array()
    )
    static = _Batch()
    scalars = rr.Scalars.descriptor_scalars()
    own_times = []
    for one in _all_series(rec_in):
        plots, names, colors, values = _series_rows(one, rec_in.coord_names)
        into = series
        if one.t is not None:
            into = _Batch(
                rr.TimeColumn(TIMELINE, duration=np.asarray(one.t, float)).as_arrow_array()
            )
            own_times.append(into)
        for plot, v in zip(plots, values, strict=True):
            into.add(plot, scalars, rr.components.ScalarBatch(v).as_arrow_array())
        if plots:
            lines = rr.SeriesLines(names=names, colors=colors, aggregation_policy=AGGREGATION)
            static.split(plots, lines.as_component_batches())
    for sub, arr in rec_in.extra_series.items():
        v = np.asarray(arr, dtype=np.float64)
        v = v if v.ndim == 2 else v[:, None]
        sub, k = sub.strip("/"), v.shape[1]
        names = [sub] if k == 1 else [f"{sub}[{c}]" for c in range(k)]
        static.add_row(f"plots/{sub}", rr.SeriesLines(names=names, aggregation_policy=AGGREGATION))
        offsets = pa.array(np.arange(n_steps + 1, dtype=np.int32) * k)
        column = pa.ListArray.from_arrays(offsets, rr.components.ScalarBatch(v).as_arrow_array())
        series.add(f"plots/{sub}", scalars, column)
    series.send(rec)
    for batch in own_times:
        batch.send(rec)
    for sub, (times, vals) in rec_in.events.items():
        sub = sub.strip("/")
        ev = _Batch(
            rr.TimeColumn(TIMELINE, duration=np.asarray(times, np.float64)).as_arrow_array()
        )
        ev.add(
            f"plots/{sub}",
            scalars,
            rr.components.ScalarBatch(np.asarray(vals, float)).as_arrow_array(),
        )
        ev.send(rec)
        static.add_row(f"plots/{sub}", rr.SeriesPoints(names=[sub], marker_sizes=[3.0]))

    # Body poses: one Transform3D column per body, geoms static under it.
    static.add_row("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP)
    geoms = _Geoms()
    bodies: list[str] = []
    pos, quat = [], []
    for a in rec_in.agents:
        ids = [b for b in a.body_ids if b != 0]  # not the world body
        root = f"world/agents/{_entity_part(a.name)}"
        colour = _PALETTE[len(pos) % len(_PALETTE)]  # the agent's label and series colour
        bodies += geoms.add(root, rec_in.model, ids, f"{a.name}/", _body_shades(colour, len(ids)))
        pos.append(np.asarray(rec_in.xpos)[:, ids])
        quat.append(np.asarray(rec_in.xquat)[:, ids])
    for j, g in enumerate(rec_in.ghosts):
        root = f"world/leaders/{_entity_part(g.name)}/ghost"
        rgb = _GHOST_RGB[j % len(_GHOST_RGB)]
        bodies += geoms.add(root, g.model, range(1, g.model.nbody), "", rgb, GHOST_ALPHA)
        pos.append(np.asarray(g.xpos)[:, 1:])
        quat.append(np.asarray(g.xquat)[:, 1:])
    if bodies:
        frame_t = np.asarray(rec_in.frame_t, np.float64)
        poses = _Batch(rr.TimeColumn(TIMELINE, duration=frame_t).as_arrow_array())
        # body-major: rows k*F .. (k+1)*F are body k
        p = np.concatenate(pos, axis=1).transpose(1, 0, 2).reshape(-1, 3)
        q = np.concatenate(quat, axis=1).transpose(1, 0, 2).reshape(-1, 4)
        t3 = rr.Transform3D
        poses.split(
            bodies,
            [
                rr.components.Translation3DBatch(p).described(t3.descriptor_translation()),
                rr.components.RotationQuatBatch(_wxyz_to_xyzw(q.astype(np.float64))).described(
                    t3.descriptor_quaternion()
                ),
            ],
            rows=n_frames,
        )
        poses.send(rec)
    geoms.emit(static)
    if rec_in.tracks is None:
        _network(static, rec_in)
    static.send(rec)
    if rec_in.tracks is not None:
        record_vehicles.send(rec, rec_in, _PALETTE)

    rec.send_blueprint(blueprint(rec_in), make_active=False, make_default=True)
    rec.flush()
    rec.disconnect()  # closes the file sink (writes the footer)
