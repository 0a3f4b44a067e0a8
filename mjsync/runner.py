"""The batched run: B lanes of one scenario (a single run is B = 1), every follower of every
lane served by one law, stepped by the compiled loop (`mjsync.loop.kernel`).

Lanes differ only in their followers' gains (a gain sweep); each lane has its own MjData, and
its numbers are bit for bit those of a run of that lane alone (tests/test_runner_lanes.py).
The driver here evaluates what depends on time only (leaders, disturbances) vectorised over
chunks of the control-step grid, hands each chunk to the kernel, and turns the stop codes of the
hooks (`mjsync.loop.hooks`) into `Result.divergence` / `Result.aborted`; a stopped lane's
MjData is no longer stepped and its arrays leave the batch, the others go on.

Physics advances by `dt`; the law runs every `control_every` physics steps and its u is held
(zero-order hold) in between.
"""

from __future__ import annotations

import copy
import dataclasses
import sys
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
from numba import NumbaExperimentalFeatureWarning

from mjsync import sensing
from mjsync.channels import ChannelSpec, get_channel
from mjsync.channels.echo import Echo
from mjsync.controllers import Gains
from mjsync.controllers.base import formation_bias, receivers
from mjsync.expr import ExprError
from mjsync.graph import GraphError
from mjsync.hardware import Actuation, Sensing
from mjsync.loop import kernel as K
from mjsync.loop.actuation import RateLimit
from mjsync.loop.arrays import LawArgs, Net, Rec, Sim, keep_lanes
from mjsync.loop.ffi import LaneMemory, mj_address
from mjsync.loop.hooks import (
    STAGES,
    Disturbance,
    Divergence,
    FiniteControl,
    Hook,
    StateBound,
    StopContext,
)
from mjsync.rng import stream
from mjsync.scenario import Loaded
from mjsync.world import World

__all__ = ["Divergence", "Frames", "LaneGains", "Result", "Runner"]

LaneGains = Mapping[str, Gains]  # one lane: follower -> its gains
CHUNK_BYTES = 8_000_000  # time tables per kernel call (leaders, disturbance)
MAX_CHUNK = 16384  # control steps per kernel call (Ctrl-C is seen between calls)


@dataclass
class Frames:
    """Lane 0 at the recording's display rate: its qpos (poses follow by mj_kinematics)."""

    t: np.ndarray  # (F,)
    qpos: np.ndarray  # (F, nq)
    q_leaders: np.ndarray  # (F, n_leaders, m)


