"""The compiled loop: B lanes x N agents, control steps k0..k1, MuJoCo stepped from inside.

One control step (time t = k * dt_control):
    sense       X[b, i, :2m] = q_i, q_i' of every lane b (the plant's coordinate maps)
    record      t, q, q' (true) of every lane; lane 0's qpos at the recording's frame times;
                after control, a law's traced per-edge state and its edge weights
    sense       a sensing law's in-edges sensed this step: x_j - x_i (true) into its inbox
    localize    each agent's own estimate x_hat = x + its error (when the scenario has any:
                localization errors, sensor noise)
    measure     sensors that quantize q or difference it for q' (`mjsync.hardware`): from here
                on X holds what the agent believes, uses and broadcasts
    broadcast   the leaders' and followers' rows enter their senders' history (ring buffers)
    channels    every edge's message is read from its sender's history (channel kernels)
    publish     round 1: the law writes its published fields X[..., 2m:], which travel the same
                channels
    control     u (B, N, m) from own rows and inbox rows only; u recorded
    hooks       after_control (may stop a lane), then per lane: ctrl = u, and per physics step:
                mj_step1, the before_substep hooks (generalized forces), mj_step2 (`sim.split`;
                with RK4, which cannot be split: the hooks, then mj_step); then after_step hooks;
                the actuators' forces of the last physics step recorded (motors only)

Split, the hooks see MuJoCo's kinematics of the state they act on (xmat: the bodies'
orientations, which spares a plant its own sine and cosine); mj_step1 then mj_step2 is mj_step
(MuJoCo's documented split), and no hook reads what mj_step1 computes except xmat.

The kernel returns after the control step in which any lane stopped, so that the driver
(`mjsync.runner`) can turn the stop codes into reasons and drop the lane. Named tuples bundle
the arrays (`mjsync.loop.arrays` documents each); channel groups and hooks are tuples of
(compiled function, its arrays).

These functions are compiled without numba's reference counting (`_nrt=False`): taking an
array out of a tuple would otherwise cost two atomic operations, ~160 ns per channel group and
hook and control step (docs/loop.md). They allocate nothing; the driver owns every array.
"""

from __future__ import annotations

import math

import numba

from mjsync.loop.abi import U8
from mjsync.loop.ffi import (
    AFRC,
    CTRL,
    DATA,
    NBAD,
    QFRC,
    QPOS,
    QVEL,
    XMAT,
    call_mj,
    f8_view,
    load_i32,
)

# ring: [head, count, size] of the followers' history, then the same for the leaders'
HEAD, COUNT, SIZE, LHEAD, LCOUNT, LSIZE = range(6)
# stop rows: [k, stage, hook, code]; stage 1 = after_control, 2 = after_step
AFTER_CONTROL, AFTER_STEP = 1, 2


@numba.njit(cache=True, _nrt=False)
def sense(sim, X, m):
    """X[b, i, :m] = qpos[qadr[i]], X[b, i, m:2m] = qvel[dadr[i]] for every lane b."""
    nq, nv, lanes, qadr, dadr = sim.nq, sim.nv, sim.lanes, sim.qadr, sim.dadr
    M = U8(m)
    for b in range(U8(X.shape[0])):
        qpos = f8_view(lanes[b, QPOS], nq)
        qvel = f8_view(lanes[b, QVEL], nv)
        for i in range(U8(X.shape[1])):
            for c in range(M):
                X[b, i, c] = qpos[U8(qadr[i, c])]
                X[b, i, M + c] = qvel[U8(dadr[i, c])]


@numba.njit(cache=True, _nrt=False)
def localize(X, err, m):
    """X[b, i, :2m] += err[i] (N, 2m) for every lane: each agent's estimate of its own state
    (the seed's x_hat_i = x_i + Delta x_i, x_hat_i' = x_i' + Delta x_i'), what it uses and
    broadcasts."""
    for b in range(X.shape[0]):
        for i in range(X.shape[1]):
            for c in range(2 * m):
                X[b, i, c] += err[i, c]


@numba.njit(cache=True, _nrt=False)
def measure(X, table, prev, k, dt_c, m):
    """What agent i's sensors read of its q, q' (X[b, i, :2m], noise already added), with
    table (N, 2m) = [resolution (0: exact) | 1: q' = (q - q_prev) / dt_c]; prev (B, N, m) the
    last quantized q (written here; q' = 0 at k = 0)."""
    for b in range(X.shape[0]):
        for i in range(X.shape[1]):
            for c in range(m):
                res = table[i, c]
                q = X[b, i, c]
                if res > 0.0:
                    q = math.floor(q / res) * res
                    X[b, i, c] = q
                if table[i, m + c] > 0.0:
                    X[b, i, m + c] = 0.0 if k == 0 else (q - prev[b, i, c]) / dt_c
                prev[b, i, c] = q


