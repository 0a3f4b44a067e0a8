"""Run one scenario end to end: simulate, measure, check, write the outputs."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from mjsync import metrics as met
from mjsync.outputs import write_json, write_npz, write_recording
from mjsync.runner import Result, Runner
from mjsync.scenario import Loaded


@dataclass
class RunReport:
    loaded: Loaded
    result: Result
    values: dict[str, object]
    checks: list[met.CheckResult]
    wall_time_s: float
    files: list[Path] = field(default_factory=list)

    @property
    def diverged(self) -> bool:
        return self.result.divergence is not None

    @property
    def expects_divergence(self) -> bool:
        """A check on `diverged_at`: the scenario shows an instability."""
        return any(c.metric == "diverged_at" for c in self.loaded.spec.checks)

    @property
    def failed(self) -> bool:
        """The run diverged where no check expected it, or failed at run time (exit 3)."""
        return (self.diverged and not self.expects_divergence) or self.result.failed is not None

    @property
    def failure(self) -> str | None:
        """Why the run failed (its run-time failure, else its divergence), when it did."""
        if not self.failed:
            return None
        return self.result.failed or str(self.result.divergence)

    @property
    def passed(self) -> bool:
        return not self.failed and all(c.passed for c in self.checks)

    def metrics_json(self) -> dict[str, object]:
        r = self.result
        return {
            "scenario": self.loaded.spec.name,
            "seed": self.loaded.spec.seed,
            **self.values,
            "windows": {k: list(v) for k, v in self.loaded.windows.items()},
            "diverged": self.diverged,
            "divergence": None
            if r.divergence is None
            else {"t": r.divergence.t, "agent": r.divergence.agent, "reason": r.divergence.reason},
            "aborted": r.aborted,
            "failed": r.failed,
            "interrupted": r.interrupted,
            "partial": any(
                x is not None for x in (r.divergence, r.aborted, r.failed, r.interrupted)
            ),
            "wall_time_s": self.wall_time_s,
            "loop_time_s": r.loop_time_s,
            "steps": r.steps,
            "sim_time_s": r.steps * self.loaded.spec.time.dt,
            "checks": [c.as_dict() for c in self.checks],
            "passed": self.passed,
        } | ({"graph_checks": r.graph_checks} if r.edge_trace is not None else {})


def run(loaded: Loaded, out: Path | None, record: bool = True) -> RunReport:
    """Simulate `loaded`; write metrics.json, trajectory.npz (and recording.rrd) into `out`."""
    t0 = time.perf_counter()
    runner = Runner(loaded)
    result = runner.run(record_frames=record and out is not None)[0]
    values = met.compute(
        result, loaded.windows, loaded.plant, runner.world, loaded.graph, loaded.instances
    )
    checks = [met.evaluate(c, values) for c in loaded.spec.checks]
    report = RunReport(loaded, result, values, checks, wall_time_s=0.0)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_npz(out / "trajectory.npz", result.arrays(loaded.spec.record.every))
        report.files.append(out / "trajectory.npz")
        if record and result.frames is not None:
            write_recording(out / "recording.rrd", runner, result)
            report.files.append(out / "recording.rrd")
    report.wall_time_s = time.perf_counter() - t0
    if out is not None:
        write_json(out / "metrics.json", report.metrics_json())
        report.files.insert(0, out / "metrics.json")
    return report
