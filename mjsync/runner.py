"""The simulation loop of docs/DESIGN: sense -> broadcast -> channels -> inbox -> controller ->
actuate + disturbance -> mj_step -> record.

Physics advances by `dt`; the control law runs every `control_every` physics steps and its output
is held (zero-order hold) in between. The disturbance d_i(t) is evaluated at every physics step
and applied as the generalized force -d_i (the seed's M q'' + C q' + F + G + d = u, (2-2)).

Divergence: after every control step the agents' coordinates and velocities must be finite and
within `divergence.max_abs_state`, the control finite, and MuJoCo must not have flagged a bad
acceleration (it would silently reset the state). The loop then stops and `Result.divergence`
tells the time, the agent and why; everything recorded up to then is kept.

Lanes (gain sweeps): `Runner(loaded, lanes=[gains_1, ..., gains_B])` runs B copies of the
scenario that differ only in their followers' gains, side by side in lock step: one MjModel, one
MjData per lane, one controller per follower serving every lane (`controllers.base`, controller
classes with `lanes = True`), the channels carrying (B, m) messages. The leaders and the
disturbance are the same in every lane. A lane that diverges or is aborted stops (its MjData is
no longer stepped) while the others go on; `run_lanes` returns one `Result` per lane, each bit
for bit the `Result` of a single run with that lane's gains (tests/test_runner_lanes.py).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import mujoco
import numpy as np

from mjsync.comms import CHANNEL_MODELS, Fields, Network, freeze, freeze_rows
from mjsync.controllers import CONTROLLERS, Controller, Gains, Inbox
from mjsync.controllers.base import LaneGains, make_inbox
from mjsync.expr import scalar_list_fn
from mjsync.leaders import ExprTrajectory, LeaderTrajectory
from mjsync.rng import stream
from mjsync.scenario import Loaded
from mjsync.world import World

_BADQACC = int(mujoco.mjtWarning.mjWARN_BADQACC)
_LEADER_FIELDS = ("q", "qd", "qdd")

Abort = Callable[[float, np.ndarray], str | None]  # (t, U (agents, m)) -> why stop, or None
# lanes: (t, U (lanes, agents, m)) -> {lane: why it stops}; lanes not named go on
LaneAbort = Callable[[float, np.ndarray], Mapping[int, str]]
LaneGainsSpec = Mapping[str, Gains]  # one lane: follower -> its gains


@dataclass(frozen=True)
class Divergence:
    t: float
    agent: str
    reason: str

    def __str__(self) -> str:
        return f"diverged at t = {self.t:.4f} s: agent {self.agent}: {self.reason}"


@dataclass
class Frames:
    """Body poses at the recording's display rate."""

    t: np.ndarray  # (F,)
    xpos: np.ndarray  # (F, nbody, 3)
    xquat: np.ndarray  # (F, nbody, 4) wxyz
    q_leaders: np.ndarray  # (F, n_leaders, m)


@dataclass
class Result:
    name: str
    agents: list[str]
    leaders: list[str]
    coords: list[str]
    t: np.ndarray  # (N,) control-step times
    q: np.ndarray  # (N, n_agents, m)
    qd: np.ndarray
    u: np.ndarray
    d: np.ndarray  # disturbance at the control-step times
    q_leaders: np.ndarray  # (N, n_leaders, m)
    qd_leaders: np.ndarray
    frames: Frames | None
    divergence: Divergence | None
    aborted: str | None
    loop_time_s: float
    steps: int  # physics steps taken

    @property
    def error(self) -> np.ndarray:
        """q_L - q_i for every agent (N, n_agents, m); the first leader when there are several."""
        return self.q_leaders[:, :1, :] - self.q

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "t": self.t,
            "q": self.q,
            "qd": self.qd,
            "u": self.u,
            "d": self.d,
            "e": self.error,
            "q_leaders": self.q_leaders,
            "qd_leaders": self.qd_leaders,
            "agents": np.array(self.agents),
            "leaders": np.array(self.leaders),
            "coords": np.array(self.coords),
        }


