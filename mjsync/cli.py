"""The `mjsync` command: run | check | validate | list | schema | check-locality | analyze | view |
sweep | report.

Exit codes: 0 success, 1 a check failed or the simulation diverged, 2 bad input (one line on
stderr naming the file, the key path and the reason; no traceback).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import traceback
from pathlib import Path
from typing import Any

from mjsync import __version__
from mjsync.job import RunReport, run
from mjsync.listing import KINDS, lines
from mjsync.metric_base import MetricError
from mjsync.outputs import json_safe
from mjsync.paths import resolve_scenario
from mjsync.report import CHAPTERS
from mjsync.scenario import Loaded, ScenarioError, load

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_RUN_FAILED, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
LOOPBACK = ("127.0.0.1", "::1", "localhost")


def _fmt(v: object) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.4g}"
    return str(v)


def _load_all(paths: list[str], seed: int | None) -> list[Loaded]:
    return [load(resolve_scenario(p), seed=seed) for p in paths]


def print_report(rep: RunReport) -> None:
    L, r = rep.loaded, rep.result
    ts = L.spec.time
    print(
        f"{L.spec.name}: {len(r.agents)} x {L.plant.kind}, {ts.duration:g} s, "
        f"dt {ts.dt * 1e3:g} ms, control every {ts.control_every}, "
        f"controller {L.spec.controller.type}"
    )
    print(f"  {'metric':<22} {'value':>22}   window [s]")
    for name, value in rep.values.items():
        w = L.windows[name]
        print(f"  {name:<22} {_fmt(value):>22}   [{w[0]:g}, {w[1]:g}]")
    if r.divergence is not None:
        print(f"  DIVERGED: {r.divergence}" + (" (expected)" if rep.expects_divergence else ""))
    if r.failed is not None:
        print(f"  FAILED: {r.failed}")
    if r.interrupted is not None:
        print(f"  INTERRUPTED: {r.interrupted} (the outputs hold the run up to then)")
    if r.graph_checks:  # where the law's weights broke Assumption 5.1
        n = len(r.graph_checks) - 1
        more = f" (and at {n} later weight change{'s' * (n > 1)})" if n else ""
        print(f"  GRAPH: {r.graph_checks[0]}{more}")
    for c in rep.checks:
        print(f"  {'PASS' if c.passed else 'FAIL'} {c.name} = {_fmt(c.value)} (bound {c.bound})")
    sim = r.steps * ts.dt
    rate = sim / r.loop_time_s if r.loop_time_s > 0 else math.inf
    print(f"  loop {r.loop_time_s:.2f} s for {sim:g} s simulated ({rate:.1f}x real time)")


def cmd_run(args: argparse.Namespace) -> int:
    (loaded,) = _load_all([args.scenario], args.seed)
    out = Path(args.out) if args.out else Path("runs") / loaded.spec.name
    rep = run(loaded, out, record=not args.no_record)
    print_report(rep)
    print("  wrote " + ", ".join(str(f) for f in rep.files))
    rrd = next((f for f in rep.files if f.suffix == ".rrd"), None)
    if rrd is not None:
        print(f"  view:  mjsync view {rrd}")
    if rep.result.interrupted is not None:
        return EXIT_INTERRUPTED
    if rep.failure is not None:
        print(f"error: {loaded.file}: {rep.failure}", file=sys.stderr)
        return EXIT_RUN_FAILED
    return EXIT_OK if rep.passed else EXIT_FAIL


def cmd_check(args: argparse.Namespace) -> int:
    loaded_all = _load_all(args.scenarios, args.seed)
    failed, code = [], EXIT_OK
    for loaded in loaded_all:
        out = Path(args.out) / loaded.spec.name if args.out else None
        rep = run(loaded, out, record=False)
        print_report(rep)
        if rep.result.interrupted is not None:
            return EXIT_INTERRUPTED
        if not loaded.spec.checks:
            print(f"  note: {loaded.file} has no checks")
        if rep.failure is not None:
            failed.append(f"{loaded.file}: {rep.failure}")
            code = EXIT_RUN_FAILED
        bad = [
            f"{loaded.file}: check {c.name} = {_fmt(c.value)} violates {c.bound}"
            for c in rep.checks
            if not c.passed
        ]
        failed += bad
        if bad and code == EXIT_OK:
            code = EXIT_FAIL
    for line in failed:
        print(f"FAILED {line}", file=sys.stderr)
    return code


def cmd_validate(args: argparse.Namespace) -> int:
    for loaded in _load_all(args.scenarios, None):
        s = loaded.spec
        print(
            f"{loaded.file}: ok ({s.name}: {len(loaded.followers)} x {s.plant.kind}, "
            f"controller {s.controller.type}, {len(s.checks)} checks)"
        )
    return EXIT_OK


def cmd_list(args: argparse.Namespace) -> int:
    """Controllers, plants, channels, metrics and packaged scenarios, one line each."""
    for line in lines([args.kind] if args.kind else list(KINDS)):
        print(line)
    return EXIT_OK


def cmd_schema(args: argparse.Namespace) -> int:
    """The scenario schema as JSON Schema (docs/scenario.schema.json is this output)."""
    from mjsync.scenario import json_schema

    sys.stdout.write(json_schema())
    return EXIT_OK


def cmd_check_locality(args: argparse.Namespace) -> int:
    """The law of each scenario, on its own network: an agent's state reaches only the u of
    those that hear it (mjsync.locality); exit 1 where it reaches further."""
    from mjsync.locality import check, spread

    bad = 0
    for loaded in _load_all(args.scenarios, None):
        n = len(loaded.followers)
        findings = check(loaded, spread(n, args.agents))
        law = loaded.spec.controller.type
        failed = [f for f in findings if f.outside or f.own_unchanged]
        bad += len(failed)
        for f in failed:
            why = (
                f"reaches {', '.join(f.outside)}, which do not hear it (nor, for a law that "
                "publishes, hear one that does)"
                if f.outside
                else "leaves its own u as it was"
            )
            print(f"FAIL {loaded.spec.name}: {law}: shifting {f.agent}'s state {why}")
        reached = sum(len(f.changed) for f in findings)
        print(
            f"{loaded.file}: {law} on {n} followers, {len(findings)} shifted: "
            + ("NOT local" if failed else "local")
            + f" ({reached} controls changed in all)"
        )
    return EXIT_FAIL if bad else EXIT_OK


def cmd_analyze(args: argparse.Namespace) -> int:
    """Facts checkable from the file alone (mjsync.analyze.facts): one JSON object with --json,
    else a line each; Algorithm 5.1's progress on stderr."""
    from mjsync.analyze.facts import analyze

    (loaded,) = _load_all([args.scenario], None)

    def progress(v: int, p_up: float, radius: float, spacing: float) -> None:
        print(f"  Algorithm 5.1: mesh of {v} points per edge, p_up {p_up:.4g}, ball radius "
              f"{radius:.3g} against spacing {spacing:.3g}", file=sys.stderr)  # fmt: skip

    out = analyze(loaded, zeta_min=args.zeta_min, cap=args.cap, progress=progress)
    if args.json:
        print(json.dumps(json_safe(out)))
        return EXIT_OK
    g = out["graph"]
    print(f"{loaded.file}: {g['followers']} followers, {g['edges']} directed edges "
          f"({'directed' if g['directed'] else 'undirected'} graph), pinned: "
          f"{', '.join(g['pinned']) or 'none'}")  # fmt: skip
    print(f"  strongly connected: {g['strongly_connected']}; max Re eig(-L_F - B) = "
          f"{g['max_real_eig_minus_L_minus_B']:.4g}")  # fmt: skip
    for a in ("2_5", "3_5", "5_1"):
        fact = g[f"assumption_{a}"]
        why = f" ({fact['why']})" if "why" in fact else ""
        print(f"  Assumption {a.replace('_', '.')}: {'holds' if fact['holds'] else 'fails'}{why}")
    if "cale" in out:
        print(f"  Sec. 5.5: {out['cale']}")
        return EXIT_OK
    alg = out["p_up_algorithm_5_1"]
    alg_text = alg.get("error") or (
        f"{alg['p_up']:.4g} at {alg['v']} points per edge"
        + ("" if alg["converged"] else f" (not converged: stopped at the cap of {args.cap:,})")
    )
    print(f"  Sec. 5.5, reputations in [{out['zeta_min']:g}, 1] through (5-7):")
    print(f"    p_low {out['p_low']:.4g} (numerical), {out['p_low_frobenius']:.4g} (Frobenius)")
    print(f"    p_up  {out['p_up']:.4g} (numerical); Algorithm 5.1: {alg_text}")
    if "dwell_time_s" in out:
        d = out["dwell_time_s"]
        print(f"    dwell time {d['whole']:.3g} s with psi = min(lambda, k/4); "
              f"{d['half']:.3g} s with psi = min(lambda, k/4) / 2")  # fmt: skip
    if "scenario_dwell_time_s" in out:
        meets = out["scenario_dwell_time_meets"]
        verdict = "; ".join(f"{'meets' if ok else 'below'} the {r} reading" for r, ok in
                            meets.items())  # fmt: skip
        print(f"    the scenario's dwell time {out['scenario_dwell_time_s']:g} s: {verdict}")
    return EXIT_OK


