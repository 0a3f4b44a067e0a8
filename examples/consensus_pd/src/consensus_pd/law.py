"""A plain consensus PD law written outside mjsync: u_i = kp e1_i + kd e1_i', e1 the seed's
(2-5) from i's own row, its inbox and its pins. Installed, it is the controller "consensus_pd"
(the entry point in pyproject.toml); uninstalled, `consensus_pd.law:ConsensusPD` names it."""

from __future__ import annotations

from typing import ClassVar

import numba
from pydantic import Field

from mjsync.controllers import Gains, Law
from mjsync.controllers.base import consensus_pair_at
from mjsync.loop.abi import LAW


class PDGains(Gains):
    kp: float = Field(gt=0, description="N m / rad on e1")
    kd: float = Field(ge=0, description="N m s / rad on e1'")


@numba.njit(LAW, cache=True)
def pd_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    m = lead.shape[2] // 3
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            for c in range(m):
                e1, e1d = consensus_pair_at(bb, i, c, X, inbox, a, eoff, lead, b, poff, m)
                out[bb, i, c] = G[bb, i, 0] * e1 + G[bb, i, 1] * e1d


class ConsensusPD(Law):
    name: ClassVar[str] = "consensus_pd"
    GainsModel: ClassVar[type[Gains]] = PDGains
    description: ClassVar[str] = "consensus PD on (2-5): u = kp e1 + kd e1'"
    control_kernel: ClassVar[object] = staticmethod(pd_control)

    def gain_row(self, g: Gains) -> list[float]:
        assert isinstance(g, PDGains)
        return [g.kp, g.kd]

    def n_state(self, gains) -> int:  # type: ignore[no-untyped-def]
        return 1