def make_controllers(
    loaded: Loaded, lanes: Sequence[LaneGainsSpec] | None = None
) -> dict[str, Controller]:
    """One controller per follower: with the scenario's gains, or serving `lanes` (each lane:
    follower -> gains) when given (the controller class must declare `lanes = True`)."""
    cls = CONTROLLERS[loaded.spec.controller.type]
    seed = loaded.spec.seed
    if lanes is not None and not cls.lanes:
        raise ValueError(f"controller {cls.name!r} does not serve lanes (lanes = False)")
    out: dict[str, Controller] = {}
    for i in loaded.followers:
        gains: Gains | LaneGains = (
            loaded.gains[i] if lanes is None else LaneGains([lane[i] for lane in lanes])
        )
        out[i] = cls(i, gains, loaded.plant.m, stream(seed, "controller", i))
    return out


def make_network(loaded: Loaded) -> Network:
    model = CHANNEL_MODELS[loaded.spec.comms.default.model]
    return Network(loaded.graph, lambda sender, receiver: model())


Receive = Callable[[float], Fields]  # a channel's receive
_NONE: Mapping[str, Fields] = MappingProxyType({})  # no pinned leader (shared, read-only)


@dataclass(frozen=True, slots=True)
class _Follower:
    """What the loop needs per follower, resolved once: its controller, its incoming channels
    split into neighbours and pinned leaders, and its (static) edge weights."""

    name: str
    controller: Controller
    neighbours: tuple[tuple[str, Receive], ...]  # (j, channel j -> i's receive)
    leaders: tuple[tuple[str, Receive], ...]
    a: dict[str, float]
    b: dict[str, float]

    def inbox(self, t: float, dt: float, q: np.ndarray, qd: np.ndarray) -> Inbox:
        """This follower's inbox now: its own state and what its incoming channels hold."""
        nb = {}
        for j, receive in self.neighbours:
            nb[j] = receive(t)
        ld: Mapping[str, Fields] = _NONE
        if self.leaders:
            ld = {}
            for lead, receive in self.leaders:
                ld[lead] = receive(t)
        return make_inbox(t, dt, q, qd, nb, self.a, ld, self.b)

    def inbox_again(self, t: float, prev: Inbox) -> Inbox:
        """The inbox after round 1, every incoming channel asked again (once). An ideal
        channel hands back the very mapping it handed back for `prev` (its live, read-only
        view of the latest fields); when every channel does, a new inbox would hold exactly
        the objects `prev` holds, so `prev` itself is returned."""
        same = True
        old = prev.neighbours
        nb = {}
        for j, receive in self.neighbours:
            nb[j] = got = receive(t)
            if got is not old.get(j):
                same = False
        ld: Mapping[str, Fields] = _NONE
        if self.leaders:
            old = prev.leaders
            ld = {}
            for lead, receive in self.leaders:
                ld[lead] = got = receive(t)
                if got is not old.get(lead):
                    same = False
        if same:
            return prev
        return make_inbox(t, prev.dt, prev.q, prev.qd, nb, self.a, ld, self.b)


def _zero(t: float) -> float:
    return 0.0


