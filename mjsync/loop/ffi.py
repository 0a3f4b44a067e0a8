"""MuJoCo from compiled code: `mj_step` by function pointer, MjData memory by address.

The loop kernel (`mjsync.loop.kernel`) steps every lane's MjData itself instead of returning to
Python for each `mujoco.mj_step`. It gets the addresses of libmujoco's `mj_step`, `mj_step1` and
`mj_step2` (the library the Python bindings loaded), the `mjModel*` / `mjData*` addresses
(`MjModel._address`), and the addresses of the MjData arrays it reads and writes. The addresses
are run-time arguments, never constants baked into the machine code, so the compiled kernel can
be cached on disk.

Only valid while the MjModel / MjData objects live: `LaneMemory` keeps them referenced.
"""

from __future__ import annotations

import ctypes
import glob
import os
from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array

BADQACC = int(mujoco.mjtWarning.mjWARN_BADQACC)

# columns of LaneMemory.table
DATA, QPOS, QVEL, QFRC, CTRL, NBAD, XMAT, AFRC = range(8)
N_COLUMNS = 8


@cache
def mj_address(name: str) -> int:
    """Address of `void name(const mjModel*, mjData*)` (mj_step, mj_step1, mj_step2) in the
    libmujoco the bindings use."""
    folder = os.path.dirname(mujoco.__file__)
    libs = sorted(glob.glob(os.path.join(folder, "libmujoco.so*")))
    libs += sorted(glob.glob(os.path.join(folder, "libmujoco*.dylib")))
    libs += sorted(glob.glob(os.path.join(folder, "mujoco.dll")))
    if not libs:
        raise RuntimeError(f"libmujoco not found next to the mujoco package ({folder})")
    lib = ctypes.CDLL(libs[0])  # already loaded by the bindings: the same handle
    return int(ctypes.cast(getattr(lib, name), ctypes.c_void_p).value)


@intrinsic
def call_mj(typingctx, fn, model, data):
    """fn(model, data) through the function pointer `fn` (mj_step, mj_step1 or mj_step2; all
    three int64 addresses)."""
    sig = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        fn_addr, m_addr, d_addr = args
        ptr = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [ptr, ptr])
        f = builder.inttoptr(fn_addr, fnty.as_pointer())
        builder.call(f, [builder.inttoptr(m_addr, ptr), builder.inttoptr(d_addr, ptr)])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def f8_view(typingctx, addr, n):
    """A float64 array (n,) over the memory at the int64 address `addr`: no owner, no
    reference count (usable where numba's reference counting is off)."""
    aryty = types.Array(types.float64, 1, "C")
    sig = aryty(types.int64, types.int64)

    def codegen(context, builder, signature, args):
        data = builder.inttoptr(args[0], context.get_value_type(types.float64).as_pointer())
        ary = make_array(aryty)(context, builder)
        itemsize = context.get_constant(types.intp, 8)
        populate_array(
            ary,
            data=data,
            shape=cgutils.pack_array(builder, [args[1]]),
            strides=cgutils.pack_array(builder, [itemsize]),
            itemsize=itemsize,
            meminfo=None,
        )
        return ary._getvalue()

    return sig, codegen


@intrinsic
def load_i32(typingctx, addr):
    """The int32 stored at the int64 address `addr`, widened to int64."""
    sig = types.int64(types.int64)

    def codegen(context, builder, signature, args):
        p = builder.inttoptr(args[0], ir.IntType(32).as_pointer())
        return builder.sext(builder.load(p), ir.IntType(64))

    return sig, codegen


