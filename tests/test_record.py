"""Tests of mjsync.record: a small composed world is simulated, recorded and read back."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from mjsync import record
from mjsync.record import (
    AgentTrack,
    GhostTrack,
    RecordingInput,
    blueprint,
    write_recording,
)

COORDS = ["q1", "q2"]


def _arm_body(prefix: str, x: float, y: float, rgba1: str, rgba2: str) -> str:
    """MJCF of one planar two-link arm (vertical hinge axes) with prefixed names."""
    return f"""
    <body name="{prefix}base" pos="{x} {y} 0.05">
      <geom name="{prefix}pedestal" type="cylinder" size="0.06 0.05" pos="0 0 -0.05"
            rgba="0.3 0.3 0.35 1"/>
      <geom name="{prefix}hub" type="sphere" size="0.04" rgba="0.3 0.3 0.35 1"/>
      <body name="{prefix}link1">
        <joint name="{prefix}q1" type="hinge" axis="0 0 1" damping="0.5"/>
        <geom name="{prefix}link1_geom" type="capsule" fromto="0 0 0 0.5 0 0" size="0.03"
              rgba="{rgba1}"/>
        <body name="{prefix}link2" pos="0.5 0 0">
          <joint name="{prefix}q2" type="hinge" axis="0 0 1" damping="0.2"/>
          <geom name="{prefix}link2_geom" type="capsule" fromto="0 0 0 0.4 0 0" size="0.025"
                rgba="{rgba2}"/>
          <geom name="{prefix}tip" type="box" size="0.03 0.03 0.03" pos="0.4 0 0"
                rgba="{rgba2}"/>
        </body>
      </body>
    </body>"""


def _world_xml(names: list[str], spacing: float = 1.0) -> str:
    bodies = "".join(
        _arm_body(f"{n}/", spacing * i, 0.0, "0.2 0.5 0.85 1", "0.9 0.55 0.15 1")
        for i, n in enumerate(names)
    )
    motors = "".join(f'<motor name="{n}/u{k}" joint="{n}/q{k}"/>' for n in names for k in (1, 2))
    return f"""
<mujoco model="world">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0.8 0.8 0.8 1"/>
    {bodies}
  </worldbody>
  <actuator>{motors}</actuator>