def cmd_view(args: argparse.Namespace) -> int:
    files = [Path(r) for r in args.recordings]
    for f in files:
        if not f.is_file():
            raise ScenarioError(f, "", "no such recording file")
    rrd = " ".join(str(f) for f in files)
    headless = sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    )
    if headless and not args.web:
        raise ScenarioError(
            files[0], "", f"no display here (DISPLAY is unset): use `mjsync view --web {rrd}`"
        )
    cmd = [sys.executable, "-m", "rerun", *map(str, files), "--bind", args.bind]
    if args.web:
        cmd.insert(3, "--web-viewer")
    if args.bind not in LOOPBACK:
        print(
            f"note: the viewer's servers listen on {args.bind} (gRPC 9876"
            + (", web 9090" if args.web else "")
            + "): anyone who can reach this machine there can read the recording",
            file=sys.stderr,
        )
    return subprocess.call(cmd)


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {n}")
    return n


def _best_text(cost: str, best: dict | None) -> str:
    if best is None:
        return "no feasible sample"
    gains = ", ".join(f"{k} = {v:.6g}" for k, v in best["gains"].items())
    return f"best {cost} {best['cost']:.6g} at {gains}"


def _refine(sweep: Any, out: Path, run_one: Any, points: int, shrink: float) -> int:
    """`mjsync sweep --refine`: the levels of mjsync.sweep.refine, a line per level."""
    from mjsync.sweep.refine import REFINE_FILE, refine
    from mjsync.sweep.report import best_of

    def level(s: Any, folder: Path) -> Any:
        o = run_one(s, folder)
        print(f"  {s.spec.name}: {s.budget} samples, {_best_text(s.spec.cost, best_of(o.records))}")
        return o

    summary = refine(sweep, out, level, points=points, shrink=shrink)
    print(
        f"refined {sweep.spec.name}: {summary['samples']} of {summary['full_grid']} grid points "
        f"in {len(summary['levels'])} levels, {_best_text(sweep.spec.cost, summary['best'])}"
    )
    print(f"  wrote {out / REFINE_FILE}")
    return EXIT_OK


