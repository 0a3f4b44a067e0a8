"""The vehicle metrics on trajectories made by hand: formation errors, separation, efforts,
and contacts of hulls placed on top of each other."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsync import metrics as met
from mjsync.paths import scenarios_dir
from mjsync.runner import Result
from mjsync.scenario import load
from mjsync.world import World


def result(q, u, qL, offsets, t=None, divergence=None) -> Result:
    q, u, qL = (np.asarray(x, dtype=float) for x in (q, u, qL))
    n = len(q)
    t = np.arange(n) * 0.5 if t is None else np.asarray(t, float)
    return Result(
        name="x", agents=[f"f{i + 1}" for i in range(q.shape[1])], leaders=["L"],
        coords=["x", "y", "psi"], t=t, q=q, qd=np.zeros_like(q), u=u, d=np.zeros_like(q),
        q_leaders=qL, qd_leaders=np.zeros_like(qL), offsets=np.asarray(offsets, float),
        frames=None, divergence=divergence, aborted=None, loop_time_s=0.0, steps=n,
    )  # fmt: skip


def test_formation_errors_separation_and_efforts() -> None:
    qL = [[[0, 0, 0]], [[1, 0, 0.5]], [[2, 0, 1.0]]]
    offsets = [[-1, 0, 0], [1, 0, 0]]
    # f1 exactly in its slot but 0.1 rad off at t = 1; f2 3-4-5 m off at t = 0.5
    q = [[[-1, 0, 0], [1, 0, 0]], [[0, 0, 0.5], [5, 3, 0.5]], [[1, 0, 0.9], [3, 0, 1.0]]]
    u = [[[3, 4, 1], [0, 0, -2]], [[6, 8, 0], [0, 0, 0]], [[0, 0, 0], [1, 1, 7]]]
    r = result(q, u, qL, offsets)
    np.testing.assert_allclose(r.error[1, 1], [-3, -3, 0])  # q_L - q + d = 1 - 5 + 1, -3
    assert met.formation_error_pos(r, (0, 1), (0, 1)) == pytest.approx(math.hypot(3, 3))
    assert met.formation_error_pos(r, (1, 1), (0, 1)) == pytest.approx(0.0)
    assert met.formation_error_yaw(r, (0, 1), (2,)) == pytest.approx(0.1)
    # origins: 2 m apart, then 5.83 m, then 2 m
    assert met.min_separation(r, (0, 1), (0, 1)) == pytest.approx(2.0)
    assert met.min_separation(r, (0.5, 0.5), (0, 1)) == pytest.approx(math.hypot(5, 3))
    assert met.max_force_norm(r, (0, 1), (0, 1)) == pytest.approx(10.0)
    assert met.max_moment(r, (0, 1), (2,)) == pytest.approx(7.0)
    assert met.max_moment_norm(r, (0, 1), (0, 2)) == pytest.approx(math.hypot(1, 7))
    assert met.max_moment(r, (0, 1), (0, 2)) == pytest.approx(7.0)
    assert math.isnan(met.formation_error_pos(r, (0.1, 0.2), (0, 1)))  # an empty window


def test_contacts_count_only_overlapping_hulls_of_different_ships() -> None:
    loaded = load(scenarios_dir() / "ch2_formation_ships.yaml")
    world = World(loaded)
    apart = [[10.0 * i, 0.0, 0.0] for i in range(4)]
    touching = [row[:] for row in apart]
    touching[1] = [0.3, 0.0, 0.0]  # f2's hull over f1's
    crossing = [row[:] for row in apart]
    crossing[3] = [20.0, 0.0, 1.5708]  # f4 across f3
    q = [apart, touching, apart, crossing]
    zeros = np.zeros((4, 4, 3))
    r = result(q, zeros, np.zeros((4, 1, 3)), np.zeros((4, 3)))
    counts = met.contact_counts(r, (0, 10), world)
    assert counts[0] == 0 and counts[2] == 0 and counts[1] > 0 and counts[3] > 0
    assert met.contacts(r, (0, 10), world) == counts.sum()
    assert met.contacts(r, (0.4, 0.6), world) == counts[1]
    diverged = result(q, zeros, np.zeros((4, 1, 3)), np.zeros((4, 3)), divergence="x")
    assert math.isnan(met.contacts(diverged, (0, 10), world))