@dataclass
class LaneMemory:
    """Addresses of B MjData, one row per lane: (data, qpos, qvel, qfrc_applied, ctrl, the
    bad-acceleration warning counter, xmat, actuator_force), int64 (B, 8). Keeps model and
    datas alive."""

    model: mujoco.MjModel
    datas: list[mujoco.MjData]
    table: np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel, datas: list[mujoco.MjData]) -> LaneMemory:
        rows = []
        for d in datas:
            for arr in (d.qpos, d.qvel, d.qfrc_applied, d.ctrl, d.xmat, d.actuator_force):
                if not (arr.flags.c_contiguous and arr.dtype == np.float64):
                    raise RuntimeError("MjData arrays are expected contiguous float64")
            nbad = d.warning.number.ctypes.data + BADQACC * d.warning.number.strides[0]
            rows.append(
                [
                    d._address,
                    d.qpos.ctypes.data,
                    d.qvel.ctypes.data,
                    d.qfrc_applied.ctypes.data,
                    d.ctrl.ctypes.data,
                    nbad,
                    d.xmat.ctypes.data,
                    d.actuator_force.ctypes.data,
                ]
            )
        table = np.array(rows, dtype=np.int64).reshape(len(datas), N_COLUMNS)
        return cls(model, list(datas), table)


# ----------------------------------------------------------------- numpy's own ufunc loops
class _UFunc(ctypes.Structure):
    """The head of numpy's PyUFuncObject (numpy/ufuncobject.h, public C API)."""

    _fields_ = [
        ("ob_refcnt", ctypes.c_ssize_t),
        ("ob_type", ctypes.c_void_p),
        ("nin", ctypes.c_int),
        ("nout", ctypes.c_int),
        ("nargs", ctypes.c_int),
        ("identity", ctypes.c_int),
        ("functions", ctypes.c_void_p),
        ("data", ctypes.c_void_p),
        ("ntypes", ctypes.c_int),
        ("reserved1", ctypes.c_int),
        ("name", ctypes.c_char_p),
        ("types", ctypes.c_void_p),
    ]


@cache
def ufunc_loop(ufunc: np.ufunc) -> tuple[int, int]:
    """(function, data) addresses of numpy's own float64 inner loop of a unary ufunc: the
    function np.tanh(array) runs, with numpy's CPU dispatch (its vectorised tanh differs from
    libm's in the last bits; calling it keeps a kernel's numbers numpy's)."""
    u = _UFunc.from_address(id(ufunc))
    if u.name != ufunc.__name__.encode() or (u.nin, u.nout, u.nargs) != (1, 1, 2):
        raise RuntimeError(f"numpy's ufunc layout is not as expected for {ufunc.__name__}")
    types = ctypes.string_at(u.types, u.ntypes * u.nargs)
    d = np.dtype(np.float64).num
    k = next(i for i in range(u.ntypes) if types[2 * i] == d and types[2 * i + 1] == d)
    fn = ctypes.cast(u.functions, ctypes.POINTER(ctypes.c_void_p))[k]
    data = ctypes.cast(u.data, ctypes.POINTER(ctypes.c_void_p))[k] if u.data else None
    return int(fn), int(data or 0)


@intrinsic
def call_unary_loop(typingctx, fn, data, src, dst, n):
    """numpy inner loop `fn` (PyUFuncGenericFunction) on n contiguous float64 at address src,
    results at dst (all int64)."""
    sig = types.void(types.int64, types.int64, types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        fn_addr, data, src, dst, n = args
        i8p = ir.IntType(8).as_pointer()
        i64 = ir.IntType(64)
        argv = cgutils.alloca_once(builder, i8p, size=2)
        builder.store(builder.inttoptr(src, i8p), argv)
        builder.store(builder.inttoptr(dst, i8p), builder.gep(argv, [i64(1)]))
        dims = cgutils.alloca_once(builder, i64, size=1)
        builder.store(n, dims)
        steps = cgutils.alloca_once(builder, i64, size=2)
        builder.store(i64(8), steps)
        builder.store(i64(8), builder.gep(steps, [i64(1)]))
        fnty = ir.FunctionType(ir.VoidType(), [i8p.as_pointer(), i64.as_pointer(),
                                               i64.as_pointer(), i8p])  # fmt: skip
        f = builder.inttoptr(fn_addr, fnty.as_pointer())
        builder.call(f, [argv, dims, steps, builder.inttoptr(data, i8p)])
        return context.get_dummy_value()

    return sig, codegen
