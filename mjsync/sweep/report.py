"""A sweep's outcome: status counts, the best feasible sample, `summary.json` and `best.yaml`.

`best.yaml` is the base scenario file with the swept gains of `controller.gains` set to the
best sample's (full precision, so `mjsync run best.yaml` reproduces the sample's metrics
exactly) and a comment header naming the sweep and the sample. Where the base file allows it,
only those numbers are edited in its text, so its comments and layout survive; otherwise (a
swept gain only set per agent or not at all, or a base that `extends:` another file, whose
relative path would not hold in the sweep's folder) the scenario is written out in full from
its data.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from mjsync.scenario import ScenarioError, parse, resolve
from mjsync.sweep.evaluate import STATUSES
from mjsync.sweep.spec import Sweep

Record = dict[str, Any]


def best_of(records: Mapping[int, Record]) -> Record | None:
    """The feasible record of least cost; ties go to the lower id (order-independent)."""
    feasible = [r for r in records.values() if r["feasible"] and isinstance(r["cost"], int | float)]
    return min(feasible, key=lambda r: (r["cost"], r["id"])) if feasible else None


def counts(records: Mapping[int, Record]) -> dict[str, int]:
    c = dict.fromkeys(STATUSES, 0)
    for r in records.values():
        c[r["status"]] = c.get(r["status"], 0) + 1
    return c


def _fmt(v: Any) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if v is None:
        return "null"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def constraint_values(sweep: Sweep, rec: Record) -> list[dict[str, Any]]:
    out = []
    for c in sweep.spec.constraints:
        parts = []
        if c.min is not None:
            parts.append(f">= {c.min}")
        if c.max is not None:
            parts.append(f"<= {c.max}")
        value = (rec.get("metrics") or {}).get(c.metric)
        out.append({"metric": c.metric, "value": value, "bound": " and ".join(parts)})
    return out


def summary(
    sweep: Sweep,
    records: Mapping[int, Record],
    *,
    complete: bool,
    backend: str,
    workers: int,
    ran_now: int,
    wall_s: float,
) -> dict[str, Any]:
    n = len(records)
    c = counts(records)
    best = best_of(records)
    return {
        "sweep": sweep.spec.name,
        "sweep_file": str(sweep.file),
        "base": str(sweep.base_file),
        "controller": sweep.controller,
        "sampler": sweep.spec.sampler,
        "seed": sweep.spec.seed,
        "budget": sweep.budget,
        "samples": n,
        "complete": complete,
        "counts": c,
        "feasible_fraction": (c["ok"] / n) if n else 0.0,
        "cost": sweep.spec.cost,
        "best": None
        if best is None
        else {
            "id": best["id"],
            "gains": best["gains"],
            "cost": best["cost"],
            "metrics": best["metrics"],
            "constraints": constraint_values(sweep, best),
        },
        "this_run": {
            "samples": ran_now,
            "wall_s": wall_s,
            "samples_per_s": ran_now / wall_s if wall_s > 0 else None,
            "backend": backend,
            "workers": workers,
        },
    }


def summary_lines(s: dict[str, Any], files: list[Path]) -> list[str]:
    c = s["counts"]
    n = s["samples"]
    lines = [
        f"sweep {s['sweep']}: {n} of {s['budget']} samples of {s['controller']} gains "
        f"({s['sampler']}, seed {s['seed']}) on {s['base']}"
        + ("" if s["complete"] else "  [INTERRUPTED: rerun with --resume to finish]"),
        "  status   " + " | ".join(f"{k} {c.get(k, 0)}" for k in c),
        f"  feasible {c.get('ok', 0)} / {n} ({100 * s['feasible_fraction']:.1f}%)",
    ]
    b = s["best"]
    if b is None:
        lines.append(
            f"  NO FEASIBLE SAMPLE: none of the {n} samples met the constraints; no best.yaml "
            "(widen the ranges, raise the budget, or check the constraints)"
        )
    else:
        gains = ", ".join(f"{k} = {v:.6g}" for k, v in b["gains"].items())
        lines.append(f"  best     #{b['id']}: {s['cost']} = {b['cost']:.6g}  ({gains})")
        for con in b["constraints"]:
            lines.append(f"           {con['metric']} = {_fmt(con['value'])} ({con['bound']})")
    r = s["this_run"]
    if r["samples"]:
        lines.append(
            f"  ran {r['samples']} samples in {r['wall_s']:.1f} s: "
            f"{r['samples_per_s']:.3g} samples/s ({r['backend']}, {r['workers']} workers)"
        )
    lines.append("  wrote " + ", ".join(str(f) for f in files))
    return lines


# ---------------------------------------------------------------- best.yaml
def _scalar(v: float) -> str:
    """A number as YAML 1.1 reads it back exactly (PyYAML needs a dot before an exponent)."""
    text = yaml.safe_dump(v, default_flow_style=True).strip()
    return text.removesuffix("...").strip()


def _mapping_get(node: yaml.Node, key: str) -> yaml.Node | None:
    if not isinstance(node, yaml.MappingNode):
        return None
    for k, v in node.value:
        if isinstance(k, yaml.ScalarNode) and k.value == key:
            return v
    return None


def _edit_in_place(text: str, gains: Mapping[str, float]) -> str | None:
    """Replace the swept gains' numbers in the base file's text; None where it cannot."""
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return None
    if root is None or _mapping_get(root, "extends") is not None:
        return None  # best.yaml lives elsewhere: write the merged scenario out in full
    ctl = _mapping_get(root, "controller")
    node = _mapping_get(ctl, "gains") if ctl is not None else None
    per_agent = _mapping_get(ctl, "per_agent") if ctl is not None else None
    if node is None or not isinstance(node, yaml.MappingNode):
        return None
    if isinstance(per_agent, yaml.MappingNode):
        for _, row in per_agent.value:
            if not isinstance(row, yaml.MappingNode):
                return None
            if any(isinstance(k, yaml.ScalarNode) and k.value in gains for k, _ in row.value):
                return None  # a per-agent override would hide the best gains
    spans = []
    for name, value in gains.items():
        v = _mapping_get(node, name)
        if not isinstance(v, yaml.ScalarNode):
            return None
        spans.append((v.start_mark.index, v.end_mark.index, _scalar(value)))
    for start, end, new in sorted(spans, reverse=True):
        text = text[:start] + new + text[end:]
    return text


def _rewrite(raw: dict[str, Any], gains: Mapping[str, float]) -> str:
    ctl = raw.setdefault("controller", {})
    ctl["gains"] = {**(ctl.get("gains") or {}), **gains}
    per_agent = ctl.get("per_agent") or {}
    for i in list(per_agent):
        per_agent[i] = {k: v for k, v in per_agent[i].items() if k not in gains}
        if not per_agent[i]:
            del per_agent[i]
    if "per_agent" in ctl and not per_agent:
        del ctl["per_agent"]
    return yaml.safe_dump(raw, sort_keys=False)


def best_yaml(sweep: Sweep, best: Record) -> str:
    """The text of best.yaml (see the module docstring)."""
    gains = dict(best["gains"])
    text = sweep.base_file.read_text()
    body = _edit_in_place(text, gains)
    if body is not None:
        try:  # the edit must mean what it says, else write the data anew
            spec = parse(yaml.safe_load(body), sweep.base_file)
            loaded = resolve(spec, sweep.base_file)
            ok = all(
                all(getattr(g, k) == v for k, v in gains.items()) for g in loaded.gains.values()
            )
        except (ScenarioError, yaml.YAMLError):
            ok = False
        if not ok:
            body = None
    if body is None:
        body = _rewrite(copy.deepcopy(sweep.base_raw), gains)
    shown = ", ".join(f"{k} = {v:.6g}" for k, v in gains.items())
    header = (
        f"# Best feasible sample of gain sweep '{sweep.spec.name}' ({sweep.file}):\n"
        f"# sample {best['id']} of {sweep.budget} ({sweep.spec.sampler}, seed {sweep.spec.seed}),"
        f" {sweep.spec.cost} = {best['cost']:.6g} (minimized)\n"
        f"# gains {shown}\n"
        f"# Written by `mjsync sweep`; otherwise the base scenario {sweep.base_file}.\n"
    )
    return header + body
