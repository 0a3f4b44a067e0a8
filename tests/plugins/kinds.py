"""A user's plant, channel model, disturbance model and metric, written outside mjsync as a
user package would write them (tests/test_plugin_kinds.py loads them by package.module:Class
and by entry point)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import ClassVar

import numba
import numpy as np
from pydantic import Field

from mjsync.channels import ChannelModel, ChannelSpec
from mjsync.disturbances import DisturbanceModel, DisturbanceParams
from mjsync.loop.abi import CHANNEL
from mjsync.metric_base import Metric
from mjsync.plants import Plant
from mjsync.plants.base import AgentElements, PlantParams
from mjsync.runner import Result


# ------------------------------------------------------------------ a plant
class SliderParams(PlantParams):
    mass: float = Field(2.0, gt=0, allow_inf_nan=False, description="kg")
    damping: float = Field(0.5, ge=0, allow_inf_nan=False, description="N s / m")


class Slider(Plant):
    """A damped block on a rail, m x'' + c x' = u."""

    kind: ClassVar[str] = "slider"
    coords: ClassVar[tuple[str, ...]] = ("x",)
    joints: ClassVar[tuple[str, ...]] = ("x",)
    actuators: ClassVar[tuple[str, ...]] = ("u",)
    Params: ClassVar[type[PlantParams]] = SliderParams
    model_file: ClassVar[str] = str(Path(__file__).with_name("slider.xml"))
    units: ClassVar[tuple[str, ...]] = ("m",)
    effort_units: ClassVar[tuple[str, ...]] = ("N",)

    def default_params(self) -> SliderParams:
        return SliderParams()

    def configure(self, agent: AgentElements, params: PlantParams) -> None:
        assert isinstance(params, SliderParams)
        agent.body("block").mass = params.mass
        agent.joint("x").damping = [params.damping, 0.0, 0.0]  # MuJoCo: a 3-vector


# ------------------------------------------------------------------ a channel model
class HoldSpec(ChannelSpec):
    every: int = Field(2, ge=1, description="control steps between deliveries")


@numba.njit(CHANNEL, cache=True)
def read_held(t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
              out, out_t):  # fmt: skip
    """The newest broadcast on every `every`-th control step (the first always); between
    them the receiver keeps the last one delivered. params (edges, 2): [dt_control, every]."""
    for b in range(out.shape[0]):
        for g in range(edges.shape[0]):
            step = round(t / params[g, 0])
            if step % round(params[g, 1]) == 0:
                e = edges[g]
                s = senders[e]
                for f in range(lo, hi):
                    out[b, e, f] = hist[b, s, head, f]
                out_t[b, e] = hist_t[head]


class Hold(ChannelModel):
    name: ClassVar[str] = "hold"
    Spec: ClassVar[type[ChannelSpec]] = HoldSpec
    kernel: ClassVar[object] = staticmethod(read_held)
    n_params: ClassVar[int] = 2
    description: ClassVar[str] = "the newest message every k-th control step"

    @classmethod
    def example(cls) -> ChannelSpec:
        return HoldSpec(model="tests.plugins.kinds:Hold", every=2)

    @classmethod
    def params(cls, specs: Sequence[ChannelSpec], dt_control: float) -> np.ndarray:
        return np.array([[dt_control, s.every] for s in specs]).reshape(len(specs), 2)  # type: ignore[attr-defined]


# ------------------------------------------------------------------ a disturbance model
class SinesParams(DisturbanceParams):
    amplitude: list[float] = Field(description="per coordinate")
    omega: float = Field(gt=0, description="rad/s")
    random_phase: bool = False


class Sines(DisturbanceModel):
    """amplitude sin(omega t + phi), phi drawn from the follower's stream when asked."""

    name: ClassVar[str] = "sines"
    Params: ClassVar[type[DisturbanceParams]] = SinesParams
    description: ClassVar[str] = "a sinusoid per coordinate"

    def __init__(self, params: DisturbanceParams, m: int, rng: np.random.Generator) -> None:
        super().__init__(params, m, rng)
        assert isinstance(params, SinesParams)
        self.a = np.asarray(params.amplitude, dtype=float)
        self.phi = rng.uniform(0, 2 * np.pi, m) if params.random_phase else np.zeros(m)

    def d(self, t: np.ndarray) -> np.ndarray:
        p = self.params
        assert isinstance(p, SinesParams)
        return self.a * np.sin(p.omega * t[:, None] + self.phi)


class NoiseParams(DisturbanceParams):
    sigma: float = Field(gt=0, description="N, per coordinate and physics step")


class Noise(DisturbanceModel):
    """White noise drawn inside d, step by step: what a run applies must be what it records,
    and the same in every run of the scenario."""

    name: ClassVar[str] = "noise"
    Params: ClassVar[type[DisturbanceParams]] = NoiseParams
    description: ClassVar[str] = "Gaussian noise at every physics step"

    def d(self, t: np.ndarray) -> np.ndarray:
        p = self.params
        assert isinstance(p, NoiseParams)
        return self.rng.normal(0.0, p.sigma, (len(t), self.m))


# ------------------------------------------------------------------ a metric
class WorstRms(Metric):
    name: ClassVar[str] = "worst_rms"
    description: ClassVar[str] = "max over followers and coordinates of the error's RMS"

    def __call__(self, result: Result, window: tuple[float, float]) -> float:
        keep = (result.t >= window[0] - 1e-9) & (result.t <= window[1] + 1e-9)
        e = result.error[keep]
        return float(np.sqrt(np.mean(e**2, axis=0)).max()) if len(e) else float("nan")


class PerCoordinate(Metric):
    name: ClassVar[str] = "per_coordinate"
    description: ClassVar[str] = "per coordinate: max over followers of the error's RMS"
    vector: ClassVar[bool] = True

    def __call__(self, result: Result, window: tuple[float, float]) -> list[float]:
        keep = (result.t >= window[0] - 1e-9) & (result.t <= window[1] + 1e-9)
        return list(np.sqrt(np.mean(result.error[keep] ** 2, axis=0)).max(axis=0))


# ------------------------------------------------------------------ broken on purpose
class Garbage(Metric):
    name: ClassVar[str] = "garbage"

    def __call__(self, result: Result, window: tuple[float, float]) -> float:
        return "abc"  # type: ignore[return-value]


class Raises(Metric):
    name: ClassVar[str] = "raises"

    def __call__(self, result: Result, window: tuple[float, float]) -> float:
        raise RuntimeError("no such data")


class BadWindow(Metric):
    name: ClassVar[str] = "bad_window"
    window: ClassVar[str] = "bogus"


class NoSpec(ChannelModel):
    name: ClassVar[str] = "no_spec"
    kernel: ClassVar[object] = staticmethod(read_held)


class NoD(DisturbanceModel):
    name: ClassVar[str] = "no_d"