def cmd_sweep(args: argparse.Namespace) -> int:
    """Gain-tuning sweep (the seed's Sec. 2.4 protocol); exit 0 when it finishes, even with no
    feasible sample, 2 for bad input, 130 on Ctrl-C (143 on SIGTERM) after flushing results."""
    import signal

    from mjsync import sweep as sw

    try:
        sweep = sw.load_sweep(args.sweep, budget=args.budget)
        if args.address and args.backend != "ray":
            raise sw.SweepUsageError("--address is for --backend ray")
        if not args.refine and (args.refine_points is not None or args.refine_shrink is not None):
            raise sw.SweepUsageError("--refine-points and --refine-shrink are for --refine")
        if args.refine and args.budget is not None:
            raise sw.SweepUsageError("--refine runs the levels it needs: no --budget")
    except sw.SweepUsageError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.out) if args.out else sw.default_out(sweep)
    workers = args.workers or sw.default_workers()
    got: list[int] = []

    def on_term(signum: int, frame: object) -> None:
        got.append(signum)
        raise KeyboardInterrupt

    prev = signal.signal(signal.SIGTERM, on_term)

    def run_one(s: sw.Sweep, folder: Path) -> sw.Outcome:
        return sw.run_sweep(s, folder, backend=args.backend, workers=workers,
                            address=args.address, resume=args.resume, batch=args.batch)  # fmt: skip

    try:
        if args.refine:
            points = 7 if args.refine_points is None else args.refine_points
            shrink = 3.0 if args.refine_shrink is None else args.refine_shrink
            return _refine(sweep, out, run_one, points, shrink)
        outcome = run_one(sweep, out)
    except sw.SweepUsageError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except sw.Interrupted as e:
        for line in e.outcome.notes:
            print(f"note: {line}", file=sys.stderr)
        for line in sw.summary_lines(e.outcome.summary, e.outcome.files):
            print(line)
        return 128 + (got[0] if got else signal.SIGINT)
    finally:
        signal.signal(signal.SIGTERM, prev)
    for line in outcome.notes:
        print(f"note: {line}", file=sys.stderr)
    for line in sw.summary_lines(outcome.summary, outcome.files):
        print(line)
    if outcome.summary["best"] is None:
        print(
            f"WARNING: sweep {sweep.spec.name}: no feasible sample in {outcome.summary['samples']}",
            file=sys.stderr,
        )
    return EXIT_OK