@dataclass
class Result:
    name: str
    agents: list[str]
    leaders: list[str]
    coords: list[str]
    t: np.ndarray  # (T,) control-step times
    q: np.ndarray  # (T, n_agents, m)
    qd: np.ndarray
    u: np.ndarray
    d: np.ndarray  # disturbance at the control-step times
    q_leaders: np.ndarray  # (T, n_leaders, m)
    qd_leaders: np.ndarray
    offsets: np.ndarray  # (n_agents, m) formation offsets q_diL (zeros: synchronization)
    frames: Frames | None
    divergence: Divergence | None
    aborted: str | None
    loop_time_s: float
    steps: int  # physics steps taken
    reference: np.ndarray | None = None  # (T, n_agents, m) what each agent should track, when
    # not the first leader (a containment law: its equilibrium q*)
    links: list[str] = field(default_factory=list)  # "j->i" of the columns of tau, tau_hat
    tau: np.ndarray | None = None  # (T, n_links) each link's delay (None: every link ideal)
    tau_hat: np.ndarray | None = None  # (T, n_links) its receiver's estimate
    failed: str | None = None  # a run-time failure (an expression not finite): when and why
    interrupted: str | None = None  # Ctrl-C: when ("interrupted at t = ... s")
    sensing: np.ndarray | None = None  # (K, 3) [t, receiver, sender] of each sensing event
    # a law's traced per-edge state (`Law.edge_trace`, as the step left it) and the edge
    # weights "a", each (T', E) at the times edge_trace_t (T',), every `record.series_every`
    # control step
    edge_trace: dict[str, np.ndarray] | None = None
    edge_trace_t: np.ndarray | None = None
    # where the law changed its edge weights so that Assumption 5.1 fails: "t = ... s: why"
    graph_checks: list[str] = field(default_factory=list)
    # (T, n_agents, m) the force each coordinate's actuator gave (the last physics step of the
    # control step); None with ideal actuators, where it is u
    u_applied: np.ndarray | None = None

    def of_agents(self, idx: Sequence[int]) -> Result:
        """The same run restricted to the agents `idx` (their arrays; leaders, times kept)."""
        ix = list(idx)

        def pick(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else a[:, ix]

        return dataclasses.replace(
            self, agents=[self.agents[k] for k in ix], q=self.q[:, ix], qd=self.qd[:, ix],
            u=self.u[:, ix], d=self.d[:, ix], offsets=self.offsets[ix],
            reference=pick(self.reference), frames=None, u_applied=pick(self.u_applied),
        )  # fmt: skip

    @property
    def error(self) -> np.ndarray:
        """q_L - q_i + q_diL for every agent (T, n_agents, m), the (formation) tracking error of
        (2-38); the first leader when there are several, or the `reference` when given."""
        ref = self.reference if self.reference is not None else self.q_leaders[:, :1, :]
        e = ref - self.q
        return e + self.offsets if np.any(self.offsets) else e

    def arrays(self, every: int = 1) -> dict[str, np.ndarray]:
        """The time series (every `every`-th control step) and the names, for trajectory.npz."""
        k = slice(None, None, every)
        return (
            {
                "t": self.t[k],
                "q": self.q[k],
                "qd": self.qd[k],
                "u": self.u[k],
                "d": self.d[k],
                "e": self.error[k],
                "q_leaders": self.q_leaders[k],
                "qd_leaders": self.qd_leaders[k],
                "offsets": self.offsets,
                "agents": np.array(self.agents),
                "leaders": np.array(self.leaders),
                "coords": np.array(self.coords),
            }
            | (
                {"tau": self.tau[k], "tau_hat": self.tau_hat[k], "links": np.array(self.links)}
                if self.tau is not None and self.tau_hat is not None
                else {}
            )
            | ({} if self.u_applied is None else {"u_applied": self.u_applied[k]})
        )


def _i64(a: Any) -> np.ndarray:
    """A fresh, writeable, C-contiguous int64 copy (the kernel's signatures take no read-only
    arrays)."""
    return np.array(a, dtype=np.int64, order="C")


def _f64(shape: tuple[int, ...]) -> np.ndarray:
    return np.zeros(shape, dtype=np.float64)


def _touched(shape: int | tuple[int, ...]) -> np.ndarray:
    """Zeros, with every page already written (allocation outside the timed loop)."""
    return np.full(shape, 0.0)


def frame_schedule(n_ctrl: int, dt_control: float, rate_hz: float) -> np.ndarray:
    """(n_ctrl,) frame number at each control step, -1 where none: a frame whenever
    t >= next frame time (1e-9 s tolerance), the next one 1 / rate_hz later."""
    out = np.full(n_ctrl, -1, dtype=np.int64)
    frame_dt, nxt, f = 1.0 / rate_hz, 0.0, 0
    for k in range(n_ctrl):
        if k * dt_control >= nxt - 1e-9:
            out[k] = f
            f += 1
            nxt += frame_dt
    return out


class KernelError(RuntimeError):
    """A compiled law, channel model or hook raised an exception inside the loop."""


class _compiled_calls:
    """Around calls of the kernel: numba reports an exception raised inside a first-class
    function as "unraisable" and goes on (a hook would read as 0, a law leave u as it was);
    here it is caught and raised as a KernelError at the next `check()` (after each chunk) or
    on leaving. Also silenced: numba's "experimental" warning for the first-class functions
    the loop is built on, and a diverging lane's floating-point warnings (the hooks catch its
    numbers)."""

    def __enter__(self) -> _compiled_calls:
        self.caught: list[Any] = []
        self._old = sys.unraisablehook
        sys.unraisablehook = self.caught.append
        self._np = np.errstate(all="ignore")
        self._np.__enter__()
        self._warn = warnings.catch_warnings()
        self._warn.__enter__()
        warnings.simplefilter("ignore", NumbaExperimentalFeatureWarning)
        return self

    def check(self) -> None:
        if self.caught:
            exc = self.caught[0].exc_value
            self.caught.clear()
            raise KernelError(
                f"a compiled function of the loop raised {type(exc).__name__}: {exc}"
            ) from exc

    def __exit__(self, kind: object, value: object, tb: object) -> None:
        self._warn.__exit__(None, None, None)
        self._np.__exit__(None, None, None)
        sys.unraisablehook = self._old
        if kind is None:
            self.check()


class _Channels:
    """The channel groups of one edge set (follower edges and their echoes, or pins): edges
    grouped by model, each group with its links' specs and seeded streams."""

    def __init__(self, dt_control: float, t: np.ndarray) -> None:
        self.dt_control, self.t = dt_control, t  # t: every control step's time
        self.groups: list[tuple[Any, np.ndarray, list[ChannelSpec], list[np.random.Generator]]]
        self.groups = []
        self.links: list[int] = []  # the groups that are links (not echoes)
        self.unused: list[np.ndarray] = []
        self.drawn: list[np.ndarray] = []
        self.delays: list[list[np.ndarray]] = []  # per link group, the delays of the steps run
        self.steps_run = 0

    def add_links(self, specs: Sequence[ChannelSpec], pairs: Sequence[tuple[str, str]],
                  seed: int) -> None:  # fmt: skip
        """Edges 0 .. len(specs)-1, one group per model."""
        by_model: dict[str, list[int]] = {}
        for e, s in enumerate(specs):
            by_model.setdefault(s.model, []).append(e)
        if not by_model:
            by_model["ideal"] = []
        for name, edges in by_model.items():
            rngs = [stream(seed, "channel", *pairs[e]) for e in edges]
            self.links.append(len(self.groups))
            self._add(get_channel(name), edges, [specs[e] for e in edges], rngs)

    def add_echo(self, specs: Sequence[ChannelSpec], first: int) -> None:
        """Edges first .. first+len(specs)-1: the echoes of links with these specs."""
        self._add(Echo, list(range(first, first + len(specs))), list(specs), [])

    def _add(self, model: Any, edges: list[int], specs: list[ChannelSpec], rngs: list) -> None:
        self.groups.append((model, _i64(edges), specs, rngs))
        # draws made for control steps a chunk did not reach (it returned early): the next
        # chunk uses them first, so that the streams do not depend on when lanes stop
        self.unused.append(model.draws(specs, rngs, np.zeros(0)))
        self.delays.append([])

    def history(self) -> int:
        """Ring slots for the groups' largest delay: at most the run's steps + 1 (a read older
        than the first broadcast is the initial state, held, however old)."""
        need = max(
            (model.history_steps(specs, self.dt_control, self.t) for model, _, specs, _ in
             self.groups), default=1,
        )  # fmt: skip
        return min(need, len(self.t) + 1)

    def states(self, B: int) -> list[np.ndarray]:
        return [_f64((B, len(edges), model.n_state)) for model, edges, _, _ in self.groups]

    def _draws(self, g: int, t: np.ndarray) -> np.ndarray:
        """(len(t), edges, n_draws): the unused rows first, then new ones from the streams
        (never more unused rows than steps: a chunk that follows an early return reaches at
        least as far as the one before)."""
        model, _, specs, rngs = self.groups[g]
        rows = self.unused[g]
        if len(rows) < len(t):
            rows = np.concatenate([rows, model.draws(specs, rngs, t[len(rows) :])])
        return np.ascontiguousarray(rows[: len(t)])

    def bundle(self, k0: int, k1: int, states: list[np.ndarray]) -> tuple:
        """The groups as the kernel takes them, with draws for control steps k0 .. k1-1."""
        t = np.arange(k0, k1) * self.dt_control
        self.drawn = [self._draws(g, t) for g in range(len(self.groups))]
        dt = self.dt_control
        return tuple(
            (model.compiled(), edges, model.params(specs, dt), d, st)
            for (model, edges, specs, _), d, st in zip(self.groups, self.drawn, states, strict=True)
        )

    def used(self, steps: int) -> None:
        """The kernel ran `steps` of the steps of the last bundle: keep the rest's draws."""
        for g in self.links:  # the links' delays (an ideal link's are 0: none kept)
            if self.groups[g][0].n_draws:
                self.delays[g].append(self.groups[g][0].delays(self.drawn[g][:steps]))
        self.unused = [d[steps:] for d in self.drawn]
        self.steps_run += steps

    def delayed(self) -> bool:
        """Whether any link is not ideal."""
        return any(self.groups[g][0].name != "ideal" for g in self.links)

    def link_delays(self, n_edges: int) -> np.ndarray:
        """(steps run, n_edges) every link's delay at the steps run."""
        out = np.zeros((self.steps_run, n_edges))
        for g in self.links:
            if self.delays[g]:
                out[:, self.groups[g][1]] = np.concatenate(self.delays[g])
        return out

    def link_estimates(self, n_edges: int, t: np.ndarray) -> np.ndarray:
        """(len(t), n_edges) every link's delay estimate at times t."""
        out = np.zeros((len(t), n_edges))
        for g in self.links:
            model, edges, specs, _ = self.groups[g]
            for e, spec in zip(edges, specs, strict=True):
                out[:, e] = model.estimate_at(spec, t)
        return out


class Runner:
    """Holds the world, one MjData per lane, the law and the network's arrays; runs once."""

    def __init__(
        self,
        loaded: Loaded,
        lanes: Sequence[LaneGains] | None = None,
        hooks: Sequence[Hook] = (),
        trace: bool = True,
    ) -> None:
        self.loaded = L = loaded
        self.trace = trace  # record the law's edge trace (`Result.edge_trace`)
        self.world = World(loaded)
        lanes = [loaded.gains] if lanes is None else list(lanes)
        if not lanes:
            raise ValueError("lanes: at least one")
        self.n_lanes = B = len(lanes)
        g, tspec = L.graph, L.spec.time
        self.m = m = L.plant.m
        self.N = N = len(L.followers)
        self.dt_control = tspec.dt * tspec.control_every
        self.n_ctrl = round(tspec.duration / self.dt_control)
        self.law = L.law()
        gains = [[lane[i] for i in L.followers] for lane in lanes]
        self.datas = [self.world.data] + [copy.copy(self.world.data) for _ in range(B - 1)]
        self.memory = LaneMemory.of(self.world.model, self.datas)
        # the plants' coordinate maps (Plant.read / Plant.actuate), as the kernel applies them
        self.qadr, self.dadr = _i64(self.world.qadr), _i64(self.world.dadr)
        act = _i64(self.world.act)
        model = self.world.model
        split = model.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4
        self._sim = Sim(
            model._address, mj_address("mj_step"), mj_address("mj_step1"), mj_address("mj_step2"),
            split, model.nq, model.nv, model.nu, model.nbody, self.memory.table,
            _i64(np.arange(B)), self.qadr, self.dadr, act,
        )  # fmt: skip
        # the network
        F = 2 * m + self.law.n_published
        FL = 3 * m
        E, P, nL = len(g.senders), len(g.b), len(L.leaders)
        self.E = E
        fol_pairs, pin_pairs = g.links(), g.pin_edges()
        fol_specs, pin_specs = [L.links[p] for p in fol_pairs], [L.links[p] for p in pin_pairs]
        t_all = np.arange(self.n_ctrl) * self.dt_control
        self.fol_channels = _Channels(self.dt_control, t_all)
        self.fol_channels.add_links(fol_specs, fol_pairs, L.spec.seed)
        self.pin_channels = _Channels(self.dt_control, t_all)
        self.pin_channels.add_links(pin_specs, pin_pairs, L.spec.seed)
        senders = g.senders
        if self.law.self_delay:  # inbox rows E + e: edge e's echo, 2E + p: pin p's
            self.fol_channels.add_echo(fol_specs + pin_specs, E)
            senders = np.concatenate([g.senders, receivers(g.eoff), receivers(g.poff)])
        if self.law.senses:  # rows R + e: follower edge e's last sensed x_j - x_i
            senders = np.concatenate([senders, g.senders])
            sn = L.spec.sensing
            assert sn is not None  # the loader asks for it
            self.sensing_events = sensing.schedule(
                g.eoff, g.followers, L.spec.seed, sn.rate_hz, sn.probability,
                self.dt_control, self.n_ctrl,
            )  # fmt: skip
        else:
            self.sensing_events = np.zeros((0, 2), dtype=np.int64)
        H = self.fol_channels.history()
        HL = self.pin_channels.history()
        self._net = Net(
            _f64((B, N, F)), _f64((B, len(senders), F)), _f64((B, len(senders))),
            np.tile(g.a, (B, 1)), _i64(g.eoff), _i64(senders),
            _f64((B, P, FL)), _f64((B, P)),
            np.tile(g.b, (B, 1)), _i64(g.poff), _i64(g.pin_leaders),
            _f64((B, N, H, F)), _f64(H), _f64((B, nL, HL, FL)), _f64(HL), _f64((B, nL, FL)),
            _i64([H - 1, 0, H, HL - 1, 0, HL]),
        )  # fmt: skip
        if self.law.senses:
            self._net.inbox_t[:, len(senders) - E :] = sensing.NEVER
        self._chan_states = (self.fol_channels.states(B), self.pin_channels.states(B))
        publish, control, publishes = self.law.compiled()
        rngs = [stream(L.spec.seed, "controller", i) for i in L.followers]
        self.offsets = np.array([L.offsets[i] for i in L.followers]).reshape(N, m)
        bias = formation_bias(self.offsets, g.a, g.senders, g.eoff, g.b, g.poff)
        self._law = LawArgs(
            publish, control, publishes, self.law.gain_array(gains, bias),
            self.law.initial_state(gains, rngs), _f64((B, N, m)), _i64(self.law.env()),
        )  # fmt: skip
        # hooks: the disturbance first (it sets qfrc_applied), the plant's last (forces that
        # act through its model, e.g. hydrodynamics, read what the others applied); divergence
        # before any other stop
        self.disturbance = Disturbance(
            [L.disturbances.get(i) for i in L.followers], self.dadr, tspec.dt,
            tspec.control_every, names=list(L.followers),
        )  # fmt: skip
        bound = L.spec.divergence.max_abs_state
        body = (
            [L.plant.body_disturbance(self.world, L.body_disturbances, L.spec.seed, tspec.dt,
                                      tspec.control_every)]
            if L.body_disturbances else []
        )  # fmt: skip
        # actuators and sensors (mjsync.hardware): the motors' rate limit shapes ctrl before
        # every physics step; sensor noise joins the localization rows, quantization and
        # differencing are the kernel's `measure`
        act = L.actuation or Actuation.of([None] * N, m)
        sens = L.sensors or Sensing.of([None] * N, m)
        self.actuation = act
        rate = (
            [RateLimit(model, self.datas, self.world.act, act.tau, act.rate_limit, tspec.dt)]
            if act.rate_limited else []
        )  # fmt: skip
        self._noise = (
            sens.noise([stream(L.spec.seed, "sensor", i) for i in L.followers], self.n_ctrl)
            if sens.noisy else None
        )  # fmt: skip
        self._meas = (sens.table() if sens.shaped else np.zeros((0, 2 * m)), _f64((B, N, m)))
        self.hooks: list[Hook] = [
            self.disturbance,
            FiniteControl(),
            StateBound(bound, self.qadr, self.dadr),
            *hooks,
            *body,
            *L.plant.hooks(self.world),
            *rate,
        ]
        self._ran = self._stepped = False

    # -- the arrays as the kernel takes them ---------------------------------------------
    def _chans(self, k0: int, k1: int) -> tuple:
        return (
            self.fol_channels.bundle(k0, k1, self._chan_states[0]),
            self.pin_channels.bundle(k0, k1, self._chan_states[1]),
        )

    def _hooks(self, k0: int, k1: int) -> tuple:
        by_stage: dict[str, list] = {s: [] for s in STAGES}
        for h in self.hooks:
            fdata, idata = h.data(k0, k1)
            by_stage[h.stage].append(
                (h.compiled(), np.ascontiguousarray(fdata, float), _i64(idata))
            )
        return tuple(tuple(by_stage[s]) for s in STAGES)

    def _hooks_of(self, stage: str) -> list[Hook]:
        return [h for h in self.hooks if h.stage == stage]

    def sensing_rows(self, k0: int, k1: int) -> np.ndarray:
        """(k1 - k0, E): 1 where follower edge e is sensed at control step k0 + row; (0, E) for
        a law that does not sense."""
        if not self.law.senses:
            return np.zeros((0, self.E))
        return sensing.table(self.sensing_events, k0, k1, self.E)

    def _sensed_until(self, k: int) -> np.ndarray | None:
        """(K, 3) [t, receiver, sender] of the sensing events before control step k."""
        if not self.law.senses:
            return None
        ev = self.sensing_events[self.sensing_events[:, 0] < k]
        g = self.loaded.graph
        recv = receivers(g.eoff)
        return np.column_stack([ev[:, 0] * self.dt_control, recv[ev[:, 1]], g.senders[ev[:, 1]]])

    def localization_rows(self, ks: np.ndarray) -> np.ndarray:
        """(len(ks), N, 2m): [Delta x_i | Delta x_i'] of every follower at the control steps
        ks, the errors of their estimates of their own state (localization errors plus sensor
        noise); (0, N, 2m) when no follower has any."""
        N, m, loc = self.N, self.m, self.loaded.localization
        if not loc and self._noise is None:
            return np.zeros((0, N, 2 * m))
        t = ks * self.dt_control
        out = np.zeros((len(t), N, 2 * m)) if self._noise is None else self._noise[ks]
        for i, name in enumerate(self.loaded.followers):
            if name in loc:
                try:
                    q, qd, _ = loc[name].sample(t)
                except ExprError as e:
                    raise ExprError(f"agent {name}'s localization error: {e}") from None
                out[:, i, :m] += q
                out[:, i, m:] += qd
        return out

    def leader_rows(self, t: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """(len(t), n_leaders, 3m): [q_L | q_L' | q_L''] of every leader at times t (into
        `out`, C-contiguous, when given)."""
        m = self.m
        if out is None:
            out = np.empty((len(t), len(self.loaded.leaders), 3 * m))
        for li, (name, traj) in enumerate(self.loaded.leaders.items()):
            try:
                parts = traj.sample(t)
            except ExprError as e:
                raise ExprError(f"leader {name}: {e}") from None
            for j, part in enumerate(parts):
                out[:, li, j * m : (j + 1) * m] = part
        return out

    def _keep(self, keep: np.ndarray) -> None:
        """Drop the lanes not in `keep` (bool, current batch) from every batch array."""
        self._sim = keep_lanes(self._sim, keep)
        self._net = keep_lanes(self._net, keep)
        self._law = keep_lanes(self._law, keep)
        self._meas = (self._meas[0], np.ascontiguousarray(self._meas[1][keep]))
        self._chan_states = tuple(
            [np.ascontiguousarray(s[keep]) for s in states] for states in self._chan_states
        )

    # -- one control step, for tests and tools ---------------------------------------------
    def control_step(self, t: float, leaders: np.ndarray | None = None) -> np.ndarray:
        """u (B, N, m) at time t from the lanes' current MjData states (no physics step):
        sense, both communication rounds, the law. `leaders` (n_leaders, 3m) overrides the
        leaders' broadcast. Advances the law's and the channels' state like a loop step, so a
        runner used here does not `run()` afterwards."""
        row = self.leader_rows(np.array([t]))[0] if leaders is None else np.asarray(leaders)
        want = (len(self.loaded.leaders), 3 * self.m)
        if row.shape != want:
            raise ValueError(f"leaders: shape {row.shape}, expected {want}")
        self._stepped = True
        k = round(t / self.dt_control)
        with _compiled_calls():
            K.sense(self._sim, self._net.X, self.m)
            if self.law.senses:
                net = self._net
                K.sense_neighbours(net.X, net.inbox, net.inbox_t, net.inbox.shape[1] - self.E,
                                   self.sensing_rows(k, k + 1)[0], net.eoff, net.senders, t,
                                   self.m)  # fmt: skip
            loc = self.localization_rows(np.array([k]))
            if len(loc):
                K.localize(self._net.X, loc[0], self.m)
            if len(self._meas[0]):
                K.measure(self._net.X, *self._meas, k, self.dt_control, self.m)
            K.communicate_and_control(
                t, 0, self.dt_control, self.m, self._net, self._law, self._chans(k, k + 1),
                np.ascontiguousarray(row),
            )  # fmt: skip
        return self._law.U.copy()

    # -- the run -----------------------------------------------------------------------------
    def run(self, record_frames: bool = False) -> list[Result]:
        """Simulate every lane to the end (or its stop); one Result per lane. Frames of lane 0
        at the scenario's `record.rate_hz` when `record_frames`."""
        if self._ran:
            raise RuntimeError("a Runner runs once: make a new one")
        if self._stepped:
            raise RuntimeError("control_step() advanced this runner's state: make a new one")
        self._ran = True
        L, B, N, m, n = self.loaded, self.n_lanes, self.N, self.m, self.n_ctrl
        nL, nq = len(L.leaders), self.world.model.nq
        # the results' memory is written once here: np.zeros maps it lazily, and the first
        # touch of each page inside the loop cost 0.7 us per control step for 32 ships
        T = _touched(n)
        Q, QD, U = _touched((n, B, N, m)), _touched((n, B, N, m)), _touched((n, B, N, m))
        UA = _touched((0 if self.actuation.ideal else n, B, N, m))
        QL, QDL = _touched((n, nL, m)), _touched((n, nL, m))
        frame_idx = (
            frame_schedule(n, self.dt_control, L.spec.record.rate_hz)
            if record_frames
            else np.full(n, -1, dtype=np.int64)
        )
        frames = _f64((int(frame_idx.max()) + 1 if n else 0, nq))
        steps = np.zeros(B, dtype=np.int64)
        stop = np.full((B, 4), -1, dtype=np.int64)
        W, trace = self._trace_arrays()
        rec = Rec(T, Q, QD, U, UA, frame_idx, frames, steps, stop, np.zeros(B, dtype=np.bool_), W,
                  trace)  # fmt: skip
        timing = (L.spec.time.dt, self.dt_control, L.spec.time.control_every)

        compiled: list[Any] = []  # the kernel's compiled entry point, once typed

        def prepared(k0: int, k1: int) -> tuple[np.ndarray, tuple, np.ndarray]:
            """The leaders' rows, the hooks' tables and the agents' localization errors of
            steps k0..k1-1 (ExprError where an expression is not finite)."""
            t = np.arange(k0, k1) * self.dt_control
            lead = self.leader_rows(t, lead_buf[: k1 - k0])
            return lead, self._hooks(k0, k1), self.localization_rows(np.arange(k0, k1))

        def first_failing(k0: int, k1: int) -> int:
            """The first step of k0..k1-1 whose tables fail (they do for k0..k1-1)."""
            lo, hi = k0, k1  # tables of lo..mid-1 fine or not: bisect on the end
            while hi - lo > 1:
                mid = (lo + hi) // 2
                try:
                    prepared(k0, mid)
                    lo = mid
                except ExprError:
                    hi = mid
            return lo

        def chunk_of(
            k0: int, k1: int, lead: np.ndarray, hooks: tuple | None = None, loc: Any = None
        ) -> int:
            """Control steps k0..k1-1 in the kernel; the next k (earlier if a lane stopped).
            The first call types the arguments (numba's dispatcher: ~2 ms for these nested
            tuples); later calls go to the compiled function directly, their types being the
            same by construction (same tuples, arrays of the same kinds)."""
            hooks = self._hooks(k0, k1) if hooks is None else hooks
            loc = self.localization_rows(np.zeros(0, dtype=np.int64)) if loc is None else loc
            args = (k0, k1, timing, self._sim, self._net, self._law, self._chans(k0, k1),
                    hooks, rec, lead, loc, self.sensing_rows(k0, k1), self._meas)  # fmt: skip
            if not compiled:
                out = K.run_chunk(*args)
                sig = tuple(K.run_chunk.typeof_pyval(a) for a in args)
                compiled.append(K.run_chunk.overloads[sig].entry_point)
                return out
            return compiled[0](*args)

        per_step = 8 * (L.spec.time.control_every * N * m + 3 * nL * m + 1)
        chunk = max(1, min(MAX_CHUNK, CHUNK_BYTES // per_step))
        done = np.full(B, n, dtype=np.int64)
        divergence: list[Divergence | None] = [None] * B
        aborted: list[str | None] = [None] * B
        stages = {1: self._hooks_of("after_control"), 2: self._hooks_of("after_step")}
        k = 0
        failed: str | None = None
        lead_buf = _touched((max(1, min(n, chunk)), nL, 3 * m))
        with _compiled_calls():  # load (or compile, once) the kernel: not the loop's time
            chunk_of(0, 0, self.leader_rows(np.zeros(0)))
        t0 = time.perf_counter()
        interrupted: str | None = None
        try:
            with _compiled_calls() as calls:
                while k < n and len(self._sim.lane_id):
                    k1 = min(n, k + chunk)
                    try:
                        lead, hooks, loc = prepared(k, k1)
                    except ExprError as e:  # a run-time failure: run up to its step, then stop
                        k1 = first_failing(k, k1)
                        failed = f"failed at t = {k1 * self.dt_control:g} s: {e}"
                        if k1 == k:
                            break
                        lead, hooks, loc = prepared(k, k1)
                    k_next = chunk_of(k, k1, lead, hooks, loc)
                    calls.check()
                    self.fol_channels.used(k_next - k)
                    self.pin_channels.used(k_next - k)
                    QL[k:k_next], QDL[k:k_next] = (
                        lead[: k_next - k, :, :m],
                        lead[: k_next - k, :, m : 2 * m],
                    )
                    ids = self._sim.lane_id
                    hit = stop[ids, 0] >= 0
                    for lid in ids[hit]:
                        ks, stage, h, code = (int(v) for v in stop[lid])
                        hook = stages[stage][h]
                        ctx = StopContext(
                            self.datas[lid], U[ks, lid], ks * self.dt_control, self.dt_control,
                            list(L.followers), list(L.plant.coords), self.qadr, self.dadr,
                            L.spec.divergence.max_abs_state,
                        )  # fmt: skip
                        why = hook.reason(code, ctx)
                        if hook.outcome == "diverged":
                            divergence[lid] = why  # type: ignore[assignment]
                        else:
                            aborted[lid] = str(why)
                        done[lid] = ks + 1
                    if hit.any():
                        self._keep(~hit)
                    if failed is not None and k_next < k1:  # a lane stopped first: go on to it
                        failed = None
                    k = k_next
                    if failed is not None:
                        break
        except KeyboardInterrupt:  # steps before k are complete: keep them
            interrupted = f"interrupted at t = {k * self.dt_control:g} s"
            done = np.minimum(done, k)
            np.minimum(steps, k * L.spec.time.control_every, out=steps)
        failures: list[str | None] = [None] * B
        if failed is not None:
            for lid in self._sim.lane_id:  # the lanes still running stop where it failed
                done[lid], failures[lid] = k, failed
        loop_time = time.perf_counter() - t0
        reference = None
        if self.law.containment:
            reference = L.graph.containment_equilibrium(QL[: int(done.max())])
        D = self.disturbance.at_control_steps(int(done.max()))
        links, tau, tau_hat = self._link_delays(T[: int(done.max())])
        fr = None
        if record_frames and len(frames):
            ks = np.flatnonzero((frame_idx >= 0) & (np.arange(n) < done[0]))
            fr = Frames(T[ks], frames[frame_idx[ks]], QL[ks])
        return [
            Result(
                name=L.spec.name,
                agents=list(L.followers),
                leaders=list(L.leaders),
                coords=list(L.plant.coords),
                t=T[: done[b]],
                q=Q[: done[b], b],
                qd=QD[: done[b], b],
                u=U[: done[b], b],
                u_applied=None if len(UA) == 0 else UA[: done[b], b],
                d=D[: done[b]],
                q_leaders=QL[: done[b]],
                qd_leaders=QDL[: done[b]],
                offsets=self.offsets,
                frames=fr if b == 0 else None,
                divergence=divergence[b],
                aborted=aborted[b],
                failed=failures[b],
                interrupted=interrupted,
                sensing=self._sensed_until(int(done[b])),
                loop_time_s=loop_time,
                steps=int(steps[b]),
                reference=None if reference is None else reference[: done[b]],
                links=links,
                tau=None if tau is None else tau[: done[b]],
                tau_hat=None if tau_hat is None else tau_hat[: done[b]],
                **self._traced(W, trace, int(done[b]), b),
            )
            for b in range(B)
        ]

    def _trace_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(W, trace) of `Rec` for the law's `edge_trace` (empty when it traces nothing)."""
        nf = len(self.law.edge_trace)
        if not nf or not self.trace:
            return _f64((0, 0, 0, 0)), _i64([0, 0, 0, 0])
        every = self.loaded.spec.record.series_every(self.dt_control)
        off, stride = self.law.edge_trace_columns(self._law.S.shape[2])
        rows = -(-self.n_ctrl // every)
        return _touched((rows, self.n_lanes, self.E, nf + 1)), _i64([every, off, stride, nf])

    def _traced(self, W: np.ndarray, trace: np.ndarray, done: int, b: int) -> dict[str, Any]:
        """Result fields of lane b's edge trace: its series up to control step `done` and the
        failures of Assumption 5.1 where its edge weights changed."""
        every = int(trace[0])
        if every == 0:
            return {}
        rows = -(-done // every)
        t = np.arange(rows) * every * self.dt_control
        names = (*self.law.edge_trace, "a")
        series = {n: W[:rows, b, :, f] for f, n in enumerate(names)}
        a = series["a"]
        changed = np.flatnonzero(np.any(a[1:] != a[:-1], axis=1)) + 1
        checks = []
        for r in ([0] if rows else []) + changed.tolist():
            try:
                self.loaded.graph.check_assumption_5_1(a[r])
            except GraphError as e:
                checks.append(f"t = {t[r]:g} s: {e}")
        return {"edge_trace": series, "edge_trace_t": t, "graph_checks": checks}

    def _link_delays(self, t: np.ndarray) -> tuple[list[str], Any, Any]:
        """(names "j->i", delays (T, links), estimates (T, links)) of the follower links, then
        the pins, at the control steps run; (names, None, None) when every link is ideal."""
        g = self.loaded.graph
        pairs = g.links() + g.pin_edges()
        names = [f"{j}->{i}" for j, i in pairs]
        chans = (self.fol_channels, self.pin_channels)
        if not any(c.delayed() for c in chans):
            return names, None, None
        E, P = len(g.senders), len(g.b)
        tau = np.concatenate(
            [c.link_delays(n)[: len(t)] for c, n in zip(chans, (E, P), strict=True)], axis=1
        )
        tau_hat = np.concatenate(
            [c.link_estimates(n, t) for c, n in zip(chans, (E, P), strict=True)], axis=1
        )
        return names, tau, tau_hat
