"""The per-particle arithmetic of the leapfrog step and the timestep (physics §8), as numba loops.

Each loop does, element by element, exactly the floating-point operations of the numpy expression in
its docstring, in the same order (no fastmath: no fused multiply-adds), so the results are the numpy
ones bit for bit; one pass over the arrays instead of a temporary per operation. The scalar
coefficients (dt^2/2, dt/2) are computed by the caller, as numpy would.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

JIT = dict(cache=True, error_model="numpy")
PAR_JIT = dict(JIT, parallel=True)  # elementwise loops: the same operations on any number of threads
TIMESTEP_BLOCKS = 64


@numba.njit(**PAR_JIT)
def drift(x, v, a, dt, half_dt2):
    """x += dt v + (dt^2/2) a (physics §8 predictor for positions)."""
    for i in prange(x.shape[0]):
        for j in range(x.shape[1]):
            x[i, j] += dt * v[i, j] + half_dt2 * a[i, j]


@numba.njit(**PAR_JIT)
def wrap_axis(x, axis, lo, length):
    """x[:, axis] = lo + numpy.mod(x[:, axis] - lo, length): numpy's floored remainder (npy_divmod).

    For 0 <= d = x - lo < length the remainder is d itself (fmod is exact): a first pass does those, and
    fmod is called only for the particles outside, in a second pass (inside the first loop LLVM would
    call it for every particle: it computes both sides of the select).
    """
    n = x.shape[0]
    outside = np.zeros(n, dtype=np.bool_)
    for i in prange(n):
        d = x[i, axis] - lo
        if 0.0 <= d < length:
            x[i, axis] = lo + d
        else:
            outside[i] = True
    for i in np.flatnonzero(outside):
        d = x[i, axis] - lo
        r = np.fmod(d, length)
        if r != 0.0:
            if (length < 0.0) != (r < 0.0):
                r += length
        else:
            r = math.copysign(0.0, length)
        x[i, axis] = lo + r


@numba.njit(**PAR_JIT)
def kick(q, old, rate, dt):
    """old = q, then q += dt rate (the predictor q* = q + dt qdot; old is the corrector's base), q, old and
    rate of one shape, flattened."""
    qf = q.reshape(-1)
    of = old.reshape(-1)
    rf = rate.reshape(-1)
    for i in prange(qf.size):
        of[i] = qf[i]
        qf[i] += dt * rf[i]


@numba.njit(**PAR_JIT)
def correct(q, old, rate0, rate1, half_dt):
    """q = old + (dt/2) (rate0 + rate1) (the corrector)."""
    qf = q.reshape(-1)
    of = old.reshape(-1)
    r0 = rate0.reshape(-1)
    r1 = rate1.reshape(-1)
    for i in prange(qf.size):
        qf[i] = of[i] + half_dt * (r0[i] + r1[i])


@numba.njit(**PAR_JIT)
def predict_h(h, div_v, half_dt):
    """h *= 1 + half_dt div v: the smoothing length predicted over one step dt = 2 half_dt from
    d ln h/dt = div v / d with d = 2 (h follows (m/rho)^(1/d), physics §4)."""
    for i in prange(h.size):
        h[i] *= 1.0 + half_dt * div_v[i]


@numba.njit(**PAR_JIT)
def timestep(h, vsig, dv, courant, force_factor):
    """min(C_cour h / vsig, C_force sqrt(h / |a|)) over particles, |a| = sqrt(a_x^2 + a_y^2) (physics §8);
    a criterion whose denominators all vanish gives inf, and a NaN is passed over (every comparison with
    it is false; the guards, which run before, name it). TIMESTEP_BLOCKS fixed blocks in parallel, then
    the least of their minima (a minimum is exact: the same dt on any number of threads)."""
    n = h.size
    block_min = np.full(TIMESTEP_BLOCKS, math.inf)
    for c in prange(TIMESTEP_BLOCKS):
        dt_c = math.inf
        dt_f = math.inf
        for i in range(c * n // TIMESTEP_BLOCKS, (c + 1) * n // TIMESTEP_BLOCKS):
            if vsig[i] > 0.0:
                dt_c = min(dt_c, courant * h[i] / vsig[i])
            accel = math.sqrt(dv[i, 0] * dv[i, 0] + dv[i, 1] * dv[i, 1])
            if accel > 0.0:
                dt_f = min(dt_f, force_factor * math.sqrt(h[i] / accel))
        block_min[c] = min(dt_c, dt_f)
    return block_min.min()
