"""Write a Rerun ``.rrd`` recording of a finished simulation run.

Everything is logged in bulk *after* the run: body poses, tracking errors and control efforts
go out as columns (``send_columns``), one call per entity, never one ``log`` call per time
step. Geometry, network edges and labels are logged once, as static data.

Layout of the recording (timeline ``sim_time``, a duration in seconds):

* ``world/agents/<agent>/<body>`` -- ``Transform3D`` column (translation and xyzw quaternion
  together) of each body of each agent, body names without the ``"<agent>/"`` prefix; its geoms
  are static children ``world/agents/<agent>/<body>/<geom>`` in the body frame.
* ``world/agents/<agent>/label`` -- a labelled point at the agent's base.
* ``world/leaders/<leader>/ghost/<body>`` -- the leader's reference as a translucent copy of an
  agent model, same scheme; ``world/leaders/<leader>/label`` is the leader marker.
* ``world/network/edges`` -- follower-follower edges between bases; ``world/network/pins`` --
  lines from each leader marker to its pinned followers.
* ``plots/error/<agent>/<coord>``, ``plots/effort/<agent>/<coord>`` -- ``Scalars`` columns,
  one entity per coordinate (the entity paths name agent and coordinate), styled once with a
  static ``SeriesLines``; ``extra_series`` entries go under ``plots/<path>``.

The default blueprint (sent into the file) puts a 3D view whose eye frames the bounding box
of every agent over all frames next to two time-series views (tracking error, control effort),
plus a third ("other series") when ``extra_series`` is not empty.

Geometry: a small hand-written mapping from the arrays, not ``rerun-loader-mjcf``. Measured
here (4 two-link arms + one ghost, F=500 frames, rerun-sdk 0.41.0, mujoco 4.0.1, geometry and
poses only, best of two runs): loader 44 ms / 0.49 MB (its ``MJCFRecorder`` wants an
``MjData``-like object per frame, so the arrays are fed back frame by frame), this module
27 ms / 0.35 MB. Speed alone would not decide it; the layout does: the loader fixes it to
``<prefix>/bodies/<body>`` plus ``<prefix>/visual_geometries/<body>/<geom>`` tied together by
``CoordinateFrame`` (so ``world/bodies/f1/link1`` and ``world/visual_geometries/f1/link1/f1/
link1_geom``), not the ``world/agents/<agent>/<body>/<geom>`` tree that tests and docs name; it
logs primitive geoms as temporal data at the current time rather than static, adds a qpos0
pose row for every body from ``log_model``, logs the world body, and a ghost in a distinct
colour would need its per-body colour override, which logs each geom again. The mapping below
covers capsule, cylinder, sphere, ellipsoid, box and mesh geoms of groups 0-2 (planes, height
fields and SDFs are skipped; so are fully transparent geoms).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

__all__ = [
    "AgentTrack",
    "GhostTrack",
    "RecordingInput",
    "blueprint",
    "write_recording",
]

APP_ID = "mjsync"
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
_LEADER_MARKER_LIFT = 0.3  # metres above the ghost's base (or the pinned followers' bases)

# Framing of the 3D view: Rerun's default vertical field of view of the eye (55 degrees), the
# width/height ratio assumed for the view (it takes 3/5 of a landscape window), a margin, and
# the direction the eye looks from, relative to the scene centre (front right, above).
_FOV_Y = np.deg2rad(55.0)
_VIEW_ASPECT = 1.0
_FRAME_MARGIN = 1.0
_EYE_DIR = np.array([0.2, -1.0, 1.1])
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
class RecordingInput:
    name: str  # scenario name, used as recording id (app id "mjsync")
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


# --------------------------------------------------------------------------------------------
# small helpers


def _wxyz_to_xyzw(q: np.ndarray) -> np.ndarray:
    """MuJoCo (w, x, y, z) quaternions -> Rerun (x, y, z, w), along the last axis."""
    return np.concatenate([q[..., 1:4], q[..., 0:1]], axis=-1)


def _rgba_u8(rgba: Sequence[float] | np.ndarray, alpha: float | None = None) -> np.ndarray:
    c = np.clip(np.asarray(rgba, dtype=np.float64), 0.0, 1.0).copy()
    if alpha is not None:
        c[3] = alpha
    return np.round(c * 255).astype(np.uint8)


def _entity_part(name: str) -> str:
    """A name usable as one entity-path part (Rerun splits on '/', spaces are fine)."""
    return name.strip("/").replace("/", "_") or "_"


def _strip_prefix(name: str, prefix: str) -> str:
    return name[len(prefix) :] if prefix and name.startswith(prefix) else name


def _geom_rgba(model: mujoco.MjModel, gid: int) -> np.ndarray:
    mat = int(model.geom_matid[gid])
    return np.asarray(model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[gid])


def _geom_archetype(model: mujoco.MjModel, gid: int, color: np.ndarray) -> rr.AsComponents | None:
    """Rerun archetype of one geom in its own frame, or None for types that are not drawn."""
    gtype = int(model.geom_type[gid])
    size = np.asarray(model.geom_size[gid], dtype=np.float64)
    solid = rr.components.FillMode.Solid
    g = mujoco.mjtGeom
    if gtype == g.mjGEOM_CAPSULE:
        # MuJoCo's capsule is centred on its frame; Rerun's runs from 0 to +length along +Z.
        return rr.Capsules3D(
            lengths=[2.0 * size[1]],
            radii=[size[0]],
            translations=[[0.0, 0.0, -size[1]]],
            colors=[color],
            fill_mode=solid,
        )
    if gtype == g.mjGEOM_CYLINDER:
        return rr.Cylinders3D(
            lengths=[2.0 * size[1]],
            radii=[size[0]],
            centers=[[0.0, 0.0, 0.0]],
            colors=[color],
            fill_mode=solid,
        )
    if gtype == g.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[color], fill_mode=solid)
    if gtype == g.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size], colors=[color], fill_mode=solid)
    if gtype == g.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode=solid)
    if gtype == g.mjGEOM_MESH:
        mid = int(model.geom_dataid[gid])
        if mid < 0:
            return None
        v0, nv = int(model.mesh_vertadr[mid]), int(model.mesh_vertnum[mid])
        f0, nf = int(model.mesh_faceadr[mid]), int(model.mesh_facenum[mid])
        return rr.Mesh3D(
            vertex_positions=model.mesh_vert[v0 : v0 + nv],
            triangle_indices=model.mesh_face[f0 : f0 + nf],
            albedo_factor=color,
        )
    return None  # plane, height field, SDF, ...


def _drawn(model: mujoco.MjModel, gid: int) -> bool:
    """Geoms MuJoCo's viewer shows by default: groups 0-2, not fully transparent."""
    return int(model.geom_group[gid]) < 3 and float(_geom_rgba(model, gid)[3]) > 0.0


