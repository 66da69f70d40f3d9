"""Summation density, smoothing length and the grad-h factor Omega (paper eq 6; physics §4).

rho_a = sum_b m_b W_ab(h_a) (self term included), h_a = h_fact (m_a / rho_a)^(1/2),
Omega_a = 1 + h_a / (2 rho_a) sum_b m_b dW_ab(h_a)/dh_a   (d = 2).
Per particle a safeguarded Newton-Raphson on f(h) = m (h_fact/h)^2 - rho(h): every iterate is
kept inside a bracket [lo, hi] with f(lo) > 0 > f(hi); a step that leaves it, or Omega <= 0, is
replaced by bisection (physics §4), as is every step after NEWTON_ITERATIONS.
Converged when |dh|/h < tol (1e-4, our choice; physics §4).

The neighbour search and the solve are one pass (DensitySolve, run by neighbours.fill_rows): a particle's row is scanned
(neighbours.scan_row), its squared distances kept in a scratch row, and its h iterated from them at
once, while the row and its neighbours' positions are in cache; the distances do not change while h_a
is iterated. The kernel slopes are not kept: the gradient and force loops take
their own (keeping them would cost 8 bytes per neighbour slot, ~360 B per particle at 45 neighbours,
beside the ~930 B per particle that `python bench/memory.py` measures).
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from ..kernels import shape_slope_dh, shape_slope_dh_row
from .neighbours import scan_row

JIT = dict(cache=True, error_model="numpy")
# The density solve is IEEE arithmetic (no fastmath; fastmath gains nothing measurable here). numba compiles
# a prange body twice: alone, which is what runs in the process that compiles, and again inside the caller,
# which is what the disk cache keeps. With fastmath LLVM fused different multiply-adds in the two copies,
# so a process that compiled the density solve and one that loaded it from the cache differed at 1e-16
# (docs/explanation/determinism.md); without fastmath both copies round the same.
DENSITY_JIT = dict(JIT, parallel=True)
MAX_ITERATIONS = 60
NEWTON_ITERATIONS = 10  # then bisection only
SOLVE_CHUNKS = 256  # blocks of consecutive particles sharing one scratch row (static schedule, any thread count)

CONVERGED, NEEDS_WIDER_SEARCH, NOT_CONVERGED = 0, 1, 2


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


@numba.njit(inline="always")
def _solve_row(a, r, m, h_guess, hs, start, count, nbr, kid, cnorm, h_fact, tol, variable_h, h, rho, omega, status,
               w_row, d1_row, dh_row):
    """rho_a, Omega_a and (if variable_h) h_a from a's row and its distances r; returns the evaluations taken.

    Starts from h_guess[a] (at most the search length hs[a]); status[a] = CONVERGED, NEEDS_WIDER_SEARCH
    (h_a would exceed hs[a]) or NOT_CONVERGED.
    """
    target = m[a] * h_fact * h_fact
    ha = min(h_guess[a], hs[a])
    lo = 0.0
    hi = hs[a]
    hi_tried = False
    status[a] = NOT_CONVERGED
    evaluations = 0
    for it in range(MAX_ITERATIONS):
        rh, drdh = _sums(a, ha, r, m, start, count, nbr, kid, cnorm, w_row, d1_row, dh_row)
        if not variable_h:  # (one call site of _sums: each inlined copy costs compile time)
            rho[a] = rh
            omega[a] = 1.0
            status[a] = CONVERGED
            break
        evaluations = it + 1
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
    return evaluations


@numba.njit(**DENSITY_JIT)
def _rows_and_density(n_real, x, hs, radius, lo, cell, ncx, ncy, cstart, order, hmax, hs_max, pts, start, count, nbr,
                      m, h_guess, kid, cnorm, h_fact, tol, variable_h, h, rho, omega, status):
    """One pass: each real particle's neighbour row (neighbours.scan_row), then at once its density solve
    from the row's distances; returns the largest number of evaluations. A row that does not fit its room
    is only counted (status NOT_CONVERGED): the caller lays the rows out again and repeats the pass."""
    iterations = np.zeros(n_real, dtype=np.int64)
    room = 0
    for a in range(n_real):
        room = max(room, start[a + 1] - start[a])
    for chunk in prange(SOLVE_CHUNKS):
        r = np.empty(room)  # |x_a - x_b|^2, then |x_a - x_b|, of a row, reused by the chunk's particles
        w_row = np.empty(room)  # its kernel values and h-derivatives
        d1_row = np.empty(room)
        dh_row = np.empty(room)
        for a in range(chunk * n_real // SOLVE_CHUNKS, (chunk + 1) * n_real // SOLVE_CHUNKS):
            row = start[a]
            cap = start[a + 1] - row
            c = scan_row(a, x, hs, radius, lo, cell, ncx, ncy, cstart, order, hmax, hs_max, pts, row, cap, nbr, r)
            count[a] = c
            if c > cap:
                status[a] = NOT_CONVERGED
                continue
            for k in range(c):
                r[k] = math.sqrt(r[k])
            iterations[a] = _solve_row(a, r, m, h_guess, hs, start, count, nbr, kid, cnorm, h_fact, tol, variable_h,
                                       h, rho, omega, status, w_row, d1_row, dh_row)
    return iterations.max() if n_real > 0 else 0


class DensitySolve:
    """The pass neighbours.fill_rows runs for the engine: each real particle's row scanned, then its rho,
    Omega and (if variable_h) h solved from the row at once, in place in h, rho, omega.

    x_ext, hs_ext, m_ext: positions, search lengths and masses of the real and ghost particles. h holds
    the initial guess (every pass starts from it: fill_rows repeats the pass when rows outgrow their
    room), and h may not exceed the search length: status NEEDS_WIDER_SEARCH asks the caller to widen it.
    After the pass: status (N,) CONVERGED, NEEDS_WIDER_SEARCH or NOT_CONVERGED, and iterations, the largest
    number of evaluations a particle took.
    """

    def __init__(self, x_ext, hs_ext, m_ext, radius: float, kid: int, cnorm: float, h_fact: float, tol: float,
                 variable_h: bool, h: np.ndarray, rho: np.ndarray, omega: np.ndarray):
        self.x_ext, self.hs_ext, self.m_ext, self.radius = x_ext, hs_ext, m_ext, radius
        self.solve_args = (kid, cnorm, h_fact, tol, variable_h)  # _rows_and_density's, in its order
        self.h, self.rho, self.omega = h, rho, omega
        self.h_guess = h.copy()
        self.status = np.empty(h.size, dtype=np.int64)
        self.iterations = 0

    def __call__(self, cells, start, count, nbr) -> None:
        self.iterations = int(_rows_and_density(
            self.h.size, self.x_ext, self.hs_ext, self.radius, *cells.arguments(), start, count, nbr, self.m_ext,
            self.h_guess, *self.solve_args, self.h, self.rho, self.omega, self.status))
