"""Body-frame manoeuvring model of a marine craft (Fossen 2011, Ch. 6-7), shared by the ships
and the AUV:

    M nu' + C(nu) nu + D(nu) nu = tau                               (the seed's (2-39))

with nu the craft's n body velocities, a subset `dofs` of (u, v, w, p, q, r) (surge, sway,
heave, roll, pitch, yaw rates), M = M_RB + M_A (n, n) symmetric positive definite, C(nu) the
Coriolis-centripetal matrix of M in Kirchhoff's form (Fossen 2011, Thm. 6.2, 6-43): with M
embedded in 6 dofs, a1 = M11 nu1 + M12 nu2, a2 = M21 nu1 + M22 nu2,

    C(nu) nu = [nu2 x a1,  nu1 x a1 + nu2 x a2]

(for the 3-dof (u, v, r) of a ship this is the seed's C(nu) entry for entry), and D(nu) a sum
of damping terms D_ij += coef |nu_k|^p (p = 0, 1) or coef nu_k^2 (p = 2).

`Craft.inertia_row()` packs M^-1 and M for the compiled kernels: `planar_acceleration` (a
ship's u, v, r) and `spatial_acceleration` (six dofs) evaluate nu' from it, the plant giving its
damping in closed form. The earth-fixed kinematics (and so how MuJoCo's joints carry the craft)
belong to each plant.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numba
import numpy as np

DOF_NAMES = ("u", "v", "w", "p", "q", "r")


@dataclass(frozen=True)
class DampingTerm:
    """D[i, j] += coef * |nu_k| ** power (power 0, 1) or coef * nu_k ** 2 (power 2); indices
    into the craft's own nu."""

    i: int
    j: int
    k: int
    power: int
    coef: float


MAX_CONDITION = 1e12  # largest ratio of the inertias of one craft (M's eigenvalues, body's)
MATRIX_TEXT = {3: "[[m11, 0, 0], [0, m22, m23], [0, m23, m33]]", 6: "M_RB + M_A"}


