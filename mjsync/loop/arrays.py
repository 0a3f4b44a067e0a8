"""The arrays the loop kernel takes, by name (B lanes, N followers, E follower edges, P pin
edges, L leaders, m coordinates, F = 2m + the law's published fields).

The driver (`mjsync.runner`) owns them; `keep_lanes` drops stopped lanes from the arrays that
have the batch axis (`LANE_FIELDS`), the others are the network's and shared by every lane.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np


class Sim(NamedTuple):
    """The lanes' MuJoCo."""

    model: int  # mjModel* address
    step: int  # address of mj_step
    step1: int  # of mj_step1 and mj_step2
    step2: int
    split: bool  # each physics step as mj_step1, the before_substep hooks, mj_step2 (not RK4)
    nq: int
    nv: int
    nu: int
    nbody: int
    lanes: np.ndarray  # (B, 7) int64: each lane's MjData addresses (ffi.LaneMemory columns)
    lane_id: np.ndarray  # (B,) each lane's index in the batch as built
    qadr: np.ndarray  # (N, m) the plants' coordinate maps: qpos addresses
    dadr: np.ndarray  # (N, m) dof addresses
    act: np.ndarray  # (N, m) actuator ids


class Net(NamedTuple):
    """The network: messages, weights, histories."""

    X: np.ndarray  # (B, N, F) each follower's broadcast [q | q' | published]
    inbox: np.ndarray  # (B, E, F) the message received on each follower edge
    inbox_t: np.ndarray  # (B, E) its send time
    a: np.ndarray  # (B, E) edge weights (a law may change its own in-edges')
    eoff: np.ndarray  # (N + 1,) CSR offsets of the follower edges by receiver
    senders: np.ndarray  # (E,) sender of each follower edge
    lead: np.ndarray  # (B, P, 3m) [q_L | q_L' | q_L''] received on each pin edge
    lead_t: np.ndarray  # (B, P)
    b: np.ndarray  # (B, P) pin weights
    poff: np.ndarray  # (N + 1,)
    psenders: np.ndarray  # (P,) leader of each pin edge
    hist: np.ndarray  # (B, N, H, F) the followers' last H broadcasts (a ring)
    hist_t: np.ndarray  # (H,) their stamps
    lhist: np.ndarray  # (B, L, HL, 3m) the leaders'
    lhist_t: np.ndarray  # (HL,)
    lrows: np.ndarray  # (B, L, 3m) the leaders' broadcast this step
    ring: np.ndarray  # (6,) [head, count, size] of hist, then of lhist (kernel.HEAD, ...)


class LawArgs(NamedTuple):
    """The law as the kernel calls it."""

    publish: Any  # abi.Compiled with the LAW signature
    control: Any
    publishes: bool
    G: np.ndarray  # (B, N, n_gains)
    S: np.ndarray  # (B, N, n_state)
    U: np.ndarray  # (B, N, m) the control
    env: np.ndarray  # (n,) int64 addresses of helpers the law calls


class Rec(NamedTuple):
    """What the kernel records, and how lanes stopped."""

    T: np.ndarray  # (n_ctrl,) control-step times
    Q: np.ndarray  # (n_ctrl, B0, N, m), B0 the lanes as built (rows by lane_id)
    QD: np.ndarray
    U: np.ndarray
    # the force each coordinate's actuator gave in the control step's last physics step
    # (n_ctrl, B0, N, m), or (0, B0, N, m): not recorded (ideal actuators: it is U)
    UA: np.ndarray
    frame_idx: np.ndarray  # (n_ctrl,) frame number at each control step, -1: none
    frames: np.ndarray  # (n_frames, nq) lane 0's qpos
    steps: np.ndarray  # (B0,) physics steps taken
    stop: np.ndarray  # (B0, 4) [k, stage, hook, code] of a lane's stop, -1: none
    stopped: np.ndarray  # (B,) bool scratch of the kernel
    # the law's `edge_trace` fields and the weight a of every follower edge, every `every`-th
    # control step: W (n_ctrl / every, B0, E, n_fields + 1); trace [every (0: none), S column
    # of slot 0, columns per slot, n_fields]
    W: np.ndarray
    trace: np.ndarray


LANE_FIELDS: dict[type, tuple[str, ...]] = {
    Sim: ("lanes", "lane_id"),
    Net: ("X", "inbox", "inbox_t", "a", "lead", "lead_t", "b", "hist", "lhist", "lrows"),
    LawArgs: ("G", "S", "U"),
}


def keep_lanes(arrays: Any, keep: np.ndarray) -> Any:
    """`arrays` (a Sim, Net or LawArgs) with only the lanes where `keep` (bool, (B,)) holds."""
    fields = LANE_FIELDS[type(arrays)]
    return arrays._replace(**{f: np.ascontiguousarray(getattr(arrays, f)[keep]) for f in fields})
