"""A law that breaks the locality rule on purpose: u_i reads the state of follower i + 3, whom
it does not hear. `mjsync check-locality` must catch it."""

from __future__ import annotations

from typing import ClassVar

import numba
from consensus_pd.law import PDGains, pd_control

from mjsync.controllers import Gains, Law
from mjsync.loop.abi import LAW


@numba.njit(LAW, cache=True)
def peek_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    pd_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out)
    n = X.shape[1]
    for bb in range(X.shape[0]):
        for i in range(n):
            out[bb, i, 0] += 1e-3 * X[bb, (i + 3) % n, 0]  # not in i's inbox


class Peeking(Law):
    name: ClassVar[str] = "peeking"
    GainsModel: ClassVar[type[Gains]] = PDGains
    control_kernel: ClassVar[object] = staticmethod(peek_control)

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, PDGains)
        return [g.kp, g.kd]
