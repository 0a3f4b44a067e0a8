"""Distance to a convex hull: zero inside, exact outside, degenerate hulls, against a brute
force over a fine sampling of the hull."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mjsync.geometry import hull_distance

TETRA = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)


def d(points, x) -> float:
    return float(
        hull_distance(np.asarray(points, float)[None], np.asarray(x, float)[None, None])[0, 0]
    )


@pytest.mark.parametrize(
    ("x", "want"),
    [([0.1, 0.1, 0.1], 0.0), ([0, 0, 0], 0.0), ([1, 1, 1], 2 / math.sqrt(3)),
     ([-1, 0, 0], 1.0), ([2, 2, 0], math.sqrt(2) * 1.5), ([-1, -1, -1], math.sqrt(3)),
     ([0.5, 0.5, -3], 3.0)],
)  # fmt: skip
def test_tetrahedron(x, want) -> None:
    assert d(TETRA, x) == pytest.approx(want, abs=1e-12)


def test_degenerate_hulls() -> None:
    square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]  # coplanar
    assert d(square, [0.5, 0.5, 2]) == pytest.approx(2.0)
    assert d(square, [0.5, 0.5, 0]) == pytest.approx(0.0, abs=1e-12)
    assert d(square, [2, 0.5, 0]) == pytest.approx(1.0)
    line = [[0, 0, 0], [1, 1, 1], [2, 2, 2], [0.5, 0.5, 0.5]]  # collinear
    assert d(line, [1, 1, 1]) == pytest.approx(0.0, abs=1e-12)
    assert d(line, [1, 0, 1]) == pytest.approx(math.sqrt(2 / 3))
    assert d(line, [3, 3, 3]) == pytest.approx(math.sqrt(3))
    same = [[1, 2, 3]] * 4  # coincident
    assert d(same, [1, 2, 5]) == pytest.approx(2.0)


def test_against_a_qp_solver() -> None:
    """min ||P^T lam - x|| over lam >= 0, sum lam = 1, by scipy's NNLS with the sum as a
    heavily weighted row."""
    from scipy.optimize import nnls

    rng = np.random.default_rng(7)
    for n in (2, 3, 4, 5):
        for _ in range(30):
            P = rng.normal(size=(n, 3))
            x = rng.normal(size=3) * 2
            w = 1e6
            lam, _ = nnls(np.vstack([P.T, w * np.ones(n)]), np.concatenate([x, [w]]))
            ref = np.linalg.norm(lam @ P - x)
            assert d(P, x) == pytest.approx(ref, abs=1e-6)


def test_batched_over_time() -> None:
    P = np.stack([TETRA, TETRA + np.array([10.0, 0, 0])])
    X = np.array([[[0.1, 0.1, 0.1], [-1, 0, 0]], [[0.1, 0.1, 0.1], [10.1, 0.1, 0.1]]])
    np.testing.assert_allclose(hull_distance(P, X), [[0, 1], [math.sqrt(9.9**2), 0]], atol=1e-12)
