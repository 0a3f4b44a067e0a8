"""The simulation loop of docs/DESIGN: sense -> broadcast -> channels -> inbox -> controller ->
actuate + disturbance -> mj_step -> record.

Physics advances by `dt`; the control law runs every `control_every` physics steps and its output
is held (zero-order hold) in between. The disturbance d_i(t) is evaluated at every physics step
and applied as the generalized force -d_i (the seed's M q'' + C q' + F + G + d = u, (2-2)).

Divergence: after every control step the agents' coordinates and velocities must be finite and
within `divergence.max_abs_state`, the control finite, and MuJoCo must not have flagged a bad
acceleration (it would silently reset the state). The loop then stops and `Result.divergence`
tells the time, the agent and why; everything recorded up to then is kept.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from mjsync.comms import CHANNEL_MODELS, Network
from mjsync.controllers import CONTROLLERS, Controller, Inbox
from mjsync.scenario import Loaded
from mjsync.world import World

_BADQACC = int(mujoco.mjtWarning.mjWARN_BADQACC)

Abort = Callable[[float, np.ndarray], str | None]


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


def make_controllers(loaded: Loaded) -> dict[str, Controller]:
    cls = CONTROLLERS[loaded.spec.controller.type]
    return {i: cls(i, loaded.gains[i], loaded.plant.m) for i in loaded.followers}


def make_network(loaded: Loaded) -> Network:
    model = CHANNEL_MODELS[loaded.spec.comms.default.model]
    return Network(loaded.graph, lambda sender, receiver: model())


class Runner:
    """Holds the world, the channels and one controller per follower."""

    def __init__(self, loaded: Loaded) -> None:
        self.loaded = loaded
        self.world = World(loaded)
        self.network = make_network(loaded)
        self.controllers = make_controllers(loaded)
        g = loaded.graph
        self._a = {i: g.neighbours(i) for i in g.followers}
        self._b = {i: g.pins(i) for i in g.followers}
        tspec = loaded.spec.time
        self.dt_control = tspec.dt * tspec.control_every
        self._qadr = np.stack([s.qadr for s in self.world.agents])
        self._dadr = np.stack([s.dadr for s in self.world.agents])
        self._act = np.stack([s.act for s in self.world.agents])
        self._dist = [loaded.disturbances.get(s.name) for s in self.world.agents]
        self._publishes = any(c.publishes for c in self.controllers.values())

    # -- one control step ---------------------------------------------------------------
    def sense(self) -> tuple[np.ndarray, np.ndarray]:
        d = self.world.data
        return d.qpos[self._qadr], d.qvel[self._dadr]

    def _inbox(self, i: str, t: float, q: np.ndarray, qd: np.ndarray) -> Inbox:
        msgs = self.network.collect(i, t)
        a, b = self._a[i], self._b[i]
        return Inbox(
            t=t,
            dt=self.dt_control,
            q=q,
            qd=qd,
            neighbours={j: msgs[j] for j in a},
            a=a,
            leaders={lead: msgs[lead] for lead in b},
            b=b,
        )

    def broadcast_leaders(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        qs, qds = [], []
        for name, traj in self.loaded.leaders.items():
            st = traj.state(t)
            self.network.broadcast(name, t, {"q": st.q, "qd": st.qd, "qdd": st.qdd})
            qs.append(st.q)
            qds.append(st.qd)
        return np.array(qs), np.array(qds)

    def control_step(self, t: float) -> np.ndarray:
        """Communicate and compute every follower's u at time t from the current state.

        Leaders must have broadcast for time t first (`broadcast_leaders`)."""
        Q, QD = self.sense()
        names = self.loaded.followers
        net = self.network
        for k, i in enumerate(names):
            net.broadcast(i, t, {"q": Q[k], "qd": QD[k]})
        inboxes = [self._inbox(i, t, Q[k], QD[k]) for k, i in enumerate(names)]
        if self._publishes:
            for i, inbox in zip(names, inboxes, strict=True):
                net.broadcast(i, t, self.controllers[i].publish(inbox))
            inboxes = [self._inbox(i, t, Q[k], QD[k]) for k, i in enumerate(names)]
        return np.array(
            [self.controllers[i].control(ib) for i, ib in zip(names, inboxes, strict=True)]
        )

    # -- the loop -----------------------------------------------------------------------
    def _check(self, t: float, U: np.ndarray) -> Divergence | None:
        d = self.world.data
        bound = self.loaded.spec.divergence.max_abs_state
        if d.warning[_BADQACC].number > 0:
            return Divergence(t, self._worst_agent(), "MuJoCo reported a non-finite acceleration")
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

    def _worst_agent(self) -> str:
        d = self.world.data
        acc = [np.max(np.abs(d.qacc[s.dadr])) for s in self.world.agents]
        return self.world.agents[int(np.nanargmax(acc))].name if acc else "?"

    def run(self, record_frames: bool = True, abort: Abort | None = None) -> Result:
        """Simulate the whole scenario. `abort(t, U)` is asked after every control step; a
        non-None answer stops the run early and is kept in `Result.aborted` (sweeps use it to
        stop a sample as soon as it breaks an effort bound)."""
        L = self.loaded
        tspec = L.spec.time
        m, d = self.world.model, self.world.data
        n_sub = tspec.control_every
        n_ctrl = round(tspec.duration / self.dt_control)
        nA, nL, dim = len(L.followers), len(L.leaders), L.plant.m
        T = np.zeros(n_ctrl)
        Q, QD, U, D = (np.zeros((n_ctrl, nA, dim)) for _ in range(4))
        QL, QDL = (np.zeros((n_ctrl, nL, dim)) for _ in range(2))
        frame_dt = 1.0 / L.spec.record.rate_hz
        ft, fx, fq, fl = [], [], [], []
        next_frame = 0.0
        dist = np.zeros((nA, dim))
        divergence = None
        aborted = None
        steps = 0
        done = 0
        t0 = time.perf_counter()
        for k in range(n_ctrl):
            t = k * self.dt_control
            ql, qdl = self.broadcast_leaders(t)
            q, qd = self.sense()
            if record_frames and t >= next_frame - 1e-9:
                ft.append(t)
                fx.append(d.xpos.copy())
                fq.append(d.xquat.copy())
                fl.append(ql)
                next_frame += frame_dt
            U_k = self.control_step(t)
            T[k], Q[k], QD[k], U[k], QL[k], QDL[k] = t, q, qd, U_k, ql, qdl
            done = k + 1
            if not np.all(np.isfinite(U_k)):
                divergence = self._check(t, U_k)
                break
            d.ctrl[self._act] = U_k
            for s in range(n_sub):
                ts = (k * n_sub + s) * tspec.dt
                for a, expr in enumerate(self._dist):
                    if expr is not None:
                        dist[a] = expr.value(ts)
                d.qfrc_applied[self._dadr] = -dist
                if s == 0:
                    D[k] = dist
                mujoco.mj_step(m, d)
                steps += 1
            divergence = self._check(t + self.dt_control, U_k)
            if divergence is not None:
                break
            if abort is not None:
                aborted = abort(t, U_k)
                if aborted is not None:
                    break
        loop_time = time.perf_counter() - t0
        frames = None
        if record_frames and ft:
            frames = Frames(np.array(ft), np.array(fx), np.array(fq), np.array(fl))
        return Result(
            name=L.spec.name,
            agents=list(L.followers),
            leaders=list(L.leaders),
            coords=list(L.plant.coords),
            t=T[:done],
            q=Q[:done],
            qd=QD[:done],
            u=U[:done],
            d=D[:done],
            q_leaders=QL[:done],
            qd_leaders=QDL[:done],
            frames=frames,
            divergence=divergence,
            aborted=aborted,
            loop_time_s=loop_time,
            steps=steps,
        )
