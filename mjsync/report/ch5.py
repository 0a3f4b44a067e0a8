"""`mjsync report ch5`: the seed's Chapter 5 simulation (Sec. 5.6) beside this benchmark's runs:
Table 5-2 (ours beside the seed's), Sec. 5.5's bounds and dwell time, the reputation (5-6) vs
the alternative (5-21), severing (Remark 5.1) vs not, and Figs. 5-2 to 5-6."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from mjsync import __version__
from mjsync.analyze.facts import analyze
from mjsync.job import RunReport
from mjsync.report import Built, Claim, run_packaged, say, value_claim
from mjsync.report.plots import Panel, panel_figure
from mjsync.report.text import (
    columns,
    embedded,
    fmt,
    md_table,
    revision,
    shown,
    this_commit,
    write_markdown,
)

RUNS = {"(5-6)": "ch5_reputation", "(5-21)": "ch5_reputation_alt",
        "(5-6), severing": "ch5_reputation_sever",
        "(5-6), repeated updates": "ch5_reputation_repeated"}  # fmt: skip
SEED_J = {"J_40_60": 4.64, "J_100_120": 8.68, "J_160_180": 4.30}  # Table 5-2
SEED_ALT = 0.107  # (5-21)'s J(160, 180) is 10.7 % larger (Sec. 5.6)
SEED_P = (0.119, 8.28, 2.4)  # p_low, p_up, tau_d (s)
WELL = (("f1", "f2"), ("f2", "f3"), ("f3", "f1"))  # zeta_21, zeta_32, zeta_13: (j, i)
AT = 170.0  # s, where the reputations and weights are compared (steady state after updates)


def _edge(rep: RunReport, j: str, i: str) -> int:
    g = rep.loaded.graph
    return int(np.flatnonzero((g.senders == g.index(j)) & (g.receivers == g.index(i)))[0])


def _at(rep: RunReport, name: str, t: float, j: str, i: str) -> float:
    r = rep.result
    assert r.edge_trace is not None and r.edge_trace_t is not None
    k = min(int(np.searchsorted(r.edge_trace_t, t)), len(r.edge_trace_t) - 1)
    return float(r.edge_trace[name][k, _edge(rep, j, i)])


def _per_receiver(rep: RunReport, name: str, symbol: str) -> list[Panel]:
    """One panel per agent i: its `name` of each neighbour j (symbol_ij)."""
    r, g = rep.result, rep.loaded.graph
    assert r.edge_trace is not None and r.edge_trace_t is not None
    panels = []
    for i, agent in enumerate(g.followers):
        cols = list(range(g.eoff[i], g.eoff[i + 1]))
        labels = [f"{symbol}_{i + 1}{g.senders[e] + 1}" for e in cols]
        panels.append(Panel(f"agent {i + 1} ({agent})", r.edge_trace_t,
                            r.edge_trace[name][:, cols], labels))  # fmt: skip
    return panels


def _fig_errors(rep: RunReport, path: Path) -> Path:
    r = rep.result
    keep = [k for k, a in enumerate(r.agents) if a != "f4"]
    err = np.linalg.norm(r.error[:, keep], axis=2)
    panel = Panel("||x_L - x_i||, agents 1-3 (agent 4 omitted, as the seed does)", r.t, err,
                  [r.agents[k] for k in keep])  # fmt: skip
    return panel_figure(path, [panel], suptitle="Fig. 5-2 (ours): leader-tracking error, (5-6)",
                        ylabel="norm", mark_t=120.0)  # fmt: skip


def _table(reps: dict[str, RunReport]) -> list[list[str]]:
    rows = []
    for name, seed in SEED_J.items():
        w = next(iter(reps.values())).loaded.windows[name]
        ours = [fmt(rep.values[name], 4) for rep in reps.values()]
        rows.append([f"J({w[0]:g}, {w[1]:g})", fmt(seed, 3), *ours])
    for name in ("J_100_120", "J_160_180"):
        seed_ratio = SEED_J[name] / SEED_J["J_40_60"]
        ours = [fmt(rep.values[name] / rep.values["J_40_60"], 3) for rep in reps.values()]
        rows.append([f"{name} / J_40_60", fmt(seed_ratio, 3), *ours])
    return rows


def build(out: Path, sweeps: Path) -> Built:
    """Run the Chapter 5 scenarios, write `out/ch5.md` and `out/ch5/fig5-{2..6}.png`."""
    folder = out / "ch5"
    reps = {label: run_packaged(name) for label, name in RUNS.items()}
    w, alt, sev = reps["(5-6)"], reps["(5-21)"], reps["(5-6), severing"]
    again = reps["(5-6), repeated updates"]
    say("analyze: Sec. 5.5's bounds and dwell time")
    facts = analyze(w.loaded)
    figs = [
        _fig_errors(w, folder / "fig5-2.png"),
        panel_figure(folder / "fig5-3.png", _per_receiver(w, "sigma", "sigma"),
                     suptitle="Fig. 5-3 (ours): trust sigma_ij (5-5)", ylabel="sigma",
                     mark_t=120.0),
        panel_figure(folder / "fig5-4.png", _per_receiver(w, "zeta", "zeta"),
                     suptitle="Fig. 5-4 (ours): reputation zeta_ij (5-6)", ylabel="zeta",
                     mark_t=120.0),
        panel_figure(folder / "fig5-5.png", _per_receiver(w, "a", "a"),
                     suptitle="Fig. 5-5 (ours): edge weights a_ij (5-7)", ylabel="a",
                     mark_t=120.0),
        panel_figure(folder / "fig5-6.png", _per_receiver(alt, "zeta", "zeta'"),
                     suptitle="Fig. 5-6 (ours): reputation zeta'_ij of the alternative (5-21)",
                     ylabel="zeta'", mark_t=120.0),
    ]  # fmt: skip
    rows = _table(reps)
    alt_pct = 100 * (alt.values["J_160_180"] / w.values["J_160_180"] - 1)
    rep_rows = [
        [f"zeta_{i[1:]}{j[1:]} at {AT:g} s", fmt(_at(w, "zeta", AT, j, i), 3),
         fmt(_at(alt, "zeta", AT, j, i), 3)]
        for j, i in WELL
    ] + [
        [f"a_{i[1:]}4 at {AT:g} s", fmt(_at(w, "a", AT, "f4", i), 3),
         fmt(_at(alt, "a", AT, "f4", i), 3)]
        for _, i in WELL
    ]  # fmt: skip
    d = facts.get("dwell_time_s", {})
    p_rows = [
        ["p_low", fmt(SEED_P[0], 3), f"{fmt(facts['p_low'], 4)} (numerical), "
         f"{fmt(facts['p_low_frobenius'], 4)} (Frobenius bound)"],
        ["p_up", fmt(SEED_P[1], 3), f"{fmt(facts['p_up'], 4)} (numerical); Algorithm 5.1 "
         f"{fmt(facts['p_up_algorithm_5_1'].get('p_up'), 4)} (not converged at its cap)"],
        ["tau_d (s)", fmt(SEED_P[2], 2), f"{fmt(d.get('whole'), 3)} (psi = min(lambda, k/4)), "
         f"{fmt(d.get('half'), 3)} (psi = min(lambda, k/4) / 2)"],
    ]  # fmt: skip
    rev = revision(this_commit())
    L, ts = w.loaded, w.loaded.spec.time
    lines = [
        "# Chapter 5, Sec. 5.6: trust and reputation weighted consensus with dwell time",
        "",
        "Written by `mjsync report ch5`: the seed's (Klotz 2015) Table 5-2 and Figs. 5-2 to 5-6",
        "beside this benchmark's runs; assumptions and the causes of the differences are in",
        "docs/reputation.md.",
        "",
        f"- mjsync {__version__}, commit {rev}",
        f"- {len(L.followers)} x {L.plant.kind}, {ts.duration:g} s, dt {ts.dt * 1e3:g} ms, "
        f"control every {ts.control_every} steps, seed {L.spec.seed}; scenarios "
        + ", ".join(f"`{shown(r.loaded.file)}`" for r in reps.values()),
        "",
        "## Table 5-2: J(t1, t2) = sum over agents 1-3 of rms ||x_L - x_i||",
        "",
        *md_table(["cost", "seed", *[f"ours {k}" for k in reps]], rows),
        "",
        "Before the fault our J is the agents' own localization offsets (||Delta x_1|| + "
        "||Delta x_2|| + rms ||Delta x_3|| = 1.41 + 1.41 + 0.87 = 3.69): each agent drives its "
        "estimate, not its true state, to the consensus. The seed's 4.64 is larger than that "
        "floor; we could not find what adds the rest. During the fault agent 4's velocity error "
        "210 cos 7t meets the quadratic terms of (5-1) and shakes agents 2 and 3 by tens of units "
        "(Fig. 5-2): J(100, 120) is five times the seed's. After the weight updates, J(160, 180) "
        f"= {fmt(w.values['J_160_180'], 4)} is the seed's 4.30: the fault multiplies J by "
        f"{fmt(w.values['J_100_120'] / w.values['J_40_60'], 3)} (seed 1.87), and the updates "
        f"bring it back to {fmt(w.values['J_160_180'] / w.values['J_40_60'], 3)} times its value "
        "before (seed 0.93). Each agent updates once, staggered by tau_d (the seed's words); "
        "updating on every turn to the end (last column) drives the weights on agent 4 on down "
        f"and J(160, 180) to {fmt(again.values['J_160_180'], 4)}.",
        "",
        "## (5-6) against the alternative (5-21)",
        "",
        *md_table(["at steady state", "(5-6)", "(5-21)"], rep_rows),
        "",
        f"J(160, 180) with (5-21) is {alt_pct:+.1f} % larger than with (5-6) (the seed: "
        f"{100 * SEED_ALT:+.1f} %). As the seed says, (5-21) lowers the reputations of the "
        "well-localized agents (zeta_21, zeta_32, zeta_13), so the one update leaves more weight "
        "on the faulty agent 4 (docs/reputation.md).",
        "",
        "## Severing (Remark 5.1, beyond the seed)",
        "",
        f"With sigma_T = 0.01, J(160, 180) = {fmt(sev.values['J_160_180'], 4)} against "
        f"{fmt(w.values['J_160_180'], 4)} without: the update cuts agent 4 off where the "
        "reputations left it 0.5-2 % of the weight, and agents 1-3 are back at their own "
        "offsets. Agent 4 distrusts every neighbour too (its own estimate is off), so it "
        "severs them all and drifts "
        f"(final error {fmt(sev.values['final_tracking_error'], 3)}). The run reports the graph "
        "assumption each time the weights break it:",
        "",
        *[f"- {c}" for c in sev.result.graph_checks],
        "",
        "## Sec. 5.5: bounds of the CALE solutions and the dwell time (`mjsync analyze`)",
        "",
        *md_table(["quantity", "seed", "ours"], p_rows),
        "",
        "Reputations in [0.2, 1] through (5-7) on the assumed Fig. 5-1 graph; the scenarios use "
        "the seed's tau_d = 2.4 s, which meets the dwell time of the psi = min(lambda, k/4) "
        "reading (the one the seed evidently used) but not of Sec. 5.4's definition.",
        "",
        *embedded(figs),
        "",
    ]
    md = write_markdown(out / "ch5.md", lines)
    printed = ["ch5: Sec. 5.6, Table 5-2, seed vs ours"]
    printed += columns(["cost", "seed", *[f"ours {k}" for k in reps]], rows)
    printed.append(f"  (5-21) vs (5-6), J(160, 180): {alt_pct:+.1f} % (seed +10.7 %)")
    printed.append("  wrote " + ", ".join(str(f) for f in [md, *figs]))
    return Built([md, *figs], printed, index_claims(w, alt, facts))


def index_claims(w: RunReport, alt: RunReport, facts: dict) -> list[Claim]:
    """Table 5-2, the 10.7 % of Sec. 5.6 and Sec. 5.5's dwell-time numbers (reports/index.md)."""
    v = w.values
    why = {
        "J_40_60": "ours is the agents' own localization offsets, 3.69 (ch5.md)",
        "J_100_120": "agent 4's 210 cos 7t meets (5-1)'s quadratic terms (ch5.md)",
    }
    out = [value_claim("Table 5-2", f"J({a}, {b}) with (5-6)", SEED_J[k], float(v[k]),  # type: ignore[arg-type]
                       note=why.get(k, ""))
           for k, (a, b) in (("J_40_60", (40, 60)), ("J_100_120", (100, 120)),
                             ("J_160_180", (160, 180)))]  # fmt: skip
    j40, j100, j160 = (float(v[k]) for k in ("J_40_60", "J_100_120", "J_160_180"))  # type: ignore[arg-type]
    s40, s100, s160 = SEED_J["J_40_60"], SEED_J["J_100_120"], SEED_J["J_160_180"]
    for claim, seed, ours, holds in (
        ("the fault raises J: J(100, 120) > J(40, 60)", f"{s100:g} > {s40:g}",
         f"{fmt(j100, 4)} > {fmt(j40, 4)}", j100 > j40),
        ("the weight updates lower it: J(160, 180) < J(100, 120)", f"{s160:g} < {s100:g}",
         f"{fmt(j160, 4)} < {fmt(j100, 4)}", j160 < j100),
        ("to below its value before the fault: J(160, 180) < J(40, 60)", f"{s160:g} < {s40:g}",
         f"{fmt(j160, 4)} < {fmt(j40, 4)}", j160 < j40),
    ):  # fmt: skip
        out.append(Claim("Table 5-2", claim, seed, ours, holds))
    for k, what in (("J_100_120", "the fault raises J by"), ("J_160_180", "after the updates")):
        out.append(value_claim("Table 5-2", f"{what}: J / J(40, 60)",
                               SEED_J[k] / SEED_J["J_40_60"], float(v[k]) / float(v["J_40_60"]),  # type: ignore[arg-type]
                               digits=3))  # fmt: skip
    pct = 100 * (float(alt.values["J_160_180"]) / float(v["J_160_180"]) - 1)  # type: ignore[arg-type]
    out.append(Claim("Sec. 5.6", "(5-21) leaves a larger J(160, 180) than (5-6)", "larger",
                     f"{fmt(float(alt.values['J_160_180']), 4)} > {fmt(float(v['J_160_180']), 4)}",  # type: ignore[arg-type]
                     pct > 0))  # fmt: skip
    out.append(value_claim("Sec. 5.6", "(5-21)'s J(160, 180) larger than (5-6)'s by",
                           100 * SEED_ALT, pct, "%", digits=3))  # fmt: skip
    d = facts.get("dwell_time_s", {})
    out += [
        value_claim("Sec. 5.5", "p_low (the CALE solutions' smallest eigenvalue)", SEED_P[0],
                    float(facts["p_low"]), digits=3),
        value_claim("Sec. 5.5", "p_up (their largest)", SEED_P[1], float(facts["p_up"]),
                    digits=3, note="numerical; Algorithm 5.1 does not converge at its cap"),
        value_claim("Sec. 5.5", "the dwell time tau_d", SEED_P[2],
                    float(d.get("whole", math.nan)), "s", digits=3,
                    note="psi = min(lambda, k/4), the reading the seed used; Sec. 5.4's "
                    f"definition gives {fmt(d.get('half'), 3)} s"),
    ]  # fmt: skip
    return out