class Runner:
    """Holds the world, the channels and one controller per follower (serving every lane).

    Speed (the loop runs tens of thousands of times in gain sweeps): per-follower lookups
    (controller, incoming channels, weights) are resolved once here; each round-0 message is a
    row of ONE read-only copy of the sensed state, a leader's message the rows of one read-only
    block; only round-1 (published) fields are copied field by field (`comms.freeze`), since a
    controller may publish its own arrays. In a sweep, lanes share the per-step cost of the
    communication and of the controllers' numpy calls.
    """

    def __init__(self, loaded: Loaded, lanes: Sequence[LaneGainsSpec] | None = None) -> None:
        self.loaded = loaded
        self.world = World(loaded)
        self.network = make_network(loaded)
        self.lane_mode = lanes is not None
        self.n_lanes = 1 if lanes is None else len(lanes)
        if self.n_lanes < 1:
            raise ValueError("lanes: at least one")
        self.controllers = make_controllers(loaded, lanes)
        # lane 0 is the world's own MjData; the others start from copies of its initial state
        self.datas = [self.world.data] + [
            copy.copy(self.world.data) for _ in range(self.n_lanes - 1)
        ]
        # Per lane: MjData and the views into its memory the loop uses (valid while it lives).
        self._views = [
            (d, d.qpos, d.qvel, d.qfrc_applied, d.ctrl, d.warning[_BADQACC]) for d in self.datas
        ]
        g = loaded.graph
        self._a = {i: g.neighbours(i) for i in g.followers}
        self._b = {i: g.pins(i) for i in g.followers}
        tspec = loaded.spec.time
        self.dt_control = tspec.dt * tspec.control_every
        # index arrays as intp: numpy's fancy indexing takes a slow path for other int types
        self._qadr = np.stack([s.qadr for s in self.world.agents]).astype(np.intp)
        self._dadr = np.stack([s.dadr for s in self.world.agents]).astype(np.intp)
        self._act = np.stack([s.act for s in self.world.agents]).astype(np.intp)
        self._dist = [loaded.disturbances.get(s.name) for s in self.world.agents]
        # Every disturbance entry as one flat list of scalar evaluators, in the order of
        # qfrc_applied[_dadr] (agents without a disturbance contribute zeros).
        self._dist_fns = tuple(
            f
            for expr, slot in zip(self._dist, self.world.agents, strict=True)
            for f in (
                (e.scalar_fn for e in expr.exprs) if expr is not None else [_zero] * len(slot.dadr)
            )
        )
        self._dist_values = scalar_list_fn(self._dist_fns)
        self._publishes = any(c.publishes for c in self.controllers.values())
        self._followers: list[_Follower] = []
        for i in loaded.followers:
            inc = self.network.incoming(i)
            self._followers.append(
                _Follower(
                    name=i,
                    controller=self.controllers[i],
                    neighbours=tuple((j, inc[j].receive) for j in self._a[i]),
                    leaders=tuple((lead, inc[lead].receive) for lead in self._b[i]),
                    a=self._a[i],
                    b=self._b[i],
                )
            )

    # -- one control step ---------------------------------------------------------------
    def sense(self) -> tuple[np.ndarray, np.ndarray]:
        """The followers' (q, q'): (agents, m) each, or (lanes, agents, m) with lanes."""
        if not self.lane_mode:
            d = self.world.data
            return d.qpos[self._qadr], d.qvel[self._dadr]
        return self._sense_lanes()

    def _sense_lanes(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, q') of every lane, (lanes, agents, m) each: fresh copies."""
        qadr, dadr = self._qadr, self._dadr
        views = self._views
        return np.stack([v[1][qadr] for v in views]), np.stack([v[2][dadr] for v in views])

    def broadcast_leaders(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        qs, qds = [], []
        for name, traj in self.loaded.leaders.items():
            msg = self._leader_message(traj, t)
            self.network.broadcast_frozen(name, t, msg)
            qs.append(msg["q"])
            qds.append(msg["qd"])
        return np.array(qs), np.array(qds)

    @staticmethod
    def _leader_message(traj: LeaderTrajectory, t: float) -> dict[str, np.ndarray]:
        """{"q", "qd", "qdd"} of a leader at t, frozen (for an expression leader: the rows of
        one read-only block, evaluated without intermediate arrays)."""
        if isinstance(traj, ExprTrajectory):
            return freeze_rows(traj.state_values(t), _LEADER_FIELDS)
        st = traj.state(t)
        return freeze({"q": st.q, "qd": st.qd, "qdd": st.qdd})

    def control_step(self, t: float) -> np.ndarray:
        """Communicate and compute every follower's u at time t from the current state:
        (agents, m), or (lanes, agents, m) with lanes.

        Leaders must have broadcast for time t first (`broadcast_leaders`)."""
        Q, QD = self.sense()
        return self._control(t, Q, QD)

    def _control(self, t: float, Q: np.ndarray, QD: np.ndarray) -> np.ndarray:
        """`control_step` from the sensed state (Q, QD), (agents, m) or (lanes, agents, m):
        fresh arrays that this call makes read-only and hands out (views) as the round-0
        messages and the agents' own q, qd; the caller must not write to them afterwards."""
        Q.setflags(write=False)
        QD.setflags(write=False)
        dt = self.dt_control
        net = self.network
        send = net.broadcast_frozen
        fol = self._followers
        own = [(Q[..., k, :], QD[..., k, :]) for k in range(len(fol))]
        for f, (q, qd) in zip(fol, own, strict=True):
            send(f.name, t, {"q": q, "qd": qd})
        inboxes = [f.inbox(t, dt, q, qd) for f, (q, qd) in zip(fol, own, strict=True)]
        if self._publishes:
            for f, inbox in zip(fol, inboxes, strict=True):
                net.broadcast(f.name, t, f.controller.publish(inbox))
            inboxes = [f.inbox_again(t, ib) for f, ib in zip(fol, inboxes, strict=True)]
        us = [f.controller.control(ib) for f, ib in zip(fol, inboxes, strict=True)]
        return np.stack(us, axis=-2)

    def _disturbance(self, t: float) -> list[float]:
        """d_i(t) of every agent, flat in the order of qfrc_applied[_dadr]."""
        try:
            vals = self._dist_values(t)
            s = sum(vals)
            if s - s == 0.0:  # all finite (or a finite sum that overflowed: checked below)
                return vals
        except (ArithmeticError, ValueError):
            pass
        out: list[float] = []  # the slow path: each VectorExpr reports its own failure
        for expr, slot in zip(self._dist, self.world.agents, strict=True):
            out += [0.0] * len(slot.dadr) if expr is None else expr.values(t)
        return out

    # -- the loop -----------------------------------------------------------------------
    def _check(self, t: float, U: np.ndarray, lane: int = 0) -> Divergence | None:
        """Why lane `lane` has diverged at t (U: its (agents, m) control), or None."""
        d = self.datas[lane]
        bound = self.loaded.spec.divergence.max_abs_state
        if d.warning[_BADQACC].number > 0:
            return Divergence(t, self._worst_agent(d), "MuJoCo reported a non-finite acceleration")
        q, qd = d.qpos[self._qadr], d.qvel[self._dadr]
        worst = max(np.abs(q).max(), np.abs(qd).max())
        if worst <= bound and np.isfinite(U).all():  # fast path (a NaN fails the comparison)
            return None
        for k, slot in enumerate(self.world.agents):
            for label, vals in (("u", U[k]), ("q", q[k]), ("qd", qd[k])):
                if not np.all(np.isfinite(vals)):
                    return Divergence(t, slot.name, f"non-finite {label}")
                if label != "u" and np.max(np.abs(vals)) > bound:
                    return Divergence(
                        t, slot.name, f"|{label}| = {np.max(np.abs(vals)):.3g} exceeds {bound:g}"
                    )
        return None

    def _worst_agent(self, d: mujoco.MjData) -> str:
        acc = [np.max(np.abs(d.qacc[s.dadr])) for s in self.world.agents]
        return self.world.agents[int(np.nanargmax(acc))].name if acc else "?"

    def run(self, record_frames: bool = True, abort: Abort | None = None) -> Result:
        """Simulate the whole scenario (no lanes). `abort(t, U)` is asked after every control
        step; a non-None answer stops the run early and is kept in `Result.aborted` (sweeps use
        it to stop a sample as soon as it breaks an effort bound)."""
        if self.lane_mode:
            raise ValueError("this runner has lanes: use run_lanes()")
        lane_abort: LaneAbort | None = None
        if abort is not None:

            def lane_abort(t: float, U: np.ndarray) -> Mapping[int, str]:
                why = abort(t, U[0])
                return {} if why is None else {0: why}

        return self._loop(record_frames, lane_abort)[0]

    def run_lanes(self, abort: LaneAbort | None = None) -> list[Result]:
        """Simulate every lane (no frames); `abort(t, U)` with U (lanes, agents, m) names the
        lanes to stop (only running lanes are asked about). One Result per lane."""
        if not self.lane_mode:
            raise ValueError("this runner has no lanes: use run()")
        return self._loop(False, abort)

    def _loop(self, record_frames: bool, abort: LaneAbort | None) -> list[Result]:
        L = self.loaded
        tspec = L.spec.time
        model = self.world.model
        B = self.n_lanes
        lanes = self.lane_mode
        n_sub = tspec.control_every
        n_ctrl = round(tspec.duration / self.dt_control)
        nA, nL, dim = len(L.followers), len(L.leaders), L.plant.m
        T = np.zeros(n_ctrl)
        Q, QD, U = (np.zeros((n_ctrl, B, nA, dim)) for _ in range(3))
        D = np.zeros((n_ctrl, nA, dim))  # the disturbance is the same in every lane
        QL, QDL = (np.zeros((n_ctrl, nL, dim)) for _ in range(2))
        D_flat = D.reshape(n_ctrl, nA * dim)
        frame_dt = 1.0 / L.spec.record.rate_hz
        ft, fx, fq, fl = [], [], [], []
        next_frame = 0.0
        divergence: list[Divergence | None] = [None] * B
        aborted: list[str | None] = [None] * B
        done = [0] * B  # control steps recorded per lane
        steps = [0] * B  # physics steps per lane
        active = list(range(B))
        views = self._views
        sense = self._sense_lanes
        act = self._act
        dadr_flat = self._dadr.reshape(-1)
        bound = L.spec.divergence.max_abs_state
        leaders = [(name, traj, li) for li, (name, traj) in enumerate(L.leaders.items())]
        send = self.network.broadcast_frozen
        dt_control, dt = self.dt_control, tspec.dt
        step = mujoco.mj_step
        control = self._control
        disturbance = self._disturbance
        d0 = self.datas[0]
        q, qd = sense()  # fresh copies, also checked below
        t0 = time.perf_counter()
        with np.errstate(all="ignore"):  # a diverging lane's numbers are caught, not warned
            for k in range(n_ctrl):
                t = k * dt_control
                QL_k, QDL_k = QL[k], QDL[k]
                for name, traj, li in leaders:
                    msg = self._leader_message(traj, t)
                    send(name, t, msg)
                    QL_k[li] = msg["q"]
                    QDL_k[li] = msg["qd"]
                if record_frames and t >= next_frame - 1e-9:
                    ft.append(t)
                    fx.append(d0.xpos.copy())
                    fq.append(d0.xquat.copy())
                    fl.append(QL_k.copy())
                    next_frame += frame_dt
                U_k = control(t, q, qd) if lanes else control(t, q[0], qd[0])[None]
                T[k] = t
                Q[k] = q
                QD[k] = qd
                U[k] = U_k
                bad_u = ~np.isfinite(U_k).all(axis=(1, 2))
                for b in active:
                    done[b] = k + 1
                if bad_u.any():
                    for b in [b for b in active if bad_u[b]]:
                        divergence[b] = self._check(t, U_k[b], b)
                        active.remove(b)
                for b in active:
                    views[b][4][act] = U_k[b]
                for sub in range(n_sub):
                    vals = disturbance((k * n_sub + sub) * dt)
                    neg = [-v for v in vals]
                    if sub == 0:
                        D_flat[k] = vals
                    for b in active:
                        v = views[b]
                        v[3][dadr_flat] = neg
                        step(model, v[0])
                        steps[b] += 1
                q, qd = sense()
                # fast divergence check (the state is finite and within bound, MuJoCo is happy);
                # anything else goes to _check, which tells why (or clears a false alarm).
                ok = (np.abs(q) <= bound).all(axis=(1, 2)) & (np.abs(qd) <= bound).all(axis=(1, 2))
                for b in list(active):
                    if views[b][5].number > 0 or not ok[b]:
                        why = self._check(t + dt_control, U_k[b], b)
                        if why is not None:
                            divergence[b] = why
                            active.remove(b)
                if abort is not None and active:
                    for b, why in abort(t, U_k).items():
                        if b in active:
                            aborted[b] = why
                            active.remove(b)
                if not active:
                    break
        loop_time = time.perf_counter() - t0
        frames = None
        if record_frames and ft:
            frames = Frames(np.array(ft), np.array(fx), np.array(fq), np.array(fl))
        out = []
        for b in range(B):
            n = done[b]
            out.append(
                Result(
                    name=L.spec.name,
                    agents=list(L.followers),
                    leaders=list(L.leaders),
                    coords=list(L.plant.coords),
                    t=T[:n],
                    q=Q[:n, b],
                    qd=QD[:n, b],
                    u=U[:n, b],
                    d=D[:n],
                    q_leaders=QL[:n],
                    qd_leaders=QDL[:n],
                    frames=frames if b == 0 else None,
                    divergence=divergence[b],
                    aborted=aborted[b],
                    loop_time_s=loop_time,
                    steps=steps[b],
                )
            )
        return out
