"""The motors' rate limit (`mjsync.hardware`): before every physics step, ctrl is set so that
the first-order lag's force f moves by at most r dt in the step.

MuJoCo's `filterexact` moves the activation (the force, gear 1) by (ctrl - f)(1 - e^(-dt/tau))
in one step, so |f'| <= r is |ctrl - f| <= r dt / (1 - e^(-dt/tau)): ctrl = f + clip(u - f, +-
that). The hook reads each lane's ctrl and act through their addresses (one pair per lane as
built, `lane` of the HOOK signature).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numba
import numpy as np

from mjsync.loop.abi import HOOK
from mjsync.loop.ffi import f8_view
from mjsync.loop.hooks import Hook, Stage


@numba.njit(HOOK, cache=True)
def _rate_limit(k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata):
    """ctrl[act] = f + clip(u - f, +-fdata[0, e]) for every coordinate e = i m + c with a finite
    bound; idata = [nu, na | actuator ids (N m) | act addresses (N m) | (ctrl, act) per lane]."""
    nm = u.shape[0] * u.shape[1]
    m = u.shape[1]
    base = 2 + 2 * nm + 2 * lane
    ctrl = f8_view(idata[base], idata[0])
    act = f8_view(idata[base + 1], idata[1])
    for e in range(nm):
        lim = fdata[0, e]
        if lim < math.inf:
            f = act[idata[2 + nm + e]]
            step = u[e // m, e % m] - f
            ctrl[idata[2 + e]] = f + min(max(step, -lim), lim)
    return 0


class RateLimit(Hook):
    """|f'| <= rate_limit of every motor that has one (module docstring)."""

    stage: ClassVar[Stage] = "before_substep"
    kernel: ClassVar[object] = staticmethod(_rate_limit)

    def __init__(self, model, datas, act_ids: np.ndarray, tau: np.ndarray, rate: np.ndarray,
                 dt: float) -> None:  # fmt: skip
        """act_ids, tau, rate (N, m): each coordinate's actuator, lag (s) and rate limit."""
        alpha = -np.expm1(-dt / np.where(tau > 0, tau, 1.0))  # 1 - e^(-dt/tau)
        lim = np.where(np.isfinite(rate) & (tau > 0), rate * dt / alpha, np.inf)
        self.fdata = lim.reshape(1, -1)
        lanes = [[d.ctrl.ctypes.data, d.act.ctypes.data] for d in datas]
        self.idata = np.concatenate([
            [model.nu, model.na], act_ids.reshape(-1), model.actuator_actadr[act_ids].reshape(-1),
            np.array(lanes, dtype=np.int64).reshape(-1),
        ]).astype(np.int64)  # fmt: skip
        self._datas = datas  # the addresses are valid while these live

    def data(self, k0: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        return self.fdata, self.idata
