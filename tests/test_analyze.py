"""`mjsync analyze`: graph facts, the laws' assumptions and Sec. 5.5's numbers from the file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mjsync.cli import main
from mjsync.paths import scenarios_dir

FIXTURE = Path(__file__).parent / "data" / "unit_coriolis_pd.yaml"
CH5 = scenarios_dir() / "ch5_reputation.yaml"


def test_json_of_the_chapter_5_network(capsys) -> None:
    assert main(["analyze", str(CH5), "--json", "--cap", "20000"]) == 0
    out = json.loads(capsys.readouterr().out)
    g = out["graph"]
    assert (g["followers"], g["edges"], g["directed"], g["pinned"]) == (4, 9, True, ["f1"])
    assert g["strongly_connected"] and g["assumption_5_1"]["holds"]
    assert not g["assumption_2_5"]["holds"] and "undirected" in g["assumption_2_5"]["why"]
    assert out["p_low"] == pytest.approx(0.119, rel=0.05)
    assert out["p_up"] == pytest.approx(8.28, rel=0.05)
    assert out["p_low_frobenius"] <= out["p_low"]
    assert out["p_up_algorithm_5_1"]["converged"] is False
    d = out["dwell_time_s"]
    assert d["whole"] == pytest.approx(2.38, abs=0.01) and d["half"] == pytest.approx(
        4.76, abs=0.01
    )
    # the scenario's tau_d = 2.4 s (the seed's) is the whole reading's, not the half's
    assert out["scenario_dwell_time_s"] == 2.4
    assert out["scenario_dwell_time_meets"] == {"whole": True, "half": False}


def test_lines_and_progress(capsys) -> None:
    assert main(["analyze", str(FIXTURE), "--cap", "20000"]) == 0
    out, err = capsys.readouterr()
    assert "Assumption 5.1: holds" in out and "p_low 0.1188 (numerical)" in out
    assert "dwell time 2.38 s with psi = min(lambda, k/4)" in out
    assert err.count("Algorithm 5.1: mesh of") == 2  # v = 2, 3, then the cap


def test_an_unreached_follower_skips_sec_5_5(variant, capsys) -> None:
    net = {"edges": [["f1", "f2"], ["f3", "f4"]], "pins": {"f1": {"L": 4.0}}}
    p = variant({"network": net})
    assert main(["validate", str(p)]) == 2  # RISE refuses it (Assumption 2.5) ...
    capsys.readouterr()
    q = p.parent / "pd.yaml"  # extends replaces the controller whole
    q.write_text(f"extends: {p.name}\ncontroller:\n  type: delayed_pd\n"
                 "  gains: {k: 1, lam: 1, kappa1: 1}\n")  # fmt: skip
    assert main(["analyze", str(q), "--json"]) == 0  # ... analyze says why
    out = json.loads(capsys.readouterr().out)
    assert out["graph"]["max_real_eig_minus_L_minus_B"] >= 0 and "not Hurwitz" in out["cale"]
