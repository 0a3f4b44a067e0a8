"""Sec. 5.5 of the seed (Klotz 2015): bounds on P(M), the solution of the continuous algebraic
Lyapunov equation (CALE) M^T P + P M = -I_F, over the matrices M = -L_F - B that the
reputation-weighted consensus can switch between, and the dwell time they give.

    p_low  <= p* = inf lambda_min(P)      (the Frobenius bound of Sec. 5.5.1, and numerically)
    p_up   >= p* bar = sup lambda_max(P)  (Algorithm 5.1's mesh refinement, and numerically)
    mu = max(p_up, 1) / min(p_low, 1),  tau_d = ln(mu) / (psi / max(p_up, 1) - beta)

with psi = (1/2) min(lambda, k/4) by its definition in Sec. 5.4, or min(lambda, k/4), the
reading that reproduces the seed's tau_d = 2.4 s (docs/reputation.md), and the seed's beta rule
beta = 0.001 (2 psi) / max(p_up, 1) of Sec. 5.6. Shapes: F followers, E follower edges; `mask`
(F, F) bool, mask[i, j] when i hears j; `b` (F,) pinning gains; a batch axis leads.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

CHUNK = 16_384  # matrices per batched solve (a (CHUNK, F^2, F^2) system at a time)


def cale(M: np.ndarray) -> np.ndarray:
    """P (B, F, F) with M^T P + P M = -I for each Hurwitz M (B, F, F), by the Kronecker form
    (M^T (x) I + I (x) M^T) vec P = -vec I, batched."""
    M = np.asarray(M, float)
    B, F, _ = M.shape
    eye = np.eye(F)
    out = np.empty_like(M)
    for s in range(0, B, CHUNK):
        Mt = np.swapaxes(M[s : s + CHUNK], 1, 2)
        K = np.einsum("bij,kl->bikjl", Mt, eye) + np.einsum("ij,bkl->bikjl", eye, Mt)
        K = K.reshape(len(Mt), F * F, F * F)
        rhs = np.broadcast_to(-eye.reshape(F * F), (len(Mt), F * F))
        P = np.linalg.solve(K, rhs[..., None])[..., 0].reshape(len(Mt), F, F)
        out[s : s + CHUNK] = (P + np.swapaxes(P, 1, 2)) / 2
    return out


def network_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """M = -L_F - B (B, F, F) of weights a (B, F, F) (a[i, j]: i hears j) and pins b (F,)."""
    a = np.asarray(a, float)
    L = -a.copy()
    idx = np.arange(a.shape[-1])
    L[..., idx, idx] += a.sum(-1)
    return -L - np.diag(np.asarray(b, float))


def edges_of(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(receivers, senders) (E,) of the follower edges, row-major."""
    r, s = np.nonzero(mask)
    return r, s


