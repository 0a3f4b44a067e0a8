"""Recording layers of agents that move in one shared frame (the ships): what a top view needs
beyond the bodies' poses (`mjsync.record`).

* ``world/network/edges``, ``world/network/pins`` -- the graph between the agents' current
  positions (and from each leader's current position to its pinned followers), per frame;
* ``world/agents/<agent>/label``, ``world/leaders/<leader>/label`` -- labels moving with them;
* ``world/trails`` -- each agent's path over the last `TRAIL_S` seconds (sampled every
  `TRAIL_DT`), in `len(TRAIL_ALPHA)` pieces that fade with age, updated every `TRAIL_DT`
  (a visible time range per entity would be lighter, but rerun 0.41's blueprint overrides take
  visualizers only);
* ``world/formation/slots`` -- the desired places q_L + q_diL, moving with the leader, and
  ``world/formation/gaps`` the segment from each agent to its slot;
* ``world/leaders/<leader>/path`` -- the leader's whole path (static);
* ``world/leaders/hull`` -- with several leaders, the segments between every pair of them per
  frame: the edges of their convex hull (a tetrahedron's, a triangle's), plus its diagonals
  when four are coplanar.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import rerun as rr

if TYPE_CHECKING:
    from mjsync.record import RecordingInput

TIMELINE = "sim_time"
TRAIL_S, TRAIL_DT = 9.0, 0.2  # s
TRAIL_ALPHA = (255, 140, 50)  # newest piece first
LIFT = np.array([0.0, 0.0, 0.02])  # draw trails and slots just above the water line
SLOT_RGBA = (255, 255, 255, 200)
GAP_RGBA = (255, 255, 255, 120)
PATH_RGBA = (255, 200, 0, 160)


def _strips_per_frame(ends: np.ndarray) -> list[np.ndarray]:
    """(F, S, 2, 3) segment ends -> one (2, 3) strip per segment, frame-major."""
    return list(np.asarray(ends, dtype=np.float64).reshape(-1, 2, 3))


def send(
    rec: rr.RecordingStream, rec_in: RecordingInput, palette: tuple[tuple[int, int, int], ...]
) -> None:
    """Send the moving layers of `rec_in` (its `tracks` must be set) into `rec`."""
    tracks = np.asarray(rec_in.tracks, dtype=np.float64)  # (F, N, 3)
    n_frames, n = tracks.shape[:2]
    if n_frames == 0:
        return
    names = [a.name for a in rec_in.agents]
    index = {name: k for k, name in enumerate(names)}
    times = [rr.TimeColumn(TIMELINE, duration=np.asarray(rec_in.frame_t, np.float64))]

    def column(entity: str, archetype: type, per_frame: int, **fields: object) -> None:
        cols = archetype.columns(**fields).partition([per_frame] * n_frames)  # type: ignore[attr-defined]
        rr.send_columns(entity, indexes=times, columns=cols, recording=rec)

    edges = [(index[a], index[b]) for a, b in rec_in.edges if a in index and b in index]
    if edges:
        ends = tracks[:, [[a, b] for a, b in edges]]  # (F, E, 2, 3)
        column("world/network/edges", rr.LineStrips3D, len(edges), strips=_strips_per_frame(ends))
        rec.log("world/network/edges", rr.LineStrips3D.from_fields(radii=0.02,
                colors=[(90, 90, 90, 255)]), static=True)  # fmt: skip
    leaders = {g.name: np.asarray(g.xpos)[:, 1] for g in rec_in.ghosts if g.model.nbody > 1}
    pins = [(ld, index[f]) for ld, f in rec_in.pins if ld in leaders and f in index]
    if pins:
        ends = np.stack([np.stack([leaders[ld], tracks[:, f]], axis=1) for ld, f in pins], 1)
        column("world/network/pins", rr.LineStrips3D, len(pins), strips=_strips_per_frame(ends))
        rec.log("world/network/pins", rr.LineStrips3D.from_fields(radii=0.015,
                colors=[(230, 160, 0, 255)]), static=True)  # fmt: skip
    for leader, pos in leaders.items():
        entity = f"world/leaders/{leader}/label"
        column(entity, rr.Points3D, 1, positions=pos + 4 * LIFT)
        rec.log(entity, rr.Points3D.from_fields(labels=[leader], show_labels=True, radii=0.07,
                colors=[PATH_RGBA[:3]]), static=True)  # fmt: skip
    for k, name in enumerate(names):
        entity = f"world/agents/{name}/label"
        column(entity, rr.Points3D, 1, positions=tracks[:, k] + 4 * LIFT)
        show = n <= 16
        rec.log(entity, rr.Points3D.from_fields(labels=[name], show_labels=show, radii=0.05,
                colors=[palette[k % len(palette)]]), static=True)  # fmt: skip
    _trails(rec, rec_in, tracks, palette)
    if rec_in.slots is not None:
        slots = np.asarray(rec_in.slots, dtype=np.float64) + LIFT
        column("world/formation/slots", rr.Points3D, n, positions=slots.reshape(-1, 3))
        rec.log("world/formation/slots", rr.Points3D.from_fields(radii=0.09,
                colors=[SLOT_RGBA]), static=True)  # fmt: skip
        ends = np.stack([tracks + LIFT, slots], axis=2)  # (F, N, 2, 3)
        column("world/formation/gaps", rr.LineStrips3D, n, strips=_strips_per_frame(ends))
        rec.log("world/formation/gaps", rr.LineStrips3D.from_fields(radii=0.01,
                colors=[GAP_RGBA]), static=True)  # fmt: skip
    if len(leaders) > 1:
        pos = np.stack(list(leaders.values()), axis=1)  # (F, L, 3)
        pairs = [(a, b) for a in range(pos.shape[1]) for b in range(a + 1, pos.shape[1])]
        ends = pos[:, pairs]  # (F, pairs, 2, 3)
        column("world/leaders/hull", rr.LineStrips3D, len(pairs), strips=_strips_per_frame(ends))
        rec.log("world/leaders/hull", rr.LineStrips3D.from_fields(radii=0.012,
                colors=[PATH_RGBA]), static=True)  # fmt: skip
    for leader, path in rec_in.leader_paths.items():
        rec.log(f"world/leaders/{leader}/path", rr.LineStrips3D([np.asarray(path) + LIFT],
                radii=0.02, colors=[PATH_RGBA]), static=True)  # fmt: skip


def _trails(
    rec: rr.RecordingStream,
    rec_in: RecordingInput,
    tracks: np.ndarray,
    palette: tuple[tuple[int, int, int], ...],
) -> None:
    """Fading trails (module docstring): at update times every TRAIL_DT, per agent one strip
    per piece of its last TRAIL_S seconds."""
    t = np.asarray(rec_in.frame_t, np.float64)
    n = tracks.shape[1]
    updates = np.searchsorted(t, np.arange(t[0], t[-1] + 1e-9, TRAIL_DT))
    pieces = len(TRAIL_ALPHA)
    span = TRAIL_S / pieces
    strips, colors, counts = [], [], []
    for f in updates:
        count = 0
        for p in range(pieces):
            lo, hi = t[f] - (p + 1) * span, t[f] - p * span
            idx = np.flatnonzero((t >= lo - 1e-9) & (t <= hi + 1e-9))[:: max(1, _stride(t))]
            if len(idx) < 2:
                continue
            for k in range(n):
                strips.append(tracks[idx, k] + LIFT)
                colors.append((*palette[k % len(palette)], TRAIL_ALPHA[p]))
                count += 1
        counts.append(count)
    if not strips:
        return
    times = [rr.TimeColumn(TIMELINE, duration=t[updates])]
    cols = rr.LineStrips3D.columns(strips=strips, colors=colors).partition(counts)
    rr.send_columns("world/trails", indexes=times, columns=cols, recording=rec)
    rec.log("world/trails", rr.LineStrips3D.from_fields(radii=0.025), static=True)


def _stride(t: np.ndarray) -> int:
    """Frames per TRAIL_DT (trail points are TRAIL_DT apart)."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else TRAIL_DT
    return max(1, round(TRAIL_DT / dt))
