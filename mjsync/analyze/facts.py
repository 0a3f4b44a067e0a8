"""What `mjsync analyze` reports of a scenario: its graph's facts, the assumptions the laws
need, and, for a network that has a pin, Chapter 5's CALE bounds and dwell time
(`mjsync.analyze.cale`). Everything from the file alone; nothing is simulated."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import networkx as nx
import numpy as np

from mjsync.analyze import cale
from mjsync.graph import GraphError
from mjsync.scenario import Loaded


def _holds(check: Callable[[], None]) -> dict[str, Any]:
    try:
        check()
    except GraphError as e:
        return {"holds": False, "why": str(e)}
    return {"holds": True}


def graph_facts(loaded: Loaded) -> dict[str, Any]:
    """Followers, edges, pins, connectivity, Assumptions 2.5, 3.5 and 5.1, and the spectrum
    of -L_F - B (Hurwitz: Lemma 5.1)."""
    g = loaded.graph
    d = nx.DiGraph()
    d.add_nodes_from(range(g.n))
    d.add_edges_from(zip(g.senders.tolist(), g.receivers.tolist(), strict=True))
    strongly = bool(g.n) and nx.is_strongly_connected(d)
    M = cale.network_matrix(_weights(loaded)[None], _pins(loaded))[0]
    eig = np.linalg.eigvals(M)
    return {
        "followers": g.n,
        "edges": len(g.senders),
        "directed": g.directed,
        "pinned": sorted({g.followers[r] for r in g.pin_receivers.tolist()}),
        "strongly_connected": strongly,
        "assumption_2_5": _holds(g.check_assumption_2_5),
        "assumption_3_5": _holds(g.check_assumption_3_5),
        "assumption_5_1": _holds(g.check_assumption_5_1),
        "max_real_eig_minus_L_minus_B": float(eig.real.max()),
    }


def _weights(loaded: Loaded) -> np.ndarray:
    g = loaded.graph
    a = np.zeros((g.n, g.n))
    a[g.receivers, g.senders] = g.a
    return a


def _pins(loaded: Loaded) -> np.ndarray:
    g = loaded.graph
    b = np.zeros(g.n)
    np.add.at(b, g.pin_receivers, g.b)
    return b


def dwell_facts(
    loaded: Loaded, zeta_min: float, cap: int, progress: Callable[..., None] | None = None
) -> dict[str, Any]:
    """Sec. 5.5 for the scenario's graph with reputations in [zeta_min, 1] through (5-7): p_low
    (Frobenius and numerical), p_up (numerical and Algorithm 5.1 up to `cap` networks), and the
    dwell time in both readings of psi when the gains have k and lam."""
    g = loaded.graph
    mask = np.zeros((g.n, g.n), bool)
    mask[g.receivers, g.senders] = True
    b = _pins(loaded)
    ex = cale.numeric_bounds(mask, b, zeta_min)
    a_low = cale.lowest_weight(mask, zeta_min)
    try:
        mesh = cale.algorithm_5_1(mask, b, a_low, cap=cap, progress=progress)
        algo: dict[str, Any] = {
            "p_up": mesh.p_up, "v": mesh.v, "networks": mesh.matrices,
            "converged": mesh.converged, "a": a_low,
        }  # fmt: skip
    except ValueError as e:  # even its coarsest mesh is past the cap
        algo = {"error": str(e), "a": a_low}
    out: dict[str, Any] = {
        "zeta_min": zeta_min,
        "p_low": ex.p_low,
        "p_low_frobenius": cale.frobenius_p_low(int(mask.sum()), g.n, b),
        "p_up": ex.p_up,
        "p_up_algorithm_5_1": algo,
    }
    gains = next(iter(loaded.gains.values()), None)
    k, lam = getattr(gains, "k", None), getattr(gains, "lam", None)
    if isinstance(k, int | float) and isinstance(lam, int | float):
        out["dwell_time_s"] = {
            r: cale.dwell_time(ex.p_low, ex.p_up, float(k), float(lam), r).tau_d
            for r in cale.PSI_READINGS
        }
        chosen = getattr(gains, "dwell_time", None)  # the reputation law's: the network's
        if isinstance(chosen, int | float):  # weight updates at least this far apart
            out["scenario_dwell_time_s"] = float(chosen)
            out["scenario_dwell_time_meets"] = {
                r: float(chosen) >= tau for r, tau in out["dwell_time_s"].items()
            }
    return out


def analyze(
    loaded: Loaded, zeta_min: float = 0.2, cap: int = 300_000, progress: Any = None
) -> dict[str, Any]:
    """The report of `mjsync analyze`: graph facts, and Sec. 5.5 when -L_F - B is Hurwitz."""
    out: dict[str, Any] = {"scenario": loaded.spec.name, "graph": graph_facts(loaded)}
    if out["graph"]["max_real_eig_minus_L_minus_B"] >= 0:
        out["cale"] = "skipped: -L_F - B is not Hurwitz (no pin reaches some follower)"
    elif loaded.graph.n > MAX_CALE_AGENTS:
        out["cale"] = f"skipped: more than {MAX_CALE_AGENTS} followers"
    else:
        out |= dwell_facts(loaded, zeta_min, cap, progress)
    return out


MAX_CALE_AGENTS = 12  # each bound solves tens of thousands of F^2 x F^2 systems
