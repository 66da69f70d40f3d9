"""Summation density, smoothing length and the grad-h factor Omega (paper eq 6; spec §4).

rho_a = sum_b m_b W_ab(h_a) (self term included), h_a = h_fact (m_a / rho_a)^(1/2),
Omega_a = 1 + h_a / (2 rho_a) sum_b m_b dW_ab(h_a)/dh_a   (d = 2).
Per particle a safeguarded Newton-Raphson on f(h) = m (h_fact/h)^2 - rho(h): every iterate is
kept inside a bracket [lo, hi] with f(lo) > 0 > f(hi); a step that leaves it, or Omega <= 0, is
replaced by bisection (spec §4 fallback), as is every step after NEWTON_ITERATIONS.
Converged when |dh|/h < tol (1e-4, spec §4 CHOICE).

The distances r_ab do not change while h_a is iterated, so each row's are computed once into a
scratch row (bit-identical sums). The kernel slopes are not kept: the gradient and force loops take
their own (8 bytes per neighbour slot, a third of a particle's memory; docs/as-built.md "Not keeping
the kernel slopes").
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from ..kernels import shape_slope_dh, shape_slope_dh_row

JIT = dict(cache=True, error_model="numpy")
# The pair loops (pairloop.py) let LLVM fuse multiply-adds and multiply by reciprocals: results move
# at round-off only and the loops run ~8% faster. No nnan/ninf/reassoc: NaNs and infs propagate as
# IEEE says, so the guards (guards.py) still see them.
PAIR_JIT = dict(JIT, parallel=True, fastmath={"contract", "arcp"})
# The density solve is IEEE arithmetic (no fastmath; fastmath gains nothing measurable here). numba compiles
# a prange body twice: alone, which is what runs in the process that compiles, and again inside the caller,
# which is what the disk cache keeps. With fastmath LLVM fused different multiply-adds in the two copies,
# so a process that compiled solve_density and one that loaded it from the cache differed at 1e-16
# (docs/as-built.md "Compiled or cached"); without fastmath both copies round the same.
DENSITY_JIT = dict(JIT, parallel=True)
MAX_ITERATIONS = 60
NEWTON_ITERATIONS = 10  # then bisection only
SOLVE_CHUNKS = 256  # blocks of consecutive particles sharing one scratch row (static schedule, any thread count)

CONVERGED, NEEDS_WIDER_SEARCH, NOT_CONVERGED = 0, 1, 2


@numba.njit(inline="always")
def row_distances(a, x, start, count, nbr, r):
    """r[k] = |x_a - x_b| for the neighbours b = nbr[start[a] + k] (fixed while h_a is iterated); x: any
    (N, >= 2) array with the positions in columns 0 and 1 (the pair-loop table too)."""
    row = start[a]
    for k in range(count[a]):
        b = nbr[row + k]
        dx = x[a, 0] - x[b, 0]
        dy = x[a, 1] - x[b, 1]
        r[k] = math.sqrt(dx * dx + dy * dy)


@numba.njit(inline="always")
def _sums(a, h, r, m, start, count, nbr, kid, cnorm, f, d1, f_dh):
    """rho(h) and d rho/dh for particle a at smoothing length h.

    The kernel values of the row first (a loop that vectorises: kernels.shape_slope_dh_row), then the
    two sums in neighbour order. f, d1, f_dh: scratch rows.
    """
    row = start[a]
    n = count[a]
    inv_h = 1.0 / h
    shape_slope_dh_row(kid, r, inv_h, n, 2, f, d1, f_dh)
    f0, _, f0_dh = shape_slope_dh(kid, 0.0, 2)
    w = m[a] * f0
    dw = m[a] * f0_dh
    for k in range(n):
        mb = m[nbr[row + k]]
        w += mb * f[k]
        dw += mb * f_dh[k]
    return cnorm * w * inv_h * inv_h, cnorm * dw * inv_h * inv_h * inv_h


@numba.njit(**DENSITY_JIT)
def solve_density(n_real, x, m, h, hs, start, count, nbr, kid, cnorm, h_fact, tol, variable_h, rho, omega, status):
    """Fill rho, omega and (if variable_h) h for the real particles, in place.

    h holds the initial guess on entry; hs is the search length of the neighbour list (h may not exceed
    it: status NEEDS_WIDER_SEARCH asks the caller to rebuild the list). status[a] = CONVERGED,
    NEEDS_WIDER_SEARCH or NOT_CONVERGED; returns the largest iteration count. start, count, nbr: the
    neighbour rows (neighbours.NeighbourList).
    """
    iterations = np.zeros(n_real, dtype=np.int64)
    longest = count.max() if n_real > 0 else 0
    for chunk in prange(SOLVE_CHUNKS):
        r = np.empty(longest)  # |x_a - x_b| of a row, reused by the chunk's particles
        w_row = np.empty(longest)  # its kernel values and h-derivatives
        d1_row = np.empty(longest)
        dh_row = np.empty(longest)
        for a in range(chunk * n_real // SOLVE_CHUNKS, (chunk + 1) * n_real // SOLVE_CHUNKS):
            row_distances(a, x, start, count, nbr, r)
            target = m[a] * h_fact * h_fact
            ha = min(h[a], hs[a])
            lo = 0.0
            hi = hs[a]
            hi_tried = False
            status[a] = NOT_CONVERGED
            for it in range(MAX_ITERATIONS):
                rh, drdh = _sums(a, ha, r, m, start, count, nbr, kid, cnorm, w_row, d1_row, dh_row)
                if not variable_h:  # (one call site of _sums: each inlined copy costs compile time)
                    rho[a] = rh
                    omega[a] = 1.0
                    status[a] = CONVERGED
                    break
                iterations[a] = it + 1
                f = target / (ha * ha) - rh
                if f > 0.0:
                    lo = ha
                    if ha >= hs[a]:
                        status[a] = NEEDS_WIDER_SEARCH
                        break
                else:
                    hi = ha
                    hi_tried = True
                om = 1.0 + ha * drdh / (2.0 * rh)
                fprime = -2.0 * target / (ha * ha * ha) - drdh
                step = -f / fprime if fprime < 0.0 else 0.0
                if om > 0.0 and fprime < 0.0 and (abs(step) < tol * ha or hi - lo < tol * ha):
                    rho[a] = rh
                    omega[a] = om
                    h[a] = ha
                    status[a] = CONVERGED
                    break
                trial = ha + step
                if om <= 0.0 or fprime >= 0.0 or not (lo < trial < hi) or it >= NEWTON_ITERATIONS:
                    trial = hs[a] if (not hi_tried and trial >= hi) else 0.5 * (lo + hi)
                ha = trial
            if status[a] != CONVERGED:
                h[a] = ha
    return iterations.max() if n_real > 0 else 0
