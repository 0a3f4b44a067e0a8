"""The compiled interfaces of the loop: every law, channel model and hook is a numba function
with one of these signatures, handed to the loop kernel as a first-class function.

Shapes (B lanes, N followers, E follower edges, P pin edges, L leaders, m coordinates):

LAW (t, dt, X, inbox, inbox_t, a, eoff, lead, lead_t, b, poff, G, S, env, out) -> None
    X (B, N, F) own broadcasts [q | qd | published], inbox (B, E, F) messages received on the
    follower edges (edges of receiver i: eoff[i]:eoff[i+1], senders ascending), inbox_t (B, E)
    the times of the states they carry (a `Law.self_delay` law's inbox has 2E + P rows: then
    the echo of each follower edge and of each pin, the receiver's own broadcast at its delay
    estimate of that link), a (B, E) edge weights a_e; lead (B, P, 3m) [q_L | q_L' | q_L''] on the
    pin edges (poff like eoff), lead_t (B, P), b (B, P) pin weights; G (B, N, n_gains) gains,
    S (B, N, n_state) the law's own state; env (n,) int64 addresses of compiled helpers the
    law calls (e.g. numpy's own tanh loop, `Law.env`); out: X itself for `publish`, u (B, N, m)
    for `control`. A law may change its own in-edges' weights a and b (they are the loop's).

CHANNEL (t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
         out, out_t) -> None
    Fill out[:, e, lo:hi] and out_t[:, e] for every edge e in `edges` from the senders' history
    hist (B, S, H, F) (ring buffer: slot `head` is the newest, `count` slots valid, stamps
    hist_t (H,)); senders (E,) the sender of every edge; params (len(edges), n_params);
    draws (K, len(edges), n_draws) this chunk's per-step numbers of the links (random draws,
    delays; row k: this control step); state (B, len(edges), n_state).

HOOK (k, j, t, lane, qpos, qvel, qfrc, xmat, nbad, u, fdata, idata) -> int64
    k control step and j physics step within the chunk, t the time, lane the lane's index in
    the batch as built (stable when stopped lanes are dropped), qpos/qvel/qfrc the lane's MjData
    arrays, xmat (nbody * 9,) its bodies' orientations (row-major 3x3; those of this qpos in a
    before_substep hook of a model the kernel split-steps, i.e. any but RK4's; otherwise of
    the previous physics step's start), nbad its count of MuJoCo bad-acceleration warnings,
    u (N, m) the lane's control,
    fdata (rows, cols) / idata (n,) the hook's own data. Returns 0 to go on, a code > 0 to
    stop the lane (read after the law and after the physics steps, not before a physics step).
    An exception raised in any of these functions fails the run (`runner.KernelError`).
"""

from __future__ import annotations

import warnings

from numba import NumbaExperimentalFeatureWarning, types

# The loop passes compiled functions as arguments (numba's first-class function types).
warnings.filterwarnings("ignore", category=NumbaExperimentalFeatureWarning)

f8 = types.float64
i8 = types.int64
f8_1 = types.float64[::1]
f8_2 = types.float64[:, ::1]
f8_3 = types.float64[:, :, ::1]
f8_4 = types.float64[:, :, :, ::1]
i8_1 = types.int64[::1]

# An index known to be >= 0, cast to this in a hot loop, is used as is: numba tests a signed
# index for < 0 (and wraps it) at every access (docs/loop.md: 1 us of a 32-ship step).
U8 = types.uint64

LAW = types.void(
    f8, f8, f8_3, f8_3, f8_2, f8_2, i8_1, f8_3, f8_2, f8_2, i8_1, f8_3, f8_3, i8_1, f8_3
)
CHANNEL = types.void(f8, i8, i8, i8, f8_4, f8_1, i8, i8, i8_1, i8_1, f8_2, f8_3, f8_3, f8_3, f8_2)
HOOK = i8(i8, i8, f8, i8, f8_1, f8_1, f8_1, f8_1, i8, f8_2, f8_2, i8_1)


class Compiled(types.WrapperAddressProtocol):
    """A numba-compiled function with one of the signatures above, as the loop kernel takes it.

    Passing the dispatcher itself would make numba look its compiled version up on every kernel
    call (~65 us); this wrapper hands over the address of the compiled function once found."""

    def __init__(self, dispatcher: object, signature: types.Signature) -> None:
        cres = dispatcher.overloads.get(signature.args)  # type: ignore[attr-defined]
        if cres is None:
            dispatcher.compile(signature)  # type: ignore[attr-defined]
            cres = dispatcher.overloads[signature.args]  # type: ignore[attr-defined]
        if cres.signature.return_type != signature.return_type:
            raise TypeError(
                f"{dispatcher} returns {cres.signature.return_type}, not {signature.return_type}"
            )
        self.dispatcher = dispatcher
        self._signature = signature
        self._address = cres.library.get_pointer_to_function(cres.fndesc.llvm_cfunc_wrapper_name)

    def __wrapper_address__(self) -> int:
        return self._address

    def signature(self) -> types.Signature:
        return self._signature

    def __repr__(self) -> str:
        return f"Compiled({getattr(self.dispatcher, '__name__', self.dispatcher)})"
