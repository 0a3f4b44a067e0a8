"""Distance from points to the convex hull of a few points (the containment metrics).

The closest point of a convex hull lies in the relative interior of a simplex of at most
d + 1 of its points (Caratheodory), and it is that simplex's affine projection of the point.
So the exact distance is the least, over every affinely independent subset of at most d + 1
points whose projection has non-negative barycentric coordinates, of the distance to that
projection. For the seed's four leaders in 3-D that is 15 subsets; degenerate hulls (coplanar,
collinear, coincident leaders) need no special case: their dependent subsets are skipped.
"""

from __future__ import annotations

import math

import numba
import numpy as np

RANK_TOL = 1e-12  # relative pivot below which a subset is affinely dependent
BARY_TOL = 1e-12  # a barycentric coordinate this far below 0 still counts as inside


@numba.njit(cache=True)
def _subset_distance(P, idx, s, x):
    """Distance from x (d,) to the affine projection onto points P[idx[:s]] if that projection
    lies in their simplex, else inf (also for a dependent subset)."""
    d = P.shape[1]
    p0 = idx[0]
    k = s - 1
    if k == 0:
        acc = 0.0
        for c in range(d):
            acc += (P[p0, c] - x[c]) ** 2
        return math.sqrt(acc)
    # normal equations (D^T D) mu = D^T (x - p0), D = [p_j - p0], by Gaussian elimination
    A = np.zeros((k, k + 1))
    scale = 0.0
    for a in range(k):
        for b in range(k):
            acc = 0.0
            for c in range(d):
                acc += (P[idx[a + 1], c] - P[p0, c]) * (P[idx[b + 1], c] - P[p0, c])
            A[a, b] = acc
            scale = max(scale, abs(acc))
        acc = 0.0
        for c in range(d):
            acc += (P[idx[a + 1], c] - P[p0, c]) * (x[c] - P[p0, c])
        A[a, k] = acc
    if scale == 0.0:
        return math.inf
    for col in range(k):
        piv = col
        for r in range(col + 1, k):
            if abs(A[r, col]) > abs(A[piv, col]):
                piv = r
        if abs(A[piv, col]) <= RANK_TOL * scale:
            return math.inf
        if piv != col:
            for c in range(k + 1):
                A[col, c], A[piv, c] = A[piv, c], A[col, c]
        for r in range(k):
            if r != col:
                f = A[r, col] / A[col, col]
                for c in range(col, k + 1):
                    A[r, c] -= f * A[col, c]
    total = 0.0
    acc = 0.0
    for c in range(d):
        y = P[p0, c]
        for a in range(k):
            y += (A[a, k] / A[a, a]) * (P[idx[a + 1], c] - P[p0, c])
        acc += (y - x[c]) ** 2
    for a in range(k):
        mu = A[a, k] / A[a, a]
        if mu < -BARY_TOL:
            return math.inf
        total += mu
    if 1.0 - total < -BARY_TOL:
        return math.inf
    return math.sqrt(acc)


@numba.njit(cache=True)
def _hull_distance(P, x, subsets, sizes):
    best = math.inf
    for s in range(subsets.shape[0]):
        dist = _subset_distance(P, subsets[s], sizes[s], x)
        if dist < best:
            best = dist
    return best


@numba.njit(cache=True)
def _hull_distances(P, X, subsets, sizes, out):
    for t in range(X.shape[0]):
        for i in range(X.shape[1]):
            out[t, i] = _hull_distance(P[t], X[t, i], subsets, sizes)


def subsets(n: int, d: int) -> tuple[np.ndarray, np.ndarray]:
    """Every subset of 1 .. d + 1 of n points, as index rows (padded) and their sizes."""
    import itertools

    rows = [c for s in range(1, min(n, d + 1) + 1) for c in itertools.combinations(range(n), s)]
    idx = np.zeros((len(rows), d + 1), dtype=np.int64)
    for r, c in enumerate(rows):
        idx[r, : len(c)] = c
    return idx, np.array([len(c) for c in rows], dtype=np.int64)


def hull_distance(points: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Distance from x (..., n_x, d) to the convex hull of points (..., n_p, d), per leading
    index (0 inside). points and x share their leading shape (e.g. time)."""
    P = np.ascontiguousarray(points, dtype=float)
    X = np.ascontiguousarray(x, dtype=float)
    lead = P.shape[:-2]
    P2 = P.reshape(-1, *P.shape[-2:])
    X2 = X.reshape(-1, *X.shape[-2:])
    idx, sizes = subsets(P.shape[-2], P.shape[-1])
    out = np.empty(X2.shape[:2])
    _hull_distances(P2, X2, idx, sizes, out)
    return out.reshape(*lead, X.shape[-2])
