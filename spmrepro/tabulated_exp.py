"""exp(x) as a numba function that loops can vectorise: the table method of glibc's exp, bit for bit.

The Gaussian kernels (kernels.py) take one exp per neighbour: in the particle engine that is most of the
density solve. numba lowers math.exp to a call into libm, which a loop cannot vectorise and which costs a
call per neighbour. This is the same algorithm as glibc >= 2.28 (from ARM's optimized-routines, exp.c,
Szabolcs Nagy 2018), in its FMA build, which is what math.exp runs on an x86-64 with FMA:

  exp(x) = 2^(k/N) exp(r),  N = 128,  x = k ln2/N + r,  |r| <= ln2/(2N),
  2^(k/N) = 2^(k div N) * S_j (1 + T_j)  with j = k mod N, S_j the double nearest 2^(j/N), T_j the
  relative remainder rounded to a double (TABLE, computed below in 60-digit decimal arithmetic),
  exp(r) - 1 ~ r + C2 r^2 + C3 r^3 + C4 r^4 + C5 r^5 (the published minimax coefficients).

Each fused multiply-add of glibc's FMA build is an explicit `fma` here, so LLVM's contraction (the pair
loops' fastmath) cannot change the rounding. Valid for |x| < 512 (glibc's fast path; the kernels call it
with -36 <= x <= 0); outside, glibc's special cases (overflow, underflow, subnormal results) are not
reproduced. tests/test_kernels.py checks it against math.exp bit for bit and against a 60-digit exp.
"""
from __future__ import annotations

import struct
from decimal import Decimal, localcontext

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

TABLE_BITS = 7
N = 1 << TABLE_BITS
INV_LN2_N = float.fromhex("0x1.71547652b82fep0") * N
SHIFT = float.fromhex("0x1.8p52")  # adding it rounds to an integer in the low mantissa bits
NEG_LN2_HI_N = -float.fromhex("0x1.62e42fefa0000p-8")  # -ln2/N split in two: k ln2_hi is exact
NEG_LN2_LO_N = -float.fromhex("0x1.cf79abc9e3b3ap-47")
C2 = float.fromhex("0x1.ffffffffffdbdp-2")
C3 = float.fromhex("0x1.555555555543cp-3")
C4 = float.fromhex("0x1.55555cf172b91p-5")
C5 = float.fromhex("0x1.1111167a4d017p-7")


def _bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def table() -> np.ndarray:
    """(T_j bits, S_j bits - j 2^45) for j = 0..N-1, interleaved: 2^(j/N) = S_j (1 + T_j)."""
    out = np.empty(2 * N, dtype=np.uint64)
    with localcontext() as ctx:
        ctx.prec = 60
        ln2 = Decimal(2).ln()
        for j in range(N):
            exact = (ln2 * j / N).exp()
            scale = float(exact)  # the nearest double
            out[2 * j] = _bits(float((exact - Decimal(scale)) / Decimal(scale)))
            out[2 * j + 1] = (_bits(scale) - (j << (52 - TABLE_BITS))) % (1 << 64)
    return out


TABLE = table()


@intrinsic
def _as_bits(typingctx, x):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.uint64(types.float64), codegen


@intrinsic
def _from_bits(typingctx, u):
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.uint64), codegen


@intrinsic
def fma(typingctx, a, b, c):
    """a * b + c with one rounding (llvm.fma)."""
    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(fn, args)
    return types.float64(types.float64, types.float64, types.float64), codegen


@numba.njit(cache=True, inline="always")
def exp(x):
    """e^x for |x| < 512, rounded exactly as glibc's exp (module docstring)."""
    kd = fma(INV_LN2_N, x, SHIFT)
    ki = _as_bits(kd)
    kd -= SHIFT
    r = fma(kd, NEG_LN2_LO_N, fma(kd, NEG_LN2_HI_N, x))
    j = 2 * (ki % np.uint64(N))
    tail = _from_bits(TABLE[j])
    scale = _from_bits(TABLE[j + 1] + (ki << np.uint64(52 - TABLE_BITS)))
    r2 = r * r
    tmp = fma(r2 * r2, fma(r, C5, C4), fma(r2, fma(r, C3, C2), tail + r))
    return fma(scale, tmp, scale)