def _log_bodies(
    rec: rr.RecordingStream,
    root: str,
    model: mujoco.MjModel,
    body_ids: Sequence[int],
    prefix: str,
    frame_t: np.ndarray,
    xpos: np.ndarray,
    xquat: np.ndarray,
    rgb: tuple[int, int, int] | None = None,
    alpha: float | None = None,
) -> None:
    """Static geoms under ``root/<body>/<geom>`` and one Transform3D column per body.

    ``rgb``/``alpha`` override the geoms' own colour/opacity (ghosts).
    """
    geoms_of: dict[int, list[int]] = {}
    for gid in range(model.ngeom):
        geoms_of.setdefault(int(model.geom_bodyid[gid]), []).append(gid)
    times = rr.TimeColumn(TIMELINE, duration=frame_t)
    quat = _wxyz_to_xyzw(np.asarray(xquat, dtype=np.float64))
    pos = np.asarray(xpos, dtype=np.float64)
    for bid in body_ids:
        if bid == 0:
            continue  # the world body
        body = _entity_part(_strip_prefix(model.body(bid).name or f"body{bid}", prefix))
        path = f"{root}/{body}"
        for k, gid in enumerate(geoms_of.get(bid, [])):
            if not _drawn(model, gid):
                continue
            rgba = _geom_rgba(model, gid)
            if rgb is not None:
                rgba = np.array([*(c / 255 for c in rgb), rgba[3]])
            arch = _geom_archetype(model, gid, _rgba_u8(rgba, alpha))
            if arch is None:
                continue
            gname = _strip_prefix(model.geom(gid).name, prefix)
            gpath = f"{path}/{_entity_part(gname) if gname else f'geom{k}'}"
            rec.log(
                gpath,
                rr.Transform3D(
                    translation=model.geom_pos[gid],
                    quaternion=_wxyz_to_xyzw(np.asarray(model.geom_quat[gid])),
                ),
                arch,
                static=True,
            )
        rec.send_columns(
            path,
            indexes=[times],
            columns=rr.Transform3D.columns(translation=pos[:, bid], quaternion=quat[:, bid]),
        )