def reputation_weights(zeta: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(5-7): a_ij = zeta_ij / sum_n zeta_in (B, F, F) from the edges' zeta (B, E)."""
    r, s = edges_of(mask)
    z = np.zeros((len(zeta), *mask.shape))
    z[:, r, s] = zeta
    return z / z.sum(-1, keepdims=True)


def frobenius_p_low(n_edges: int, n_followers: int, b: np.ndarray) -> float:
    """Sec. 5.5.1: p_low = 1 / (2 sqrt(|E_F| + F + sum b_i^2))."""
    return 1.0 / (2.0 * math.sqrt(n_edges + n_followers + float(np.sum(np.square(b)))))


def _eig_ends(zeta: np.ndarray, mask: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lambda_min, lambda_max) (B,) of P at the reputations zeta (B, E)."""
    e = np.linalg.eigvalsh(cale(network_matrix(reputation_weights(zeta, mask), b)))
    return e[:, 0], e[:, -1]


@dataclass(frozen=True)
class Extremes:
    """p_low and p_up over a box of reputations, and where they are reached (E,)."""

    p_low: float
    p_up: float
    at_low: np.ndarray
    at_up: np.ndarray


def numeric_bounds(
    mask: np.ndarray, b: np.ndarray, zeta_min: float, levels: int = 3, starts: int = 4,
    max_points: int = 60_000,
) -> Extremes:  # fmt: skip
    """inf lambda_min(P) and sup lambda_max(P) over zeta_ij in [zeta_min, 1] through (5-7):
    every point of a grid of `levels` per edge (or, past `max_points`, that many seeded random
    points of the box), then L-BFGS-B from the `starts` best."""
    E = int(mask.sum())
    if levels**E <= max_points:
        axis = np.linspace(zeta_min, 1.0, levels)
        grid = np.array(list(itertools.product(axis, repeat=E)))
    else:
        grid = np.random.default_rng(0).uniform(zeta_min, 1.0, (max_points, E))
    lo, hi = _eig_ends(grid, mask, b)
    bounds = [(zeta_min, 1.0)] * E

    def polish(order: np.ndarray, f: Callable[[np.ndarray], float]) -> tuple[float, np.ndarray]:
        best_f, best_z = math.inf, grid[order[0]]
        for k in order[:starts]:
            r = minimize(f, grid[k], method="L-BFGS-B", bounds=bounds)
            if r.fun < best_f:
                best_f, best_z = float(r.fun), np.clip(r.x, zeta_min, 1.0)
        return best_f, best_z

    f_lo, z_lo = polish(np.argsort(lo), lambda z: float(_eig_ends(z[None], mask, b)[0][0]))
    f_hi, z_hi = polish(np.argsort(-hi), lambda z: -float(_eig_ends(z[None], mask, b)[1][0]))
    return Extremes(min(f_lo, float(lo.min())), max(-f_hi, float(hi.max())), z_lo, z_hi)


def lowest_weight(mask: np.ndarray, zeta_min: float) -> float:
    """a, the least a_ij (5-7) can give: zeta_min / (zeta_min + |N_i| - 1) over the rows."""
    deg = mask.sum(1)
    deg = deg[deg > 0]
    return float(np.min(zeta_min / (zeta_min + deg - 1)))


@dataclass(frozen=True)
class MeshBound:
    """Algorithm 5.1's p_up at its last mesh (v points per edge), and whether its stopping
    rule was met there (else it stopped at the cap on the number of matrices)."""

    p_up: float
    v: int
    matrices: int
    converged: bool
    radius: float  # min phi / (2 ||P||) over the last mesh
    spacing: float  # sqrt(2) (1 - a) / (v - 1)


def algorithm_5_1(
    mask: np.ndarray,
    b: np.ndarray,
    a: float,
    phi: float = 0.5,
    cap: int = 300_000,
    progress: Callable[[int, float, float, float], None] | None = None,
) -> MeshBound:
    """Sec. 5.5.2: refine the mesh C_v = {a + (i - 1)(1 - a)/(v - 1)} of every edge weight (no
    row-sum constraint) until min phi / (2 ||P(M)||) >= sqrt(2)(1 - a)/(v - 1); p_up =
    max ||P(M)|| / (1 - phi). Stops, unconverged, before a mesh of more than `cap` matrices.
    `progress(v, p_up, radius, spacing)` after each mesh."""
    r, s = edges_of(mask)
    E = len(r)
    v, last = 2, None
    while v**E <= cap:
        axis = a + np.arange(v) * (1.0 - a) / (v - 1)
        norms = np.empty(v**E)
        points = itertools.product(axis, repeat=E)
        for start in range(0, v**E, CHUNK):
            block = np.array(list(itertools.islice(points, CHUNK)))
            w = np.zeros((len(block), *mask.shape))
            w[:, r, s] = block
            norms[start : start + len(block)] = np.linalg.norm(
                cale(network_matrix(w, b)), ord=2, axis=(1, 2)
            )
        radius, spacing = float(np.min(phi / (2 * norms))), math.sqrt(2) * (1 - a) / (v - 1)
        last = MeshBound(
            float(norms.max() / (1 - phi)), v, v**E, radius >= spacing, radius, spacing
        )
        if progress is not None:
            progress(v, last.p_up, radius, spacing)
        if last.converged:
            return last
        v += 1
    if last is None:
        raise ValueError(f"even the coarsest mesh (2^{E} matrices) exceeds the cap of {cap}")
    return last


PSI_READINGS = {"half": 0.5, "whole": 1.0}  # psi = factor * min(lambda, k / 4)


@dataclass(frozen=True)
class DwellTime:
    reading: str
    psi: float
    beta: float
    mu: float
    tau_d: float  # s


def dwell_time(p_low: float, p_up: float, k: float, lam: float, reading: str) -> DwellTime:
    """Sec. 5.5.3's tau_d with the seed's beta = 0.001 (2 psi) / max(p_up, 1) (Sec. 5.6)."""
    psi = PSI_READINGS[reading] * min(lam, k / 4)
    top = max(p_up, 1.0)
    mu = top / min(p_low, 1.0)
    beta = 0.001 * 2 * psi / top
    return DwellTime(reading, psi, beta, mu, math.log(mu) / (psi / top - beta))