</mujoco>"""


def _build(names: list[str], n_steps: int, n_frames: int) -> RecordingInput:
    """Simulate the composed world under sinusoidal torques and fill a RecordingInput."""
    model = mujoco.MjSpec.from_string(_world_xml(names)).compile()
    data = mujoco.MjData(model)
    ghost_model = mujoco.MjSpec.from_string(
        f"<mujoco><worldbody>{_arm_body('', 0.5, 1.2, '1 1 1 1', '1 1 1 1')}</worldbody></mujoco>"
    ).compile()
    ghost_data = mujoco.MjData(ghost_model)

    n_agents, m = len(names), len(COORDS)
    frame_every = max(n_steps // n_frames, 1)
    t = np.empty(n_steps)
    q = np.empty((n_steps, n_agents, m))
    u = np.empty((n_steps, n_agents, m))
    frame_t, xpos, xquat, gpos, gquat = [], [], [], [], []
    for k in range(n_steps):
        phase = np.arange(n_agents)[:, None] * 0.7 + np.arange(m)[None, :]
        ctrl = 0.4 * np.sin(2.0 * np.pi * 0.5 * data.time + phase)
        data.ctrl[:] = ctrl.ravel()
        mujoco.mj_step(model, data)
        t[k] = data.time
        q[k] = data.qpos.reshape(n_agents, m)
        u[k] = ctrl
        if k % frame_every == 0 and len(frame_t) < n_frames:
            ghost_data.qpos[:] = [0.8 * np.sin(data.time), 0.5 * np.cos(data.time)]
            mujoco.mj_kinematics(ghost_model, ghost_data)
            frame_t.append(data.time)
            xpos.append(data.xpos.copy())
            xquat.append(data.xquat.copy())
            gpos.append(ghost_data.xpos.copy())
            gquat.append(ghost_data.xquat.copy())
    q_leader = np.stack([0.8 * np.sin(t), 0.5 * np.cos(t)], axis=1)[:, None, :]

    agents = [
        AgentTrack(
            name=n,
            body_ids=[model.body(f"{n}/{b}").id for b in ("base", "link1", "link2")],
            base=model.body(f"{n}/base").pos.copy(),
        )
        for n in names
    ]
    return RecordingInput(
        name="test_two_arms",
        model=model,
        frame_t=np.array(frame_t),
        xpos=np.array(xpos),
        xquat=np.array(xquat),
        agents=agents,
        ghosts=[GhostTrack("L", ghost_model, np.array(gpos), np.array(gquat))],
        edges=[(names[i], names[i + 1]) for i in range(n_agents - 1)],
        pins=[("L", names[0])],
        t=t,
        coord_names=COORDS,
        error=q_leader - q,
        effort=u,
        extra_series={f"delay/{names[0]}": np.full((n_steps, 1), 0.01)},
    )


def _rerun_cli() -> list[str]:
    """The `rerun` command line that ships with the SDK (next to this interpreter)."""
    exe = Path(sys.executable).with_name("rerun")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("rerun")
    return [found] if found else [sys.executable, "-m", "rerun"]


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> tuple[RecordingInput, Path]:
    rec_in = _build(["a", "b"], n_steps=400, n_frames=40)
    path = tmp_path_factory.mktemp("rec") / "two_arms.rrd"
    write_recording(path, rec_in)
    return rec_in, path


def test_shapes_of_input(small: tuple[RecordingInput, Path]) -> None:
    rec_in, _ = small
    assert rec_in.xpos.shape == (40, rec_in.model.nbody, 3)
    assert rec_in.error.shape == (400, 2, 2)


def test_rrd_verify(small: tuple[RecordingInput, Path]) -> None:
    _, path = small
    res = subprocess.run(
        [*_rerun_cli(), "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stdout + res.stderr


def _chunks(path: Path) -> list[rr.chunk.Chunk]:
    return list(RrdReader(path).stream().to_chunks())


def test_entity_paths(small: tuple[RecordingInput, Path]) -> None:
    _, path = small
    paths = {c.entity_path for c in _chunks(path)}
    expected = {
        "/world/agents/a/link1",
        "/world/agents/a/link1/link1_geom",
        "/world/agents/b/link2/tip",
        "/world/agents/a/base/pedestal",
        "/world/agents/a/label",
        "/world/leaders/L/ghost/link1",
        "/world/leaders/L/ghost/link2/link2_geom",
        "/world/leaders/L/label",
        "/world/network/edges",
        "/world/network/pins",
        "/plots/error/a/q1",
        "/plots/effort/b/q2",
        "/plots/delay/a",
    }
    assert expected <= paths, sorted(expected - paths)
    # the world body and the floor plane are not drawn
    assert not any(p.startswith("/world/agents/world") or "floor" in p for p in paths)


def _rows_on(chunks: list[rr.chunk.Chunk], entity: str, timeline: str) -> int:
    return sum(
        c.num_rows
        for c in chunks
        if c.entity_path == entity and not c.is_static and timeline in c.timeline_names
    )


def test_transform_column_rows(small: tuple[RecordingInput, Path]) -> None:
    rec_in, path = small
    chunks = _chunks(path)
    n_frames = len(rec_in.frame_t)
    for entity in ("/world/agents/a/link1", "/world/leaders/L/ghost/link2"):
        assert _rows_on(chunks, entity, "sim_time") == n_frames
        cols = {
            f.name
            for c in chunks
            if c.entity_path == entity and not c.is_static
            for f in c.to_record_batch().schema
        }
        assert any("Transform3D:translation" in n for n in cols), cols
        assert any("Transform3D:quaternion" in n for n in cols), cols
    assert _rows_on(chunks, "/plots/error/a/q1", "sim_time") == len(rec_in.t)
    # geometry is static
    geom = [c for c in chunks if c.entity_path == "/world/agents/a/link1/link1_geom"]
    assert geom and all(c.is_static for c in geom)


def _static_row(chunks: list[rr.chunk.Chunk], entity: str) -> dict[str, object]:
    """The components of an entity's static row: name -> the row's batch as a Python list."""
    rows = [c for c in chunks if c.entity_path == entity and c.is_static]
    assert len(rows) == 1, f"{entity}: {len(rows)} static chunks"
    rb = rows[0].to_record_batch()
    return {
        f.name: rb.column(i).to_pylist()[0]
        for i, f in enumerate(rb.schema)
        if not f.name.startswith("rerun.controls")
    }


def _rgba32(r: int, g: int, b: int, a: int = 255) -> int:
    return (r << 24) | (g << 16) | (b << 8) | a


def test_static_content(small: tuple[RecordingInput, Path]) -> None:
    """Geoms, series styles and labels hold the components and values their archetypes log."""
    rec_in, path = small
    chunks = _chunks(path)
    model = rec_in.model
    gid = model.geom("a/link1_geom").id
    cap = _static_row(chunks, "/world/agents/a/link1/link1_geom")
    assert set(cap) == {
        "Transform3D:translation",
        "Transform3D:quaternion",
        "Capsules3D:lengths",
        "Capsules3D:radii",
        "Capsules3D:translations",
        "Capsules3D:colors",
        "Capsules3D:fill_mode",
    }
    w, x, y, z = model.geom_quat[gid]
    np.testing.assert_allclose(cap["Transform3D:translation"], [model.geom_pos[gid]], atol=1e-6)
    np.testing.assert_allclose(cap["Transform3D:quaternion"], [[x, y, z, w]], atol=1e-6)
    np.testing.assert_allclose(cap["Capsules3D:lengths"], [0.5], atol=1e-6)  # fromto 0..0.5
    np.testing.assert_allclose(cap["Capsules3D:radii"], [0.03], atol=1e-6)
    np.testing.assert_allclose(cap["Capsules3D:translations"], [[0, 0, -0.25]], atol=1e-6)
    # agent a in its own colour (its label's and series'), its links in shades of it: the body
    # furthest out as is, the base darkest
    ids = [b for b in rec_in.agents[0].body_ids if b != 0]
    shades = record._body_shades(record._PALETTE[0], len(ids))
    assert shades[-1] == record._PALETTE[0] and all(sum(a) < sum(shades[-1]) for a in shades[:-1])
    k = ids.index(int(model.geom_bodyid[gid]))
    assert cap["Capsules3D:colors"] == [_rgba32(*shades[k])]
    assert cap["Capsules3D:fill_mode"] == [rr.components.FillMode.Solid.value]
    tip = _static_row(chunks, "/world/agents/b/link2/tip")
    np.testing.assert_allclose(tip["Boxes3D:half_sizes"], [[0.03, 0.03, 0.03]], atol=1e-6)
    pedestal = _static_row(chunks, "/world/agents/a/base/pedestal")
    np.testing.assert_allclose(pedestal["Cylinders3D:lengths"], [0.1], atol=1e-6)
    hub = _static_row(chunks, "/world/agents/a/base/hub")
    np.testing.assert_allclose(hub["Ellipsoids3D:half_sizes"], [[0.04] * 3], atol=1e-6)
    # the ghost: the leader's colour, translucent
    ghost = _static_row(chunks, "/world/leaders/L/ghost/link1/link1_geom")
    assert ghost["Capsules3D:colors"] == [_rgba32(255, 200, 0, round(0.35 * 255))]
    # series styles: one name and colour per entity; the second coordinate a lighter shade
    style = _static_row(chunks, "/plots/error/b/q2")
    minmax = int(rr.components.AggregationPolicy.MinMax.value)
    assert style == {"SeriesLines:names": ["e b q2"],
                     "SeriesLines:colors": [_rgba32(232, 136, 137)],
                     "SeriesLines:aggregation_policy": [minmax]}  # fmt: skip
    assert _static_row(chunks, "/plots/delay/a") == {
        "SeriesLines:names": ["delay/a"],
        "SeriesLines:aggregation_policy": [minmax],
    }
    label = _static_row(chunks, "/world/agents/b/label")
    assert label["Points3D:labels"] == ["b"] and label["Points3D:show_labels"] == [True]
    np.testing.assert_allclose(label["Points3D:positions"], [rec_in.agents[1].base], atol=1e-6)
    edges = _static_row(chunks, "/world/network/edges")
    assert len(edges["LineStrips3D:strips"]) == len(rec_in.edges)
    (z_up,) = rr.ViewCoordinates.RIGHT_HAND_Z_UP.as_component_batches()
    assert _static_row(chunks, "/world") == {
        "ViewCoordinates:xyz": z_up.as_arrow_array().to_pylist()
    }


def test_series_values(small: tuple[RecordingInput, Path]) -> None:
    """Scalars columns hold the input values at the input times."""
    rec_in, path = small
    (chunk,) = [
        c for c in _chunks(path) if c.entity_path == "/plots/effort/b/q1" and not c.is_static
    ]
    rb = chunk.to_record_batch()
    values = [v[0] for v in rb.column(rb.schema.get_field_index("Scalars:scalars")).to_pylist()]
    np.testing.assert_allclose(values, rec_in.effort[:, 1, 0])
    times = rb.column(rb.schema.get_field_index("sim_time")).cast("int64").to_numpy()
    np.testing.assert_allclose(times * 1e-9, rec_in.t, atol=1e-9)


def test_blueprint_in_file(small: tuple[RecordingInput, Path]) -> None:
    rec_in, path = small
    assert RrdReader(path).blueprints(), "no default blueprint stored in the file"
    assert isinstance(blueprint(rec_in), rr.blueprint.Blueprint)


def test_write_time_large(tmp_path: Path) -> None:
    """F=500 frames, N=10,000 samples, 4 agents: print the write time (no assertion on it)."""
    rec_in = _build(["f1", "f2", "f3", "f4"], n_steps=10_000, n_frames=500)
    assert len(rec_in.frame_t) == 500
    path = tmp_path / "four_arms.rrd"
    t0 = time.perf_counter()
    write_recording(path, rec_in)
    dt = time.perf_counter() - t0
    print(
        f"\nwrite_recording: F=500, N=10000, 4 agents: {dt * 1e3:.1f} ms, "
        f"{path.stat().st_size / 1e6:.2f} MB"
    )
    assert _rows_on(_chunks(path), "/world/agents/f3/link2", "sim_time") == 500


def test_without_ghosts_or_edges(tmp_path: Path) -> None:
    """A leader with no ghost gets its marker above its pinned follower; empty lists are fine."""
    rec_in = _build(["a", "b"], n_steps=100, n_frames=10)
    rec_in.ghosts, rec_in.edges, rec_in.extra_series = [], [], {}
    path = tmp_path / "bare.rrd"
    write_recording(path, rec_in)
    paths = {c.entity_path for c in _chunks(path)}
    assert {"/world/leaders/L/label", "/world/network/pins", "/plots/effort/a/q1"} <= paths
    assert not any(p.startswith("/world/leaders/L/ghost") for p in paths)


def test_overwrites_existing_file(tmp_path: Path) -> None:
    """An existing file is replaced; a symlink is written through, as with a plain open."""
    rec_in = _build(["a", "b"], n_steps=60, n_frames=6)
    path = tmp_path / "rec.rrd"
    path.write_bytes(b"not a recording" * 10_000)
    write_recording(path, rec_in)
    write_recording(path, rec_in)
    assert _rows_on(_chunks(path), "/plots/error/a/q1", "sim_time") == 60
    target, link = tmp_path / "target.rrd", tmp_path / "link.rrd"
    target.write_bytes(b"x")
    link.symlink_to(target)
    write_recording(link, rec_in)
    assert link.is_symlink()
    assert _rows_on(_chunks(target), "/plots/error/a/q1", "sim_time") == 60


def test_bad_shapes_rejected(tmp_path: Path) -> None:
    rec_in = _build(["a", "b"], n_steps=100, n_frames=10)
    rec_in.error = rec_in.error[:, :1]
    with pytest.raises(ValueError, match="error"):
        write_recording(tmp_path / "bad.rrd", rec_in)


def test_every_series_shows_its_envelope(small: tuple[RecordingInput, Path]) -> None:
    """Zoomed out, a plot shows each pixel column's min and max, not the average that hides a
    control switching sign every step (every series line: aggregation MinMax)."""
    _assert_envelopes(_chunks(small[1]))


def _assert_envelopes(chunks: list[rr.chunk.Chunk]) -> None:
    """Every plotted series is a line with the MinMax aggregation."""
    plotted = {
        c.entity_path for c in chunks if c.entity_path.startswith("/plots/") and not c.is_static
    }
    policy: dict[str, list] = {}
    for c in chunks:
        if c.is_static and c.entity_path.startswith("/plots/"):
            col = c.to_record_batch().to_pydict().get("SeriesLines:aggregation_policy")
            if col is not None:
                policy[c.entity_path] = col[0]
    minmax = int(rr.components.AggregationPolicy.MinMax.value)
    assert plotted and plotted <= set(policy), sorted(plotted - set(policy))
    assert all(v == [minmax] for v in policy.values()), policy


def test_series_and_views_carry_symbols_and_units(small, tmp_path) -> None:
    import dataclasses

    rec_in, _ = small
    with_units = dataclasses.replace(rec_in, units=["rad", "rad"], effort_units=["N m", "N m"])
    path = tmp_path / "units.rrd"
    write_recording(path, with_units)
    chunks = _chunks(path)
    assert _static_row(chunks, "/plots/error/a/q1")["SeriesLines:names"] == ["e a q1 (rad)"]
    assert _static_row(chunks, "/plots/effort/b/q2")["SeriesLines:names"] == ["u b q2 (N m)"]
    assert record._units(["m", "m", "rad"]) == " (m, rad)" and record._units(["", ""]) == ""

    def names(node) -> list[str]:
        own = [getattr(node, "name", None) or ""]
        return own + [n for c in getattr(node, "contents", None) or [] for n in names(c)]

    views = names(record.blueprint(with_units).root_container)
    assert "tracking error e (rad)" in views and "control effort u (N m)" in views


def test_series_rate_thins_the_recordings_series_only(variant, tmp_path) -> None:
    from mjsync.cli import main
    from tests.conftest import SHORT

    out = tmp_path / "thin"
    p = variant({**SHORT, "record": {"series_rate_hz": 100}})
    assert main(["run", str(p), "--out", str(out)]) == 0
    chunks = _chunks(out / "recording.rrd")
    assert _rows_on(chunks, "/plots/error/f1/q1", "sim_time") == 100  # 1 s at 100 Hz
    assert len(np.load(out / "trajectory.npz")["t"]) == 1000  # every 1 ms control step


def test_chapter_5_layers(tmp_path) -> None:
    """A reputation run's recording: trust, reputation and weight of every edge, the sensing
    events as points on their own times, the broadcast errors, the faulty agent marked, and one
    tab per layer."""
    import yaml

    from mjsync.cli import main
    from mjsync.paths import scenarios_dir

    raw = yaml.safe_load((scenarios_dir() / "ch5_reputation.yaml").read_text())
    raw["time"]["duration"] = 3.0
    raw["metrics"], raw["checks"] = {}, [{"metric": "J", "max": 1e9}]
    raw["controller"]["gains"].update(first_update=1.0, dwell_time=0.5)
    raw["localization"]["f4"] = {"error": [30, 30]}  # faulty from the start
    p = tmp_path / "ch5.yaml"
    p.write_text(yaml.safe_dump(raw))
    out = tmp_path / "run"
    assert main(["run", str(p), "--out", str(out)]) == 0
    chunks = _chunks(out / "recording.rrd")
    paths = {c.entity_path for c in chunks}
    for layer in ("sigma", "zeta", "a"):
        for edge in ("f1_of_f3", "f1_of_f4", "f4_of_f3"):
            assert f"/plots/trust/{layer}/{edge}" in paths
            assert _rows_on(chunks, f"/plots/trust/{layer}/{edge}", "sim_time") == 300
    sensed = _rows_on(chunks, "/plots/sensing/f2", "sim_time")
    assert 20 <= sensed <= 40  # 3 s at 20 Hz, half the ticks: about 30
    assert "SeriesPoints:marker_sizes" in _static_row(chunks, "/plots/sensing/f2")
    assert _rows_on(chunks, "/plots/broadcast_error/f4", "sim_time") == 300
    label = _static_row(chunks, "/world/agents/f4/label")
    assert "faulty" in label["Points3D:labels"][0]
    assert "faulty" not in _static_row(chunks, "/world/agents/f1/label")["Points3D:labels"][0]


def test_sliding_mode_recording_shows_what_a_researcher_looks_for(tmp_path) -> None:
    """ch2_sync_smc_tuned's recording through rerun's reader: every series an envelope (MinMax),
    two runs two recording ids, and the series of the consensus error e1, ||q_L - q_i||, q and
    q_L, the effort bound; the default blueprint has a panel per coordinate."""
    from mjsync.cli import main
    from mjsync.paths import scenarios_dir

    scenario = str(scenarios_dir() / "ch2_sync_smc_tuned.yaml")
    outs = [tmp_path / "a", tmp_path / "b"]
    for out in outs:
        assert main(["run", scenario, "--out", str(out)]) == 0
    rrds = [o / "recording.rrd" for o in outs]
    ids = [RrdReader(r).recordings()[0].recording_id for r in rrds]
    assert ids[0] != ids[1]
    chunks = _chunks(rrds[0])
    _assert_envelopes(chunks)
    paths = {c.entity_path for c in chunks}
    for i in ("f1", "f2", "f3", "f4"):
        assert f"/plots/error_norm/{i}" in paths
        for c in ("q1", "q2"):
            assert {f"/plots/consensus/{i}/{c}", f"/plots/q/{i}/{c}"} <= paths
    assert {"/plots/q_leader/L/q1", "/plots/effort_bound/upper/q1",
            "/plots/effort_bound/lower/q2"} <= paths  # fmt: skip
    bound = _static_row(chunks, "/plots/effort_bound/upper/q1")
    assert bound["SeriesLines:names"] == ["bound upper q1 (N m)"]
    assert _rows_on(chunks, "/plots/effort_bound/upper/q1", "sim_time") == 2

    from mjsync.outputs import recording_input
    from mjsync.runner import Runner
    from mjsync.scenario import load

    runner = Runner(load(scenario))
    result = runner.run(record_frames=True)[0]
    rec_in = recording_input(tmp_path / "c" / "recording.rrd", runner, result)

    def names(node) -> list[str]:
        own = [getattr(node, "name", None) or ""]
        return own + [n for c in getattr(node, "contents", None) or [] for n in names(c)]

    views = names(record.blueprint(rec_in).root_container)
    for title in (
        "e q1 (rad)",
        "e q2 (rad)",
        "||e_i||",
        "u q1 (N m), t >= 0.2 s",
        "u q2 (N m), t >= 0.2 s",
        "q and q_L q1 (rad)",
        "consensus error e1 (2-5) q2 (rad)",
    ):
        assert title in views, (title, views)