def cmd_report(args: argparse.Namespace) -> int:
    """Rerun a chapter of the seed and write OUT/<chapter>.md and its figures, or, without a
    chapter, every chapter and OUT/index.md; exit 2 (one line naming the known chapters) for
    an unknown chapter."""
    from mjsync import report
    from mjsync.report.text import this_commit

    extra = [resolve_scenario(p) for p in args.extra or []]
    if args.chapter is None:  # every chapter and the index of the seed's claims
        from mjsync.report import index

        this_commit()
        for line in index.build(Path(args.out), Path(args.sweeps), extra).lines:
            print(line)
        return EXIT_OK
    try:
        chapter = report.get_chapter(args.chapter)
    except report.UnknownChapter as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if extra and not chapter.compares_users:
        known = ", ".join(c.name for c in report.CHAPTERS.values() if c.compares_users)
        print(f"error: --with: {chapter.name} does not compare a user's law (only {known})",
              file=sys.stderr)  # fmt: skip
        return EXIT_BAD_INPUT
    this_commit()  # the checkout as it is before the report writes its files
    built = chapter.build(Path(args.out), Path(args.sweeps), extra)
    for line in built.lines:
        print(line)
    return EXIT_OK


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="mjsync", description="MuJoCo benchmark for decentralized control (Klotz 2015)."
    )
    p.add_argument("--version", action="version", version=f"mjsync {__version__}")
    p.add_argument(
        "--debug", action="store_true", help="with an input error, also print its traceback"
    )
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser(
        "run", help="run a scenario, write metrics.json, trajectory.npz, recording.rrd"
    )
    r.add_argument("scenario", help="scenario YAML, or the name of a packaged scenario")
    r.add_argument("--out", help="output folder (default runs/<name>)")
    r.add_argument("--seed", type=int, help="override the scenario's seed")
    r.add_argument("--no-record", action="store_true", help="skip the Rerun recording")
    r.set_defaults(fn=cmd_run)
    c = sub.add_parser("check", help="run scenarios and evaluate their checks (exit 1 on failure)")
    c.add_argument("scenarios", nargs="+")
    c.add_argument("--seed", type=int)
    c.add_argument("--out", help="also write outputs under OUT/<name>")
    c.set_defaults(fn=cmd_check)
    cl = sub.add_parser(
        "check-locality", help="test that each scenario's law sees only its inbox, on its network"
    )
    cl.add_argument("scenarios", nargs="+")
    cl.add_argument(
        "--agents", type=int, default=8, help="shift at most this many followers (default 8)"
    )
    cl.set_defaults(fn=cmd_check_locality)
    ls = sub.add_parser("list", help="what this install knows: controllers, plants, channels, ...")
    ls.add_argument("kind", nargs="?", choices=KINDS, help="one kind (default: all)")
    ls.set_defaults(fn=cmd_list)
    sc = sub.add_parser(
        "schema", help="the scenario schema as JSON Schema (for editors; docs/scenario.schema.json)"
    )
    sc.set_defaults(fn=cmd_schema)
    v = sub.add_parser("validate", help="validate scenario files without running them")
    v.add_argument("scenarios", nargs="+")
    v.set_defaults(fn=cmd_validate)
    an = sub.add_parser(
        "analyze", help="graph facts, the laws' assumptions and Sec. 5.5's bounds, from the file"
    )
    an.add_argument("scenario", help="scenario YAML, or the name of a packaged scenario")
    an.add_argument("--json", action="store_true", help="one JSON object on stdout")
    an.add_argument("--zeta-min", type=float, default=0.2,
                    help="least reputation assumed (the seed's 0.2)")  # fmt: skip
    an.add_argument("--cap", type=_positive, default=300_000,
                    help="Algorithm 5.1 stops before a mesh of more networks")  # fmt: skip
    an.set_defaults(fn=cmd_analyze)
    w = sub.add_parser("view", help="open a recording in the Rerun viewer")
    w.add_argument("recordings", nargs="+", help="one .rrd, or several to compare side by side")
    w.add_argument("--web", action="store_true", help="serve the web viewer instead")
    w.add_argument(
        "--bind", default="127.0.0.1",
        help="address the viewer's servers listen on (default 127.0.0.1: this machine only)",
    )  # fmt: skip
    w.set_defaults(fn=cmd_view)
    s = sub.add_parser(
        "sweep",
        help="gain-tuning sweep: sample gains, run each, keep the best feasible (seed Sec. 2.4)",
    )
    s.add_argument("sweep", help="sweep YAML (see README, Gain tuning)")
    s.add_argument("--budget", type=_positive, help="samples 0..N-1 (overrides the file's)")
    s.add_argument("--workers", type=_positive, help="parallel workers (default: CPU count)")
    s.add_argument("--backend", choices=("local", "ray"), default="local")
    s.add_argument(
        "--batch",
        type=_positive,
        help="samples per batch, run as lanes of one simulation (default: up to 32, so that "
        "every worker gets at least 4 batches); 1 runs every sample alone (same numbers)",
    )
    s.add_argument("--address", help="Ray cluster to join (--backend ray; default: start one)")
    s.add_argument("--out", help="output folder (default runs/sweeps/<name>)")
    s.add_argument("--resume", action="store_true", help="continue the sweep in --out")
    s.add_argument(
        "--refine", action="store_true",
        help="a grid sweep by successive refinement around the best point (levels in --out)",
    )  # fmt: skip
    s.add_argument("--refine-points", type=int, help="grid points per axis a level (7)")
    s.add_argument("--refine-shrink", type=float, help="box shrink per level (3)")
    s.set_defaults(fn=cmd_sweep)
    rp = sub.add_parser(
        "report",
        help="rerun a chapter of the seed (or all, with OUT/index.md), write OUT/<chapter>.md",
    )
    rp.add_argument(
        "chapter", nargs="?",
        help=f"chapter to report (known: {', '.join(CHAPTERS)}); none: every chapter and "
        "OUT/index.md, the table of the seed's claims",
    )  # fmt: skip
    rp.add_argument("--out", default="reports", help="output folder (default reports/)")
    rp.add_argument(
        "--sweeps",
        default=str(Path("reports") / "sweeps"),
        help="where the gain sweeps' folders are read from (default reports/sweeps/)",
    )
    rp.add_argument(
        "--with", dest="extra", action="append", metavar="SCENARIO",
        help="ch2: a scenario of the same experiment with your law, reported beside the seed's "
        "(repeatable)",
    )  # fmt: skip
    rp.set_defaults(fn=cmd_report)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return int(args.fn(args))
    except ScenarioError as e:
        if args.debug:
            traceback.print_exc()
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except MetricError as e:  # a user's metric failed after the run: a run-time failure
        if args.debug:
            traceback.print_exc()
        print(f"error: {e}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader went away (`mjsync list | head`): no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
