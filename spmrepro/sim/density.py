"""Summation density, smoothing length and the grad-h factor Omega (paper eq 6; physics §4).

rho_a = sum_b m_b W_ab(h_a) (self term included), h_a = h_fact (m_a / rho_a)^(1/2),
Omega_a = 1 + h_a / (2 rho_a) sum_b m_b dW_ab(h_a)/dh_a   (d = 2).
Per particle a safeguarded Newton-Raphson on f(h) = m (h_fact/h)^2 - rho(h): every iterate is
kept inside a bracket [lo, hi] with f(lo) > 0 > f(hi); a step that leaves it, or Omega <= 0, is
replaced by bisection (physics §4), as is every step after NEWTON_ITERATIONS.
Converged when |dh|/h < tol (default 1e-6, our choice; physics §4).

The neighbour search and the solve are one pass (DensitySolve, run by neighbours.fill_rows): a
particle's row is scanned (neighbours.scan_row), its squared distances kept in a scratch row, and its h
iterated from them at once, while the row and its neighbours' positions are in cache; the distances do
not change while h_a is iterated. The kernel slopes are not kept: the gradient and force loops take
their own (keeping them would cost 8 bytes per neighbour slot, ~360 B per particle at 45 neighbours,
beside the ~930 B per particle that `python bench/memory.py` measures).
"""
from __future__ import annotations

import math
from typing import NamedTuple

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


class Smoothing(NamedTuple):
    """The kernel sum and the h-rho relation the solve iterates: kernel id kid (kernels.py) and its 2D
    normalisation cnorm; h = h_fact (m / rho)^(1/2), converged when |dh|/h < tol; with variable_h false, h
    stays as given and only rho is summed (Omega = 1)."""

    kid: int
    cnorm: float
    h_fact: float
    tol: float
    variable_h: bool


class DensityFields(NamedTuple):
    """The per-particle arrays of the solve: masses m of the real and ghost particles (N_ext,), the initial
    guess h_guess (N,), and its results (N,): h, rho, omega, and status (CONVERGED, NEEDS_WIDER_SEARCH or
    NOT_CONVERGED)."""

    m: np.ndarray
    h_guess: np.ndarray
    h: np.ndarray
    rho: np.ndarray
    omega: np.ndarray
    status: np.ndarray


class RowScratch(NamedTuple):
    """Scratch rows of one particle's neighbours: the distances r (|x_a - x_b|^2 while the row is scanned,
    then |x_a - x_b|), and the kernel values f, slopes d1 and h-derivatives f_dh at the current h_a."""

    r: np.ndarray
    f: np.ndarray
    d1: np.ndarray
    f_dh: np.ndarray


@numba.njit(inline="always")
def _sums(a, h, m, rows, smoothing, scratch):
    """rho(h) and d rho/dh for particle a at smoothing length h, from its row of `rows` (a NeighbourList)
    and the distances scratch.r.

    The kernel values of the row first (a loop that vectorises: kernels.shape_slope_dh_row), then the
    two sums in neighbour order.
    """
    kid, cnorm, nbr = smoothing.kid, smoothing.cnorm, rows.nbr
    row = rows.start[a]
    n = rows.count[a]
    inv_h = 1.0 / h
    f, f_dh = scratch.f, scratch.f_dh
    shape_slope_dh_row(kid, scratch.r, inv_h, n, 2, f, scratch.d1, f_dh)
    f0, _, f0_dh = shape_slope_dh(kid, 0.0, 2)
    w = m[a] * f0
    dw = m[a] * f0_dh
    for k in range(n):
        mb = m[nbr[row + k]]
        w += mb * f[k]
        dw += mb * f_dh[k]
    return cnorm * w * inv_h * inv_h, cnorm * dw * inv_h * inv_h * inv_h


@numba.njit(inline="always")
def _solve_row(a, hs, rows, smoothing, fields, scratch):
    """rho_a, Omega_a and (if variable_h) h_a into `fields` from a's row and its distances scratch.r;
    returns the evaluations taken.

    Starts from h_guess[a] (at most the search length hs[a]); status[a] = CONVERGED, NEEDS_WIDER_SEARCH
    (h_a would exceed hs[a]) or NOT_CONVERGED.
    """
    m, h, rho, omega, status = fields.m, fields.h, fields.rho, fields.omega, fields.status
    tol = smoothing.tol
    target = m[a] * smoothing.h_fact * smoothing.h_fact
    ha = min(fields.h_guess[a], hs[a])
    lo = 0.0
    hi = hs[a]
    hi_tried = False
    status[a] = NOT_CONVERGED
    evaluations = 0
    for it in range(MAX_ITERATIONS):
        rh, drdh = _sums(a, ha, m, rows, smoothing, scratch)
        if not smoothing.variable_h:  # (one call site of _sums: each inlined copy costs compile time)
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
                h[a] = ha  # here too: inlined into _rows_and_density's prange, numba 0.68 loses the write below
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
def _rows_and_density(cells, rows, smoothing, fields):
    """One pass: each real particle's neighbour row in `rows` (neighbours.scan_row over the Cells `cells`),
    then at once its density solve from the row's distances into `fields`; returns the largest number of
    evaluations. A row that does not fit its room is only counted (status NOT_CONVERGED): the caller lays
    the rows out again and repeats the pass."""
    n_real = fields.h.size
    start, count, status = rows.start, rows.count, fields.status
    iterations = np.zeros(n_real, dtype=np.int64)
    room = 0
    for a in range(n_real):
        room = max(room, start[a + 1] - start[a])
    for chunk in prange(SOLVE_CHUNKS):
        # reused by the chunk's particles
        scratch = RowScratch(np.empty(room), np.empty(room), np.empty(room), np.empty(room))
        for a in range(chunk * n_real // SOLVE_CHUNKS, (chunk + 1) * n_real // SOLVE_CHUNKS):
            cap = start[a + 1] - start[a]
            c = scan_row(cells, a, rows, scratch.r)
            count[a] = c
            if c > cap:
                status[a] = NOT_CONVERGED
                continue
            r = scratch.r
            for k in range(c):
                r[k] = math.sqrt(r[k])
            iterations[a] = _solve_row(a, cells.hs, rows, smoothing, fields, scratch)
    return iterations.max() if n_real > 0 else 0


class DensitySolve:
    """The pass neighbours.fill_rows runs for the engine: each real particle's row scanned, then its rho,
    Omega and (if variable_h) h solved from the row at once, in place in h, rho, omega.

    m_ext: masses of the real and ghost particles (the positions and search lengths are the Cells' that
    fill_rows hands to the pass). h holds the initial guess (every pass starts from it: fill_rows repeats the
    pass when rows outgrow their room), and h may not exceed the search length: status NEEDS_WIDER_SEARCH
    asks the caller to widen it. After the pass: status (N,) CONVERGED, NEEDS_WIDER_SEARCH or NOT_CONVERGED,
    and iterations, the largest number of evaluations a particle took.
    """

    def __init__(self, m_ext: np.ndarray, smoothing: Smoothing, h: np.ndarray, rho: np.ndarray,
                 omega: np.ndarray):
        self.smoothing = smoothing
        self.fields = DensityFields(m_ext, h.copy(), h, rho, omega, np.empty(h.size, dtype=np.int64))
        self.iterations = 0

    @property
    def status(self) -> np.ndarray:
        return self.fields.status

    def __call__(self, cells, rows) -> None:
        self.iterations = int(_rows_and_density(cells, rows, self.smoothing, self.fields))