@numba.njit(cache=True, _nrt=False)
def sense_neighbours(X, inbox, inbox_t, row0, sensed, eoff, senders, t, m):
    """Where sensed[e] > 0: inbox[b, row0 + e, :m] = x_j - x_i (X the true states), stamped
    t, for edge e (j -> i) of every lane (mjsync.sensing)."""
    N = X.shape[1]
    for i in range(N):
        for e in range(eoff[i], eoff[i + 1]):
            if sensed[e] > 0.0:
                j = senders[e]
                for b in range(X.shape[0]):
                    for c in range(m):
                        inbox[b, row0 + e, c] = X[b, j, c] - X[b, i, c]
                    inbox_t[b, row0 + e] = t


@numba.njit(cache=True, _nrt=False)
def trace_edges(W, row, lane_id, S, a, eoff, trace):
    """W[row, lane, e] = [the law's traced fields of edge e's slot | a_e] for every lane."""
    off, stride, nf = trace[1], trace[2], trace[3]
    for b in range(S.shape[0]):
        lid = lane_id[b]
        for i in range(S.shape[1]):
            for e in range(eoff[i], eoff[i + 1]):
                o = off + (e - eoff[i]) * stride
                for f in range(nf):
                    W[row, lid, e, f] = S[b, i, o + f]
                W[row, lid, e, nf] = a[b, e]


@numba.njit(cache=True, _nrt=False)
def _push(hist, hist_t, ring, h, c, s, rows, t, lo, hi):
    """Advance a ring buffer by one slot and write rows[..., lo:hi] (B, S, F) stamped t."""
    head = (ring[h] + 1) % ring[s]
    ring[h] = head
    ring[c] = min(ring[c] + 1, ring[s])
    hist_t[head] = t
    hd = U8(head)
    for b in range(U8(hist.shape[0])):
        for i in range(U8(hist.shape[1])):
            for f in range(U8(lo), U8(hi)):
                hist[b, i, hd, f] = rows[b, i, f]


@numba.njit(cache=True, _nrt=False)
def _write(hist, ring, h, rows, lo, hi):
    """Write rows[..., lo:hi] into the newest slot (round 1 of the same control step)."""
    hd = U8(ring[h])
    for b in range(U8(hist.shape[0])):
        for i in range(U8(hist.shape[1])):
            for f in range(U8(lo), U8(hi)):
                hist[b, i, hd, f] = rows[b, i, f]


@numba.njit(cache=True, _nrt=False)
def _read(groups, t, kk, lo, hi, hist, hist_t, head, count, senders, out, out_t):
    for g in range(len(groups)):
        fn, edges, params, draws, state = groups[g]
        fn(t, kk, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state, out,
           out_t)  # fmt: skip


@numba.njit(cache=True, _nrt=False)
def communicate_and_control(t, kk, dt_c, m, net, law, chans, lead_row):
    """Broadcast, channels, publish, channels, control: u = law.U (B, N, m) at time t.

    X[..., :2m] must hold the sensed state; lead_row (L, 3m) the leaders' broadcast."""
    (X, inbox, inbox_t, A, eoff, senders, lead, lead_t, Bp, poff, psenders,
     hist, hist_t, lhist, lhist_t, lrows, ring) = net  # fmt: skip
    G, S, U, env = law.G, law.S, law.U, law.env
    fol, pins = chans
    F = X.shape[2]
    for b in range(lrows.shape[0]):
        for li in range(lrows.shape[1]):
            for f in range(lrows.shape[2]):
                lrows[b, li, f] = lead_row[li, f]
    _push(lhist, lhist_t, ring, LHEAD, LCOUNT, LSIZE, lrows, t, 0, lrows.shape[2])
    _push(hist, hist_t, ring, HEAD, COUNT, SIZE, X, t, 0, 2 * m)
    _read(pins, t, kk, 0, lrows.shape[2], lhist, lhist_t, ring[LHEAD], ring[LCOUNT], psenders,
          lead, lead_t)  # fmt: skip
    _read(fol, t, kk, 0, 2 * m, hist, hist_t, ring[HEAD], ring[COUNT], senders, inbox, inbox_t)
    if law.publishes:
        law.publish(t, dt_c, X, inbox, inbox_t, A, eoff, lead, lead_t, Bp, poff, G, S, env, X)
        _write(hist, ring, HEAD, X, 2 * m, F)
        _read(fol, t, kk, 2 * m, F, hist, hist_t, ring[HEAD], ring[COUNT], senders, inbox,
              inbox_t)  # fmt: skip
    law.control(t, dt_c, X, inbox, inbox_t, A, eoff, lead, lead_t, Bp, poff, G, S, env, U)


@numba.njit(cache=True, _nrt=False)
def _hooks(hs, kk, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u):
    """Run hooks in order; (index, code) of the first that stops the lane, else (-1, 0)."""
    for h in range(len(hs)):
        fn, fdata, idata = hs[h]
        code = fn(kk, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata)
        if code != 0:
            return h, code
    return -1, 0


