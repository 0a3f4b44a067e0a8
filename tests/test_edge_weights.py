"""Edge weights are an array the loop owns: a law may change its own in-edges' weights during a
run (Chapter 5's reputation weights), per lane, and the change reaches the next steps."""

from __future__ import annotations

from typing import ClassVar

import numba
import numpy as np
import yaml
from pydantic import Field

from mjsync.controllers import CONTROLLERS, Gains, Law
from mjsync.loop.abi import LAW
from mjsync.runner import Runner
from mjsync.scenario import load
from tests.conftest import SHORT


class FadeGains(Gains):
    t_fade: float = Field(gt=0)


@numba.njit(LAW, cache=True)
def fade_control(t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out):
    """u_i = sum_e a_e (the weights it uses now); from t_fade on, halve them every step."""
    for bb in range(X.shape[0]):
        for i in range(X.shape[1]):
            s = 0.0
            for e in range(eoff[i], eoff[i + 1]):
                s += a[bb, e]
            for c in range(out.shape[2]):
                out[bb, i, c] = s
            if t >= G[bb, i, 0] - 1e-12:
                for e in range(eoff[i], eoff[i + 1]):
                    a[bb, e] *= 0.5


class Fade(Law):
    name: ClassVar[str] = "fade"
    GainsModel: ClassVar[type[Gains]] = FadeGains
    control_kernel: ClassVar[object] = staticmethod(fade_control)


def test_a_law_changes_its_edge_weights_during_a_run(variant, monkeypatch) -> None:
    monkeypatch.setitem(CONTROLLERS, "fade", Fade)
    p = variant(SHORT)
    raw = yaml.safe_load(p.read_text())
    raw["controller"] = {"type": "fade", "gains": {"t_fade": 0.5}}
    p.write_text(yaml.safe_dump(raw))
    loaded = load(p)
    lanes = [{i: FadeGains(t_fade=tf) for i in loaded.followers} for tf in (0.5, 0.2)]
    res = Runner(loaded, lanes=lanes).run()
    degree = np.array([2.0, 2.0, 3.0, 1.0])  # the Fig. 4-3 graph, a_ij = 1
    for r, tf in zip(res, (0.5, 0.2), strict=True):
        k = np.searchsorted(r.t, tf - 1e-12)
        assert np.array_equal(r.u[: k + 1, :, 0], np.broadcast_to(degree, (k + 1, 4)))
        assert np.array_equal(r.u[k + 1, :, 0], degree / 2)  # halved after step k
        assert np.array_equal(r.u[k + 3, :, 0], degree / 8)