@dataclass(frozen=True)
class Craft:
    """M (n, n), the damping terms, and which of (u, v, w, p, q, r) the n velocities are."""

    M: np.ndarray
    damping: tuple[DampingTerm, ...]
    dofs: tuple[int, ...]

    @property
    def n(self) -> int:
        return len(self.dofs)

    def check(self, rigid: Iterable[float] = ()) -> None:
        """ValueError unless M is positive definite and, with the rigid body's masses and
        inertias `rigid` (whose inertia the hydrodynamics replace by M), spans at most
        MAX_CONDITION: beyond that the acceleration solve keeps fewer than 4 of 16 digits."""
        eig = np.linalg.eigvalsh(np.asarray(self.M, float))
        if not np.all(np.isfinite(eig)) or eig.min() <= 0:
            raise ValueError(f"M = {MATRIX_TEXT[self.n]} is not positive definite")
        scales = np.abs(np.concatenate([eig, np.asarray(list(rigid), float)]))
        if scales.max() > MAX_CONDITION * scales.min():
            raise ValueError(
                f"M and the rigid body's mass and inertia span {scales.min():.3g} to "
                f"{scales.max():.3g}, more than a factor {MAX_CONDITION:.0e}: no step resolves them"
            )

    def inertia_row(self) -> np.ndarray:
        """[M^-1 (n*n) | M (n*n)], row-major: what `planar_acceleration` reads."""
        M = np.asarray(self.M, float)
        return np.concatenate([np.linalg.inv(M).ravel(), M.ravel()])

    # -- readable forms of the terms (tests, tools) ---------------------------------------
    def coriolis_times(self, nu: np.ndarray) -> np.ndarray:
        """C(nu) nu (n,) by Kirchhoff's form."""
        M6 = np.zeros((6, 6))
        idx = np.array(self.dofs)
        M6[np.ix_(idx, idx)] = self.M
        nu6 = np.zeros(6)
        nu6[idx] = nu
        a = M6 @ nu6
        c = np.concatenate(
            [np.cross(nu6[3:], a[:3]), np.cross(nu6[:3], a[:3]) + np.cross(nu6[3:], a[3:])]
        )
        return c[idx]

    def damping_matrix(self, nu: np.ndarray) -> np.ndarray:
        """D(nu) (n, n)."""
        D = np.zeros((self.n, self.n))
        for d in self.damping:
            f = nu[d.k] ** 2 if d.power == 2 else abs(nu[d.k]) ** d.power
            D[d.i, d.j] += d.coef * f
        return D

    def acceleration(self, nu: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """nu' = M^-1 (tau - C(nu) nu - D(nu) nu)."""
        rhs = tau - self.coriolis_times(nu) - self.damping_matrix(nu) @ nu
        return np.linalg.solve(self.M, rhs)


# the scratch row of a hook's fdata (the AUV's): rhs | a, 6 each
RHS, A6 = 0, 6
SCRATCH = 12


@numba.njit(cache=True, inline="always")
def kirchhoff(v, a):
    """C(nu) nu = [nu2 x a1, nu1 x a1 + nu2 x a2] for nu = v and a = M nu (6-tuples)."""
    return (
        v[4] * a[2] - v[5] * a[1],
        v[5] * a[0] - v[3] * a[2],
        v[3] * a[1] - v[4] * a[0],
        v[1] * a[2] - v[2] * a[1] + v[4] * a[5] - v[5] * a[4],
        v[2] * a[0] - v[0] * a[2] + v[5] * a[3] - v[3] * a[5],
        v[0] * a[1] - v[1] * a[0] + v[3] * a[4] - v[4] * a[3],
    )


@numba.njit(cache=True, inline="always")
def planar_acceleration(f, r, mi, nu0, nu1, nu2, h0, h1, h2):
    """(nu0', nu1', nu2') = M^-1 (h - C(nu) nu) of a craft in (u, v, r) whose `Craft.inertia_row`
    is at f[r, mi:], for h = tau - D(nu) nu (the plant evaluates its damping in closed form): in
    local variables, as it runs at every physics step. Kirchhoff's form in the plane: with
    a = M nu, C(nu) nu = (-r a_v, r a_u, u a_v - v a_u)."""
    mm = mi + 9
    au = f[r, mm] * nu0 + f[r, mm + 1] * nu1 + f[r, mm + 2] * nu2
    av = f[r, mm + 3] * nu0 + f[r, mm + 4] * nu1 + f[r, mm + 5] * nu2
    g0, g1, g2 = h0 + nu2 * av, h1 - nu2 * au, h2 - (nu0 * av - nu1 * au)
    return (
        f[r, mi] * g0 + f[r, mi + 1] * g1 + f[r, mi + 2] * g2,
        f[r, mi + 3] * g0 + f[r, mi + 4] * g1 + f[r, mi + 5] * g2,
        f[r, mi + 6] * g0 + f[r, mi + 7] * g1 + f[r, mi + 8] * g2,
    )


@numba.njit(cache=True, inline="always")
def spatial_acceleration(f, r, mi, nu, h):
    """nu' = M^-1 (h - C(nu) nu) (a 6-tuple) of a six-dof craft whose `Craft.inertia_row` is at
    f[r, mi:], nu and h = tau - D(nu) nu - g 6-tuples (the plant evaluates its damping and
    restoring forces in closed form); Kirchhoff's C, no memory but the row."""
    mm = mi + 36
    a = (
        f[r, mm] * nu[0] + f[r, mm + 1] * nu[1] + f[r, mm + 2] * nu[2]
        + f[r, mm + 3] * nu[3] + f[r, mm + 4] * nu[4] + f[r, mm + 5] * nu[5],
        f[r, mm + 6] * nu[0] + f[r, mm + 7] * nu[1] + f[r, mm + 8] * nu[2]
        + f[r, mm + 9] * nu[3] + f[r, mm + 10] * nu[4] + f[r, mm + 11] * nu[5],
        f[r, mm + 12] * nu[0] + f[r, mm + 13] * nu[1] + f[r, mm + 14] * nu[2]
        + f[r, mm + 15] * nu[3] + f[r, mm + 16] * nu[4] + f[r, mm + 17] * nu[5],
        f[r, mm + 18] * nu[0] + f[r, mm + 19] * nu[1] + f[r, mm + 20] * nu[2]
        + f[r, mm + 21] * nu[3] + f[r, mm + 22] * nu[4] + f[r, mm + 23] * nu[5],
        f[r, mm + 24] * nu[0] + f[r, mm + 25] * nu[1] + f[r, mm + 26] * nu[2]
        + f[r, mm + 27] * nu[3] + f[r, mm + 28] * nu[4] + f[r, mm + 29] * nu[5],
        f[r, mm + 30] * nu[0] + f[r, mm + 31] * nu[1] + f[r, mm + 32] * nu[2]
        + f[r, mm + 33] * nu[3] + f[r, mm + 34] * nu[4] + f[r, mm + 35] * nu[5],
    )  # fmt: skip
    c = kirchhoff(nu, a)
    g0, g1, g2 = h[0] - c[0], h[1] - c[1], h[2] - c[2]
    g3, g4, g5 = h[3] - c[3], h[4] - c[4], h[5] - c[5]
    return (
        f[r, mi] * g0 + f[r, mi + 1] * g1 + f[r, mi + 2] * g2
        + f[r, mi + 3] * g3 + f[r, mi + 4] * g4 + f[r, mi + 5] * g5,
        f[r, mi + 6] * g0 + f[r, mi + 7] * g1 + f[r, mi + 8] * g2
        + f[r, mi + 9] * g3 + f[r, mi + 10] * g4 + f[r, mi + 11] * g5,
        f[r, mi + 12] * g0 + f[r, mi + 13] * g1 + f[r, mi + 14] * g2
        + f[r, mi + 15] * g3 + f[r, mi + 16] * g4 + f[r, mi + 17] * g5,
        f[r, mi + 18] * g0 + f[r, mi + 19] * g1 + f[r, mi + 20] * g2
        + f[r, mi + 21] * g3 + f[r, mi + 22] * g4 + f[r, mi + 23] * g5,
        f[r, mi + 24] * g0 + f[r, mi + 25] * g1 + f[r, mi + 26] * g2
        + f[r, mi + 27] * g3 + f[r, mi + 28] * g4 + f[r, mi + 29] * g5,
        f[r, mi + 30] * g0 + f[r, mi + 31] * g1 + f[r, mi + 32] * g2
        + f[r, mi + 33] * g3 + f[r, mi + 34] * g4 + f[r, mi + 35] * g5,
    )  # fmt: skip