def _series_colors(base: tuple[int, int, int], m: int) -> list[list[int]]:
    """m shades of one agent colour: coordinate 0 as is, later ones lighter."""
    out = []
    for j in range(m):
        f = 0.45 * j / max(m - 1, 1)
        out.append([round(c + (255 - c) * f) for c in base])
    return out


def _send_scalars(
    rec: rr.RecordingStream,
    path: str,
    t: rr.TimeColumn,
    values: np.ndarray,
    names: list[str],
    colors: list[list[int]] | None = None,
) -> None:
    rec.log(path, rr.SeriesLines(names=names, colors=colors), static=True)
    rec.send_columns(path, indexes=[t], columns=rr.Scalars.columns(scalars=values))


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


def _log_network(rec: rr.RecordingStream, rec_in: RecordingInput) -> None:
    bases = {a.name: np.asarray(a.base, dtype=np.float64) for a in rec_in.agents}
    strips = [[bases[a], bases[b]] for a, b in rec_in.edges if a in bases and b in bases]
    rec.log(
        "world/network/edges",
        rr.LineStrips3D(strips, radii=0.008, colors=[_EDGE_RGBA]),
        static=True,
    )
    markers = _leader_markers(rec_in)
    pins = [[markers[ld], bases[f]] for ld, f in rec_in.pins if ld in markers and f in bases]
    rec.log(
        "world/network/pins",
        rr.LineStrips3D(pins, radii=0.006, colors=[_PIN_RGBA]),
        static=True,
    )
    for i, a in enumerate(rec_in.agents):
        rec.log(
            f"world/agents/{_entity_part(a.name)}/label",
            rr.Points3D(
                [bases[a.name]],
                radii=0.025,
                colors=[_PALETTE[i % len(_PALETTE)]],
                labels=[a.name],
                show_labels=True,
            ),
            static=True,
        )
    for j, (leader, pos) in enumerate(markers.items()):
        rec.log(
            f"world/leaders/{_entity_part(leader)}/label",
            rr.Points3D(
                [pos],
                radii=0.04,
                colors=[_GHOST_RGB[j % len(_GHOST_RGB)]],
                labels=[leader],
                show_labels=True,
            ),
            static=True,
        )


