"""The ideal channel: instant, lossless, exact. The receiver gets the sender's newest broadcast,
stamped with its send time; its delay estimate is 0."""

from __future__ import annotations

from typing import ClassVar, Literal

import numba

from mjsync.channels.base import ChannelModel, ChannelSpec
from mjsync.loop.abi import CHANNEL, U8


class IdealSpec(ChannelSpec):
    model: Literal["ideal"] = "ideal"


@numba.njit(CHANNEL, cache=True)
def read_ideal(t, k, lo, hi, hist, hist_t, head, count, edges, senders, params, draws, state,
               out, out_t):  # fmt: skip
    """out[b, e, lo:hi] = hist[b, sender(e), head, lo:hi] for the edges e of this group."""
    h = U8(head)  # unsigned indices (mjsync.loop.abi.U8)
    for b in range(U8(out.shape[0])):
        for g in range(U8(edges.shape[0])):
            e = U8(edges[g])
            s = U8(senders[e])
            for f in range(U8(lo), U8(hi)):
                out[b, e, f] = hist[b, s, h, f]
            out_t[b, e] = hist_t[h]


class Ideal(ChannelModel):
    name: ClassVar[str] = "ideal"
    Spec: ClassVar[type[ChannelSpec]] = IdealSpec
    kernel: ClassVar[object] = staticmethod(read_ideal)
    description: ClassVar[str] = "instant, lossless, exact"