@numba.njit(cache=True, _nrt=False)
def run_chunk(k0, k1, timing, sim, net, law, chans, hooks, rec, leaders, loc, sensing, meas):
    """Control steps k0 .. k1-1 (leaders (k1 - k0, L, 3m): their broadcast at each step; loc
    (k1 - k0, N, 2m): the agents' errors of their own state estimates, or (0, N, 2m): none;
    meas: (table, prev) of `measure`, or a (0, 2m) table: no sensor quantizes or differences;
    sensing (k1 - k0, E) the follower edges sensed at each step, or (0, E): a law that does
    not sense; its rows start after the E channel rows of a law that does not self-delay)
    Returns the next k: k1, or earlier when a lane stopped (rec's stop rows say which)."""
    dt, dt_c, n_sub = timing
    model, step_fn, nq, nv, nu = sim.model, sim.step, sim.nq, sim.nv, sim.nu
    step1, step2, split, nx = sim.step1, sim.step2, sim.split, 9 * sim.nbody
    lanes, lane_id, act = sim.lanes, sim.lane_id, sim.act
    X, U = net.X, law.U
    before, after_control, after_step = hooks
    T, Q, QD, UR, frame_idx, frames = rec.T, rec.Q, rec.QD, rec.U, rec.frame_idx, rec.frames
    UA, n_act = rec.UA, sim.nu
    steps, stop, stopped = rec.steps, rec.stop, rec.stopped
    B, N, m = U.shape
    for b in range(B):
        stopped[b] = False
    for k in range(k0, k1):
        kk = k - k0
        t = k * dt_c
        sense(sim, X, m)
        uk, um = U8(k), U8(m)
        for b in range(U8(B)):  # the true states, before any agent's estimate of its own
            lid = U8(lane_id[b])
            for i in range(U8(N)):
                for c in range(um):
                    Q[uk, lid, i, c] = X[b, i, c]
                    QD[uk, lid, i, c] = X[b, i, um + c]
        if sensing.shape[0] > 0:
            sense_neighbours(X, net.inbox, net.inbox_t, net.inbox.shape[1] - sensing.shape[1],
                             sensing[kk], net.eoff, net.senders, t, m)  # fmt: skip
        if loc.shape[0] > 0:
            localize(X, loc[kk], m)
        if meas[0].shape[0] > 0:
            measure(X, meas[0], meas[1], k, dt_c, m)
        f = frame_idx[k]
        if f >= 0:
            for b in range(B):
                if lane_id[b] == 0:
                    qpos = f8_view(lanes[b, QPOS], nq)
                    for a in range(nq):
                        frames[f, a] = qpos[a]
        communicate_and_control(t, kk, dt_c, m, net, law, chans, leaders[kk])
        T[k] = t
        if rec.trace[0] > 0 and k % rec.trace[0] == 0:
            trace_edges(rec.W, k // rec.trace[0], lane_id, law.S, net.a, net.eoff, rec.trace)
        any_stop = False
        for b in range(B):
            lid = lane_id[b]
            ulid = U8(lid)
            for i in range(U8(N)):
                for c in range(um):
                    UR[uk, ulid, i, c] = U[U8(b), i, c]
            qpos = f8_view(lanes[b, QPOS], nq)
            qvel = f8_view(lanes[b, QVEL], nv)
            qfrc = f8_view(lanes[b, QFRC], nv)
            xmat = f8_view(lanes[b, XMAT], nx)
            h, code = _hooks(after_control, kk, kk * n_sub, t, lid, qpos, qvel, qfrc, xmat,
                             load_i32(lanes[b, NBAD]), U[b])  # fmt: skip
            if code != 0:
                stop[lid, 0], stop[lid, 1], stop[lid, 2], stop[lid, 3] = k, AFTER_CONTROL, h, code
                stopped[b] = True
                any_stop = True
        for b in range(B):
            if stopped[b]:
                continue
            lid = lane_id[b]
            qpos = f8_view(lanes[b, QPOS], nq)
            qvel = f8_view(lanes[b, QVEL], nv)
            qfrc = f8_view(lanes[b, QFRC], nv)
            xmat = f8_view(lanes[b, XMAT], nx)
            ctrl = f8_view(lanes[b, CTRL], nu)
            for i in range(U8(N)):
                for c in range(um):
                    ctrl[U8(act[i, c])] = U[U8(b), i, c]
            for sub in range(n_sub):
                j = kk * n_sub + sub
                if split:
                    call_mj(step1, model, lanes[b, DATA])
                _hooks(before, kk, j, (k * n_sub + sub) * dt, lid, qpos, qvel, qfrc, xmat,
                       load_i32(lanes[b, NBAD]), U[b])  # fmt: skip
                call_mj(step2 if split else step_fn, model, lanes[b, DATA])
                steps[lid] += 1
            if UA.shape[0] > 0:
                afrc = f8_view(lanes[b, AFRC], n_act)
                for i in range(N):
                    for c in range(m):
                        UA[k, lid, i, c] = afrc[act[i, c]]
            h, code = _hooks(after_step, kk, kk * n_sub + n_sub - 1, t, lid, qpos, qvel, qfrc,
                             xmat, load_i32(lanes[b, NBAD]), U[b])  # fmt: skip
            if code != 0:
                stop[lid, 0], stop[lid, 1], stop[lid, 2], stop[lid, 3] = k, AFTER_STEP, h, code
                stopped[b] = True
                any_stop = True
        if any_stop:
            return k + 1
    return k1