def _scene_bounds(rec_in: RecordingInput) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned box around every agent and ghost body over all frames (and the bases)."""
    pts: list[np.ndarray] = []
    ids = [b for a in rec_in.agents for b in a.body_ids if b != 0]
    if ids and len(rec_in.xpos):
        pts.append(np.asarray(rec_in.xpos)[:, ids].reshape(-1, 3))
    for g in rec_in.ghosts:
        if g.model.nbody > 1 and len(g.xpos):
            pts.append(np.asarray(g.xpos)[:, 1:].reshape(-1, 3))
    pts.extend(np.asarray(a.base, dtype=np.float64).reshape(1, 3) for a in rec_in.agents)
    pts.extend(p.reshape(1, 3) for p in _leader_markers(rec_in).values())
    if not pts:
        return np.zeros(3), np.zeros(3)
    allp = np.concatenate(pts)
    allp = allp[np.all(np.isfinite(allp), axis=1)]
    if not len(allp):
        return np.zeros(3), np.zeros(3)
    return allp.min(axis=0), allp.max(axis=0)


def _eye(rec_in: RecordingInput) -> rrb.EyeControls3D:
    """An orbit eye that looks at the centre of the scene box from ``_EYE_DIR``, as close as
    possible while every corner of the box stays inside the field of view."""
    lo, hi = _scene_bounds(rec_in)
    lo, hi = lo - _GEOM_PAD, hi + _GEOM_PAD
    centre = (lo + hi) / 2.0
    back = _EYE_DIR / np.linalg.norm(_EYE_DIR)  # from the centre towards the eye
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


def blueprint(rec_in: RecordingInput) -> rrb.Blueprint:
    """Default layout: 3D view framing all agents | tracking error over control effort."""
    plots: list[rrb.TimeSeriesView] = [
        rrb.TimeSeriesView(origin="plots/error", name="tracking error"),
        rrb.TimeSeriesView(origin="plots/effort", name="control effort"),
    ]
    if rec_in.extra_series:
        plots.append(
            rrb.TimeSeriesView(
                origin="plots",
                contents=["+ plots/**", "- plots/error/**", "- plots/effort/**"],
                name="other series",
            )
        )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="network", eye_controls=_eye(rec_in)),
            rrb.Vertical(*plots),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def write_recording(path: Path, rec_in: RecordingInput) -> None:
    """Write ``rec_in`` to the ``.rrd`` file ``path`` with its default blueprint."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    n_agents, m = len(rec_in.agents), len(rec_in.coord_names)
    for label, arr in (("error", rec_in.error), ("effort", rec_in.effort)):
        if np.shape(arr) != (len(rec_in.t), n_agents, m):
            raise ValueError(
                f"{label} has shape {np.shape(arr)}, expected {(len(rec_in.t), n_agents, m)}"
            )
    nbody = rec_in.model.nbody
    if np.shape(rec_in.xpos) != (len(rec_in.frame_t), nbody, 3) or np.shape(rec_in.xquat) != (
        len(rec_in.frame_t),
        nbody,
        4,
    ):
        raise ValueError("xpos/xquat must be (F, model.nbody, 3/4) with F = len(frame_t)")

    rec = rr.RecordingStream(APP_ID, recording_id=rec_in.name)
    rec.save(path, default_blueprint=blueprint(rec_in))
    rec.send_recording_name(rec_in.name)
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)

    frame_t = np.asarray(rec_in.frame_t, dtype=np.float64)
    for a in rec_in.agents:
        _log_bodies(
            rec,
            f"world/agents/{_entity_part(a.name)}",
            rec_in.model,
            a.body_ids,
            f"{a.name}/",
            frame_t,
            rec_in.xpos,
            rec_in.xquat,
        )
    for j, g in enumerate(rec_in.ghosts):
        if np.shape(g.xpos)[:2] != (len(frame_t), g.model.nbody):
            raise ValueError(f"ghost {g.name}: xpos must be (F, model.nbody, 3)")
        _log_bodies(
            rec,
            f"world/leaders/{_entity_part(g.name)}/ghost",
            g.model,
            range(1, g.model.nbody),
            "",
            frame_t,
            g.xpos,
            g.xquat,
            rgb=_GHOST_RGB[j % len(_GHOST_RGB)],
            alpha=GHOST_ALPHA,
        )
    _log_network(rec, rec_in)

    t = rr.TimeColumn(TIMELINE, duration=np.asarray(rec_in.t, dtype=np.float64))
    error = np.asarray(rec_in.error, dtype=np.float64)
    effort = np.asarray(rec_in.effort, dtype=np.float64)
    for i, a in enumerate(rec_in.agents):
        shades = _series_colors(_PALETTE[i % len(_PALETTE)], m)
        for j, coord in enumerate(rec_in.coord_names):
            c = _entity_part(coord)
            name = f"{a.name} {coord}"
            agent = _entity_part(a.name)
            _send_scalars(rec, f"plots/error/{agent}/{c}", t, error[:, i, j], [name], [shades[j]])
            _send_scalars(rec, f"plots/effort/{agent}/{c}", t, effort[:, i, j], [name], [shades[j]])
    for sub, arr in rec_in.extra_series.items():
        values = np.asarray(arr, dtype=np.float64)
        if values.ndim == 1:
            values = values[:, None]
        sub = sub.strip("/")
        k = values.shape[1]
        names = [sub] if k == 1 else [f"{sub}[{c}]" for c in range(k)]
        _send_scalars(rec, f"plots/{sub}", t, values, names)

    rec.flush()
    rec.disconnect()  # closes the file sink (writes the footer)
