"""Files a run writes: trajectory.npz (bit-identical for the same seed), metrics.json,
recording.rrd."""

from __future__ import annotations

import hashlib
import io
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mjsync.controllers.base import consensus
from mjsync.runner import Result, Runner

_EPOCH = (1980, 1, 1, 0, 0, 0)


def write_npz(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Like np.savez, but with fixed zip timestamps so that equal arrays give equal bytes."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as zf:
        for key in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(arrays[key]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=_EPOCH)
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())
    tmp.replace(path)


def json_safe(x: Any) -> Any:
    """JSON-safe: NaN/inf -> null, numpy scalars -> Python."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [json_safe(v) for v in x]
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(json_safe(data), indent=2) + "\n")
    tmp.replace(path)


def poses(model: mujoco.MjModel, qpos: np.ndarray, qadr: np.ndarray | None = None):
    """Body poses (xpos (F, nbody, 3), xquat (F, nbody, 4)) of `model` at each row of qpos
    (F, nq), or at rows of generalized coordinates written to qpos[qadr]."""
    d = mujoco.MjData(model)
    xpos = np.zeros((len(qpos), model.nbody, 3))
    xquat = np.zeros((len(qpos), model.nbody, 4))
    for f, row in enumerate(qpos):
        if qadr is None:
            d.qpos[:] = row
        else:
            d.qpos[qadr] = row
        mujoco.mj_kinematics(model, d)
        xpos[f], xquat[f] = d.xpos, d.xquat
    return xpos, xquat


def recording_name(loaded: Any, path: Path) -> str:
    """'<scenario> seed <seed> gains <hash> (<run folder>)': which run a recording is, as the
    viewer lists it (the hash: sha256 of every follower's gains, first 8 hex digits)."""
    gains = {i: g.model_dump(mode="json") for i, g in loaded.gains.items()}
    h = hashlib.sha256(json.dumps(gains, sort_keys=True).encode()).hexdigest()[:8]
    return f"{loaded.spec.name} seed {loaded.spec.seed} gains {h} ({path.parent.name})"


def write_recording(path: Path, runner: Runner, result: Result) -> None:
    """Rerun recording of the run: poses of every body, the leaders' ghosts, the network, and
    time series of tracking errors and efforts (see mjsync.record)."""
    from mjsync import record

    record.write_recording(path, recording_input(path, runner, result))


def recording_input(path: Path, runner: Runner, result: Result) -> Any:
    """The run as the recording takes it (`mjsync.record.RecordingInput`)."""
    from mjsync import record
    from mjsync.world import ghost_model

    world, graph = runner.world, runner.loaded.graph
    fr = result.frames
    assert fr is not None
    ghosts = []
    for k, name in enumerate(result.leaders):
        gm, qadr = ghost_model(world.plant, world.ghost_bases[k])
        xpos, xquat = poses(gm, fr.q_leaders[:, k], qadr)
        ghosts.append(record.GhostTrack(name=name, model=gm, xpos=xpos, xquat=xquat))
    xpos, xquat = poses(world.model, fr.qpos)
    every = runner.loaded.spec.record.series_every(runner.dt_control)
    k = slice(None, None, every)
    vehicles: dict[str, Any] = {}
    if world.plant.shared_frame:
        vehicles = _vehicle_layers(runner, result, xpos)
        vehicles["extra_series"] = _effort_norms(world.plant, result, every)
    if result.reference is not None:  # a containment law: Result.error is q* - q
        vehicles["error_label"] = "containment error (q* - q)"
    if result.tau is not None:
        vehicles["extra_series"] = {
            **vehicles.get("extra_series", {}),
            **_delay_series(result, every),
        }
        if not world.plant.shared_frame:
            vehicles["extra_label"] = "channel delays tau and estimates tau_hat (s)"
    vehicles |= _state_series(runner, result, every)
    if result.edge_trace is not None:
        layers = _trust_layers(runner, result, every)
        layers["extra_series"] |= vehicles.get("extra_series", {})
        vehicles |= layers
    return record.RecordingInput(
        name=recording_name(runner.loaded, path),
        model=world.model,
        frame_t=fr.t,
        xpos=xpos,
        xquat=xquat,
        agents=[
            record.AgentTrack(name=s.name, body_ids=s.body_ids, base=s.base) for s in world.agents
        ],
        ghosts=ghosts,
        edges=graph.follower_edges(),
        pins=graph.pin_edges(),
        t=result.t[k],
        coord_names=result.coords,
        units=list(world.plant.units),
        effort_units=list(world.plant.effort_units),
        error=result.error[k],
        effort=result.u[k],
        **vehicles,
    )


GREY = (150, 150, 150)


def _state_series(runner: Runner, result: Result, every: int) -> dict[str, Any]:
    """The recording's per-agent series beyond e and u (mjsync.record.AgentSeries): ||e_i||,
    q_i and q_L, the consensus error e1 of (2-5) from the true states and the edge weights of
    each step (the graph's, or the law's trace where it writes them), the motors' forces
    (`Result.u_applied`, beside the command in the effort panels) and the effort bound of a
    `max_abs_u` check; the effort panels clipped from the start of the `max_abs_u` window."""
    from mjsync.record import _GHOST_RGB, _PALETTE, AgentSeries

    L, g, k = runner.loaded, runner.loaded.graph, slice(None, None, every)
    units, agents = list(runner.world.plant.units), result.agents
    colors = [_PALETTE[i % len(_PALETTE)] for i in range(len(agents))]
    q, ql = result.q[k], result.q_leaders[k]
    # the weights as they were: a law that writes them traces them (on the same rows)
    a = result.edge_trace["a"] if result.edge_trace is not None else g.a[None]
    e1 = consensus(q, q[:, g.senders], a, g.eoff, ql[:, g.pin_leaders], g.b[None], g.poff)
    norm_unit = [units[0]] if units and len(set(units)) == 1 else []
    out = [
        AgentSeries("error_norm", "||e||", np.linalg.norm(result.error[k], axis=2), agents,
                    colors, norm_unit),
        AgentSeries("q", "q", q, agents, colors, units),
        AgentSeries("q_leader", "q_L", ql, result.leaders,
                    [_GHOST_RGB[j % len(_GHOST_RGB)] for j in range(len(result.leaders))], units),
        AgentSeries("consensus", "e1", e1, agents, colors, units),
    ]  # fmt: skip
    if result.u_applied is not None:  # motors: what the joints received, darker
        out.append(AgentSeries("applied", "f", result.u_applied[k], agents,
                               [tuple(c // 2 for c in rgb) for rgb in colors],
                               list(runner.world.plant.effort_units)))  # fmt: skip
    b = L.effort_bound()
    if b is not None:
        T = float(result.t[-1]) if len(result.t) else 0.0
        values = np.stack([np.stack([b, -b])] * 2)  # (2 times, upper | lower, m)
        out.append(AgentSeries("effort_bound", "bound", values, ["upper", "lower"],
                               [GREY, GREY], list(runner.world.plant.effort_units),
                               t=np.array([0.0, T])))  # fmt: skip
    clip = L.windows.get("max_abs_u", (0.0, 0.0))[0]
    return {"more_series": out, "clip_before": float(clip)}


TRUST_VIEWS = [
    ("trust/sigma", "trust sigma_ij (5-5)"),
    ("trust/zeta", "reputation zeta_ij (5-6)"),
    ("trust/a", "edge weights a_ij (5-7)"),
    ("sensing", "sensing: the follower i sensed (number j of f_j)"),
    ("broadcast_error", "broadcast error ||x_hat_i - x_i||"),
]
FAULTY = 10.0  # an agent is marked when its largest broadcast error is this many times the median


def _trust_layers(runner: Runner, result: Result, every: int) -> dict[str, Any]:
    """Chapter 5's layers: trust, reputation and weight of every follower edge j -> i
    (plots/trust/{sigma, zeta, a}/<i>_of_<j>: sigma_ij, zeta_ij, a_ij), each follower's sensing
    events as points (plots/sensing/<i>: the number of the follower sensed), the agents'
    broadcast errors, and the faulty agent marked (its largest broadcast error FAULTY times the
    median agent's)."""
    assert result.edge_trace is not None
    g = runner.loaded.graph
    series: dict[str, np.ndarray] = {}
    for name, arr in result.edge_trace.items():
        for e, (j, i) in enumerate(zip(g.senders, g.receivers, strict=True)):
            series[f"trust/{name}/{g.followers[i]}_of_{g.followers[j]}"] = arr[:, e]
    events = {}
    if result.sensing is not None:
        for i, name in enumerate(result.agents):
            ev = result.sensing[result.sensing[:, 1] == i]
            events[f"sensing/{name}"] = (ev[:, 0], ev[:, 2] + 1.0)
    marked = {}
    loc = runner.localization_rows(np.arange(0, len(result.t), every))
    if len(loc):
        err = np.linalg.norm(loc[..., : runner.m], axis=2)  # (T', N)
        for i, name in enumerate(result.agents):
            series[f"broadcast_error/{name}"] = err[:, i]
        peak = err.max(axis=0)
        for i in np.flatnonzero(peak > FAULTY * max(float(np.median(peak)), 1e-12)):
            marked[result.agents[i]] = f"(faulty: broadcast error up to {peak[i]:.3g})"
    return {
        "extra_series": series,
        "extra_views": TRUST_VIEWS,
        "extra_label": "trust and reputation",
        "events": events,
        "marked": marked,
    }


def _delay_series(result: Result, every: int) -> dict[str, np.ndarray]:
    """Each link's delay tau_ji(t) and its receiver's estimate tau_hat_ji(t) (s), as series
    plots/delay/<j>_to_<i>/{tau, tau_hat}."""
    assert result.tau is not None and result.tau_hat is not None
    k = slice(None, None, every)
    out = {}
    for c, link in enumerate(result.links):
        name = link.replace("->", "_to_")
        out[f"delay/{name}/tau"] = result.tau[k, c]
        out[f"delay/{name}/tau_hat"] = result.tau_hat[k, c]
    return out


def _effort_norms(plant: Any, result: Result, every: int) -> dict[str, np.ndarray]:
    """Force and moment norms per agent (Fig. 3-4), as extra recording series."""
    k = slice(None, None, every)
    pos, ang = list(plant.position_coords), list(plant.angle_coords)
    force = np.linalg.norm(result.u[k][..., pos], axis=2)
    moment = np.linalg.norm(result.u[k][..., ang], axis=2)
    out = {}
    for i, name in enumerate(result.agents):
        out[f"force_norm/{name}"] = force[:, i]
        out[f"moment_norm/{name}"] = moment[:, i]
    return out


def _vehicle_layers(runner: Runner, result: Result, xpos: np.ndarray) -> dict[str, Any]:
    """Tracks, formation slots and leader paths of agents in one shared frame, placed in
    MuJoCo's world by the plant (`Plant.world_position`)."""
    world, plant, fr = runner.world, runner.world.plant, result.frames
    assert fr is not None
    roots = [s.body_ids[0] for s in world.agents]
    slots = plant.world_position(fr.q_leaders[:, :1, :] + result.offsets[None])
    T = runner.loaded.spec.time.duration
    t = np.linspace(0.0, T, max(2, int(10 * T) + 1))
    paths = {name: plant.world_position(traj.sample(t)[0]) for name, traj in
             runner.loaded.leaders.items()}  # fmt: skip
    formation = bool(np.any(result.offsets))
    return {
        "tracks": xpos[:, roots],
        "slots": slots if formation else None,
        "leader_paths": paths,
        "error_label": "formation error" if formation else "tracking error",
    }
