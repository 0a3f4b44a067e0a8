"""Sec. 5.5's calculator: the CALE solver, the bounds on P over the reputation-weighted
networks, Algorithm 5.1 and the dwell time, against scipy, sampling and the seed's numbers."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from mjsync.analyze.cale import (
    _eig_ends,
    algorithm_5_1,
    cale,
    dwell_time,
    frobenius_p_low,
    lowest_weight,
    network_matrix,
    numeric_bounds,
    reputation_weights,
)

# the graph assumed for the seed's Fig. 5-1: 1 hears 3, 4; 2 hears 1, 4; 3 hears 2, 4; 4 hears
# 1, 2, 3 (0-based below); only agent 1 hears the leader, b_1 = 3
HEARS = {0: [2, 3], 1: [0, 3], 2: [1, 3], 3: [0, 1, 2]}
MASK = np.zeros((4, 4), bool)
for i, js in HEARS.items():
    MASK[i, js] = True
B = np.array([3.0, 0.0, 0.0, 0.0])


def test_cale_is_scipys_solution() -> None:
    rng = np.random.default_rng(7)
    a = rng.uniform(0, 1, (50, 5, 5)) * (rng.uniform(size=(50, 5, 5)) < 0.5)
    M = network_matrix(a, rng.uniform(0.5, 2, 5))  # diagonally dominant: Hurwitz
    P = cale(M)
    for k in range(50):
        want = solve_continuous_lyapunov(M[k].T, -np.eye(5))
        np.testing.assert_allclose(P[k], want, rtol=1e-9, atol=1e-12)


def test_reputation_weights_rows_sum_to_one() -> None:
    z = np.random.default_rng(1).uniform(0.2, 1, (10, int(MASK.sum())))
    a = reputation_weights(z, MASK)
    np.testing.assert_allclose(a.sum(-1), 1.0)
    assert np.all(a[:, ~MASK] == 0)


def test_bounds_of_the_seeds_network() -> None:
    """The seed (Sec. 5.6, by fmincon over 0.2 <= zeta <= 1): p = 0.119, p bar = 8.28."""
    assert frobenius_p_low(int(MASK.sum()), 4, B) == pytest.approx(1 / (2 * np.sqrt(22)))
    ex = numeric_bounds(MASK, B, 0.2)
    assert ex.p_low == pytest.approx(0.119, rel=0.05) and ex.p_up == pytest.approx(8.28, rel=0.05)
    # no sampled network goes past them, and the Frobenius bound is below the infimum
    z = np.random.default_rng(3).uniform(0.2, 1, (5000, int(MASK.sum())))
    lo, hi = _eig_ends(z, MASK, B)
    assert lo.min() >= ex.p_low - 1e-9 and hi.max() <= ex.p_up + 1e-9
    assert frobenius_p_low(int(MASK.sum()), 4, B) <= ex.p_low


def test_dwell_time_both_readings_of_psi() -> None:
    """With the seed's p, p bar, k = 60, lambda = 20: psi = min(lambda, k/4) = 15 gives 2.35 s
    (the seed's 2.4 s); the definition psi = min(lambda, k/4) / 2 gives 4.69 s."""
    whole, half = (dwell_time(0.119, 8.28, 60, 20, r) for r in ("whole", "half"))
    assert (whole.psi, half.psi) == (15.0, 7.5)
    assert whole.tau_d == pytest.approx(2.3465, abs=1e-3) and half.tau_d == pytest.approx(
        4.6931, abs=1e-3
    )


def test_algorithm_5_1_bounds_the_sup_and_stops_at_its_cap() -> None:
    two = np.array([[False, True], [True, False]])
    b2 = np.array([1.0, 0.0])
    a = 0.3
    mb = algorithm_5_1(two, b2, a, phi=0.5, cap=10**6)
    assert mb.converged and mb.radius >= mb.spacing
    # its domain: every a_ij in [a, 1], no row-sum constraint; the bound holds on a fine sample
    w = np.random.default_rng(2).uniform(a, 1, (20000, 2))
    full = np.zeros((20000, 2, 2))
    full[:, 0, 1], full[:, 1, 0] = w[:, 0], w[:, 1]
    sup = np.linalg.norm(cale(network_matrix(full, b2)), ord=2, axis=(1, 2)).max()
    assert sup <= mb.p_up
    seen = []
    big = algorithm_5_1(
        MASK, B, lowest_weight(MASK, 0.2), cap=20000, progress=lambda *x: seen.append(x)
    )
    assert not big.converged and big.v == 3 and [s[0] for s in seen] == [2, 3]
