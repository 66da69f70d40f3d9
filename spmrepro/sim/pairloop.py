"""The pair loop of a scene, assembled from its effect set and compiled once per set.

`EffectSet` names what the pair loop computes: the stress treatment, second-order reconstruction,
whether there is a magnetic field (then induction, div B, magnetic stress), the xi correction and its
form, Dedner cleaning and the energy equation. `pair_loop(effects)` writes a Python module holding
`pack` (the per-particle table), `gradients` (second order only), `pair_block` (the pair terms of one
block of particles, in structure-of-arrays chunks of a row's pairs) and `rates` (the blocks in parallel,
then their sums) with only those terms, each line taken from TEMPLATE below, and imports it: what a set
does not name is not in its source, not in its table, not in its scratch rows and not in its
accumulator. The terms themselves are the functions of `forces.py` and `riemann.py`.

The module goes to PAIRLOOP_DIR (env SPMREPRO_PAIRLOOP_DIR; default `_pairloops/` next to this file,
or ~/.cache/spmrepro/pairloops if that is not writable), named by the set and a digest of the template
and of the term modules' source, so a changed term never meets a stale cache. Its functions are compiled
for one signature each (SIGNATURES, at the module's end) with cache=True, in a child process when the
set is new; every process then loads the machine code from numba's cache (pair_loop says why). Writing and importing happen under an exclusive file lock per set, so pipeline
jobs that start together compile a set once: the first compiles and caches, the others wait and load.

Determinism: the half-pair scatter writes into PAIR_BLOCKS fixed blocks of consecutive particles (not one
per thread), and block c only has rows for particles >= its first, since a pair is taken from its lower
index. Every sum is taken in the same order whatever the thread count.
"""
from __future__ import annotations

import fcntl
import importlib.util
import os
import re
import subprocess
import sys
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

import numba

from .. import kernels, tabulated_exp
from ..config import files_digest
from . import forces, riemann

ROW_CHUNKS = 256  # blocks of consecutive particles sharing the gradients' scratch rows (static, any thread count)
CHUNK = 72  # pairs per scratch row (not a power of two: the rows fall in different L1 sets)
PAIR_BLOCKS = 2  # blocks of the half-pair scatter: up to 2 threads share the pair loop (memory: 1.5 N rows)


@dataclass(frozen=True)
class EffectSet:
    """What the pair loop computes; every field is a compile-time choice (one compiled loop per set)."""

    stress: str = "riemann"        # central | artificial | riemann
    second_order: bool = True      # riemann only: reconstructed states (physics §6.3)
    magnetic: bool = True          # a field: induction, div B, magnetic stress
    xi: bool = True                # the xi correction (magnetic only; off at xi = 0)
    xi_own_h: bool = True          # its B_b part with grad W(h_b) ("symmetric") or grad W(h_a) ("paper")
    cleaning: bool = False         # Dedner psi (magnetic only)
    adiabatic: bool = True         # the energy equation

    def __post_init__(self):
        if self.stress not in forces.STRESS_KINDS:
            raise ValueError(f"stress {self.stress!r} is not one of {forces.STRESS_KINDS}")
        if self.stress != "riemann" and self.second_order:
            raise ValueError("second_order needs the riemann stress")
        if not self.magnetic and (self.xi or self.cleaning):
            raise ValueError("xi and cleaning need a magnetic field")
        if not self.xi and not self.xi_own_h:
            raise ValueError("xi_own_h is meaningless without xi")

    @property
    def flags(self) -> dict[str, bool]:
        """The names TEMPLATE's conditions are written in."""
        return {"central": self.stress == "central", "artificial": self.stress == "artificial",
                "riemann": self.stress == "riemann", "second_order": self.second_order,
                "magnetic": self.magnetic, "xi": self.xi, "xi_own_h": self.xi_own_h,
                "cleaning": self.cleaning, "adiabatic": self.adiabatic}

    @property
    def name(self) -> str:
        """Readable key: e.g. riemann2-mhd-xi-clean-adiabatic, central-hydro-isothermal."""
        parts = [self.stress + ("2" if self.second_order else ""), "mhd" if self.magnetic else "hydro"]
        if self.xi:
            parts.append("xi" if self.xi_own_h else "xipaper")
        if self.cleaning:
            parts.append("clean")
        parts.append("adiabatic" if self.adiabatic else "isothermal")
        return "-".join(parts)

    def describe(self) -> dict:
        return dict(asdict(self), name=self.name)


# Columns of the per-particle table (one row per real or ghost particle, so a neighbour costs a few
# cache lines), each with the condition under which a set needs it; X and Y first, since
# forces.row_distances reads positions from columns 0 and 1. Inverses are precomputed so the pair loop
# multiplies instead of dividing. KFAC = C_2 / h^3 (so F = KFAC f'(r/h)), A_FAC = 1/(Omega rho^2).
COLUMNS = (
    ("X", "True"), ("Y", "True"), ("VX", "True"), ("VY", "True"), ("MASS", "True"), ("INV_H", "True"),
    ("KFAC", "True"), ("RHO", "True"), ("INV_OMEGA", "True"), ("A_FAC", "True"), ("PRESS", "True"),
    ("CF", "True"), ("CS2", "artificial or second_order"), ("BX", "magnetic"), ("BY", "magnetic"),
    ("SQRT_RHO", "riemann and magnetic"), ("U", "artificial and adiabatic"), ("PSI", "cleaning"),
    ("VOL", "second_order"),
)
# Scratch rows of the pair loop's chunks (CHUNK pairs of one particle's row), each with its condition: the
# pairs' geometry (e, r, r/h_b, then both sides' slopes), the partners' gathered table values, the
# Riemann problems' sides and P*, and each pair's terms for the sums (_A: a's side, _B: b's).
SCRATCH = (
    ("EX", "True"), ("EY", "True"), ("R", "True"), ("S_B", "True"), ("FA", "True"), ("FB", "True"),
    ("MASS_B", "True"), ("RHO_B", "True"), ("PRESS_B", "True"), ("A_FAC_B", "True"), ("VX_B", "True"),
    ("VY_B", "True"), ("CF_B", "True"), ("INV_OMEGA_B", "artificial or riemann"),
    ("CS2_B", "artificial or second_order"), ("BX_B", "magnetic"), ("BY_B", "magnetic"),
    ("SQRT_RHO_B", "riemann and magnetic"), ("U_B", "artificial and adiabatic"), ("PSI_B", "cleaning"),
    *((f"GRAD_B{i}", "second_order") for i in range(8)),
    *((name, "riemann") for name in ("P_STAR", "ITERATE", "PT_L", "V_L", "C_L", "G_L", "PT_R", "V_R", "C_R",
                                       "G_R")),
    ("PF_X", "True"), ("PF_Y", "True"), ("DIVV_A", "True"), ("DIVV_B", "True"), ("SIG", "True"), ("SKIP", "True"),
    ("HEAT_A", "adiabatic"), ("HEAT_B", "adiabatic and artificial"), ("XI_A", "xi"), ("XI_B", "xi"),
    ("IND_AX", "magnetic"), ("IND_AY", "magnetic"), ("IND_BX", "magnetic"), ("IND_BY", "magnetic"),
    ("DIVB_A", "magnetic"), ("DIVB_B", "magnetic"),
    ("DIS_X", "magnetic and (not central or cleaning)"), ("DIS_Y", "magnetic and (not central or cleaning)"),
)
# Accumulator columns of the half-pair scatter (VSIG, a maximum, last).
ACCUMULATORS = (
    ("FX", "True"), ("FY", "True"), ("DIVV", "True"), ("XI", "xi"), ("INDX", "magnetic"), ("INDY", "magnetic"),
    ("DISX", "magnetic and (not central or cleaning)"), ("DISY", "magnetic and (not central or cleaning)"),
    ("DIVB", "magnetic"), ("HEAT", "adiabatic"), ("VSIG", "True"),
)


def _selected(table, flags):
    return [name for name, cond in table if eval(cond, {}, dict(flags))]  # noqa: S307 (fixed strings above)


def columns(effects: EffectSet) -> list[str]:
    return _selected(COLUMNS, effects.flags)


def accumulators(effects: EffectSet) -> list[str]:
    return _selected(ACCUMULATORS, effects.flags)


def scratch(effects: EffectSet) -> list[str]:
    return _selected(SCRATCH, effects.flags)


# Argument lists (name, numba type) of the generated functions, with the condition for each.
F2 = "float64[:, ::1]"
F1 = "float64[::1]"
I1 = "int64[::1]"
PACK_ARGS = (
    ("x_ext", F2, "True"), ("v", F2, "True"), ("m", F1, "True"), ("h", F1, "True"), ("rho", F1, "True"),
    ("omega", F1, "True"), ("P", F1, "True"), ("cs2", F1, "artificial or second_order"), ("cf", F1, "True"),
    ("B", F2, "magnetic"), ("u", F1, "artificial and adiabatic"), ("psi", F1, "cleaning"), ("cnorm", "float64", "True"),
    ("parent", I1, "True"), ("flip", "int8[:, ::1]", "True"), ("tab", F2, "True"),
)
RATES_ARGS = (
    ("n_real", "int64", "True"), ("tab", F2, "True"), ("grad", F2, "second_order"), ("partner", I1, "True"),
    ("start", I1, "True"), ("count", I1, "True"), ("nbr", "int32[::1]", "True"), ("kid", "int64", "True"),
    ("xi", "float64", "xi"), ("gamma", "float64", "riemann"), ("alpha_v", "float64", "artificial"),
    ("alpha_b", "float64", "artificial and magnetic"), ("alpha_u", "float64", "artificial and adiabatic"),
    ("acc", F2, "True"), ("dv", F2, "True"), ("db", F2, "magnetic"), ("du", F1, "adiabatic"),
    ("div_B", F1, "magnetic"), ("div_v", F1, "True"), ("vsig", F1, "True"),
)
# pair_block takes rates' inputs but xi (applied in the blocks' reduction) and none of its outputs
BLOCK_ARGS = tuple(arg for arg in RATES_ARGS if arg[0] not in ("xi", "dv", "db", "du", "div_B", "div_v", "vsig"))
GRADIENT_ARGS = (("n_real", "int64", "True"), ("tab", F2, "True"), ("start", I1, "True"), ("count", I1, "True"),
                 ("nbr", "int32[::1]", "True"), ("kid", "int64", "True"), ("grad", F2, "True"))


def arguments(table, effects: EffectSet) -> list[str]:
    """The argument names of a generated function for this set, in order."""
    return [name for name, _, cond in table if eval(cond, {}, effects.flags)]  # noqa: S307


def _signature(table, flags) -> str:
    return "void(" + ", ".join(t for _, t, cond in table if eval(cond, {}, flags)) + ")"  # noqa: S307


def _args(table, flags) -> str:
    return ", ".join(n for n, _, cond in table if eval(cond, {}, flags))  # noqa: S307


def acc_rows(n_real: int) -> int:
    """Rows of the half-pair accumulator: block c holds particles [first_c, n_real)."""
    return sum(n_real - c * n_real // PAIR_BLOCKS for c in range(PAIR_BLOCKS))


TEMPLATE = '''
@numba.njit(parallel=True, cache=True, error_model="numpy")
def pack({pack_args}):
    """Fill the pair-loop table tab (N_ext, N_COL) from the real particles' arrays.

    Rows past the N real ones are ghosts: the parent's row, with the ghost's position, and for a mirror
    wall the velocity's normal component, B's tangential component and psi reversed (a mirror image of the
    MHD state: B a pseudovector, div B and so psi odd; physics §9).
    """
    n = m.size
    for i in prange(x_ext.shape[0]):
        a = np.int64(i)
        sx = 1.0
        sy = 1.0
        if i >= n:
            a = np.int64(parent[i - n])
            if flip[i - n, 0]:
                sx = -1.0
            if flip[i - n, 1]:
                sy = -1.0
        tab[i, X] = x_ext[i, 0]
        tab[i, Y] = x_ext[i, 1]
        tab[i, VX] = sx * v[a, 0]
        tab[i, VY] = sy * v[a, 1]
        tab[i, MASS] = m[a]
        tab[i, INV_H] = 1.0 / h[a]
        tab[i, KFAC] = cnorm / (h[a] * h[a] * h[a])
        tab[i, RHO] = rho[a]
        tab[i, INV_OMEGA] = 1.0 / omega[a]
        tab[i, A_FAC] = 1.0 / (omega[a] * rho[a] * rho[a])
        tab[i, PRESS] = P[a]
        tab[i, CF] = cf[a]
        @if artificial or second_order
        tab[i, CS2] = cs2[a]
        @end
        @if magnetic
        tab[i, BX] = sy * B[a, 0]
        tab[i, BY] = sx * B[a, 1]
        @end
        @if riemann and magnetic
        tab[i, SQRT_RHO] = math.sqrt(rho[a])
        @end
        @if artificial and adiabatic
        tab[i, U] = u[a]
        @end
        @if cleaning
        tab[i, PSI] = sx * sy * psi[a]
        @end
        @if second_order
        tab[i, VOL] = m[a] / rho[a]
        @end
@if second_order


@numba.njit(**PAIR_JIT)
def gradients({gradient_args}):
    """(grad q)_a = sum_b m_b/rho_b (q_b - q_a) grad_a W_ab(h_a) for q = rho, P, v_x, v_y (physics §6.3).

    A gather over each particle's full neighbour row: the sum uses h_a only, so there is nothing to share
    between a and b. The row's distances first, then its kernel slopes f'(r_ab/h_a) in a loop that
    vectorises (kernels.shape_d1_row: an exp per neighbour for the Gaussians), then the sums;
    ROW_CHUNKS fixed blocks of consecutive particles share one set of scratch rows.
    """
    longest = count.max() if n_real > 0 else 0
    for chunk in prange(ROW_CHUNKS):
        r = np.empty(longest)
        slope = np.empty(longest)
        for a in range(chunk * n_real // ROW_CHUNKS, (chunk + 1) * n_real // ROW_CHUNKS):
            row = start[a]
            n = count[a]
            kfa = tab[a, KFAC]
            xa = tab[a, X]
            ya = tab[a, Y]
            rhoa = tab[a, RHO]
            pa = tab[a, PRESS]
            vax = tab[a, VX]
            vay = tab[a, VY]
            row_distances(a, tab, start, count, nbr, r)
            shape_d1_row(kid, r, tab[a, INV_H], n, slope)
            g0 = 0.0
            g1 = 0.0
            g2 = 0.0
            g3 = 0.0
            g4 = 0.0
            g5 = 0.0
            g6 = 0.0
            g7 = 0.0
            for k in range(n):
                if r[k] == 0.0:
                    continue
                b = nbr[row + k]
                w = tab[b, VOL] * kfa * slope[k] / r[k]
                wx = w * (xa - tab[b, X])
                wy = w * (ya - tab[b, Y])
                drho = tab[b, RHO] - rhoa
                dp = tab[b, PRESS] - pa
                dvx = tab[b, VX] - vax
                dvy = tab[b, VY] - vay
                g0 += drho * wx
                g1 += drho * wy
                g2 += dp * wx
                g3 += dp * wy
                g4 += dvx * wx
                g5 += dvx * wy
                g6 += dvy * wx
                g7 += dvy * wy
            grad[a, 0] = g0
            grad[a, 1] = g1
            grad[a, 2] = g2
            grad[a, 3] = g3
            grad[a, 4] = g4
            grad[a, 5] = g5
            grad[a, 6] = g6
            grad[a, 7] = g7
@end


@numba.njit(**BLOCK_JIT)
def pair_block(c, {block_args}):
    """Block c of the pair loop: the pair terms of particles [c n_real / PAIR_BLOCKS, (c+1) n_real / PAIR_BLOCKS),
    summed into the block's rows of acc.

    Each physical pair is evaluated once and its terms are added to both particles: block c of PAIR_BLOCKS
    consecutive particles writes b's side into its own rows of acc (rows for particles >= its first,
    at acc[base_c + t - first_c]), and a last pass adds the blocks in order. partner[b], for an extended index
    b, is the real particle that receives b's side of the pair: b itself (real), the parent of a periodic
    image, or -1 for a mirror ghost (the wall's reaction belongs to no particle: the pair is one-sided,
    and the mirror partner computes its own). A pair is taken from the side with the smaller real index;
    periodic images of a particle itself contribute exactly zero and are skipped.

    A row's taken pairs are done in chunks of up to CHUNK, in structure-of-arrays form: one scratch row
    w[Q : Q + CHUNK] per quantity Q (SCRATCH), at offsets fixed at compile time so that LLVM can prove the
    rows apart and vectorise the arithmetic. Per chunk: the pairs taken and their separations (scalar);
    distances and both sides' kernel slopes (vectorised); the partners' table values gathered into rows
    (scalar); for the riemann stress the reconstruction and the acoustic P* (vectorised), then the
    iteration for the few pairs that need it (scalar); the pair terms (vectorised); and the sums and the
    scatter, in row order (scalar), so every sum is taken in the same order whatever the thread count.
    """
    w = np.empty(N_SCRATCH * CHUNK)
    taken = np.empty(CHUNK, dtype=np.int64)
    first = c * n_real // PAIR_BLOCKS
    base = 0
    for c2 in range(c):
        base += n_real - c2 * n_real // PAIR_BLOCKS
    for row in range(base, base + n_real - first):
        for i in range(N_ACC):
            acc[row, i] = 0.0
    for a in range(first, (c + 1) * n_real // PAIR_BLOCKS):
        nrow = start[a]
        kfa = tab[a, KFAC]
        inv_ha = tab[a, INV_H]
        rhoa = tab[a, RHO]
        ioma = tab[a, INV_OMEGA]
        afa = tab[a, A_FAC]
        pa = tab[a, PRESS]
        ma = tab[a, MASS]
        vax = tab[a, VX]
        vay = tab[a, VY]
        xa = tab[a, X]
        ya = tab[a, Y]
        cfa = tab[a, CF]
        @if artificial or second_order
        cs2a = tab[a, CS2]
        @end
        @if second_order
        ga0 = grad[a, 0]
        ga1 = grad[a, 1]
        ga2 = grad[a, 2]
        ga3 = grad[a, 3]
        ga4 = grad[a, 4]
        ga5 = grad[a, 5]
        ga6 = grad[a, 6]
        ga7 = grad[a, 7]
        @end
        @if riemann and magnetic
        sqrt_rhoa = tab[a, SQRT_RHO]
        @end
        @if artificial and adiabatic
        ua = tab[a, U]
        @end
        @if cleaning
        psia = tab[a, PSI]
        @end
        @if magnetic
        bax = tab[a, BX]
        bay = tab[a, BY]
        ba2 = bax * bax + bay * bay
        @end
        fx = 0.0
        fy = 0.0
        div_va = 0.0
        @if xi
        xi_sum = 0.0
        @end
        @if magnetic
        indx = 0.0
        indy = 0.0
        div_ba = 0.0
        @end
        @if magnetic and (not central or cleaning)
        dissx = 0.0
        dissy = 0.0
        @end
        @if adiabatic
        heat = 0.0
        @end
        vmax = cfa
        end = count[a]
        k = 0
        while k < end:
            m = 0
            while k < end and m < CHUNK:
                b = nbr[nrow + k]
                k += 1
                t = partner[b]
                if 0 <= t <= a:
                    continue
                dx = xa - tab[b, X]
                dy = ya - tab[b, Y]
                taken[m] = b
                w[EX + m] = dx
                w[EY + m] = dy
                w[R + m] = dx * dx + dy * dy
                w[S_B + m] = tab[b, INV_H]
                m += 1
            for j in range(m):
                r = math.sqrt(w[R + j])
                inv_r = 1.0 / r
                w[R + j] = r
                w[EX + j] = w[EX + j] * inv_r
                w[EY + j] = w[EY + j] * inv_r
                w[S_B + j] = r * w[S_B + j]
            shape_d1_row(kid, w[R:R + CHUNK], inv_ha, m, w[FA:FA + CHUNK])
            shape_d1_row(kid, w[S_B:S_B + CHUNK], 1.0, m, w[FB:FB + CHUNK])
            for j in range(m):
                b = taken[j]
                w[FB + j] = tab[b, KFAC] * w[FB + j]
                w[MASS_B + j] = tab[b, MASS]
                w[RHO_B + j] = tab[b, RHO]
                w[PRESS_B + j] = tab[b, PRESS]
                w[A_FAC_B + j] = tab[b, A_FAC]
                w[VX_B + j] = tab[b, VX]
                w[VY_B + j] = tab[b, VY]
                w[CF_B + j] = tab[b, CF]
                @if artificial or riemann
                w[INV_OMEGA_B + j] = tab[b, INV_OMEGA]
                @end
                @if artificial or second_order
                w[CS2_B + j] = tab[b, CS2]
                @end
                @if magnetic
                w[BX_B + j] = tab[b, BX]
                w[BY_B + j] = tab[b, BY]
                @end
                @if riemann and magnetic
                w[SQRT_RHO_B + j] = tab[b, SQRT_RHO]
                @end
                @if artificial and adiabatic
                w[U_B + j] = tab[b, U]
                @end
                @if cleaning
                w[PSI_B + j] = tab[b, PSI]
                @end
                @if second_order
                w[GRAD_B0 + j] = grad[b, 0]
                w[GRAD_B1 + j] = grad[b, 1]
                w[GRAD_B2 + j] = grad[b, 2]
                w[GRAD_B3 + j] = grad[b, 3]
                w[GRAD_B4 + j] = grad[b, 4]
                w[GRAD_B5 + j] = grad[b, 5]
                w[GRAD_B6 + j] = grad[b, 6]
                w[GRAD_B7 + j] = grad[b, 7]
                @end
            @if riemann
            for j in range(m):
                ex = w[EX + j]
                ey = w[EY + j]
                rhob = w[RHO_B + j]
                pb = w[PRESS_B + j]
                vbx = w[VX_B + j]
                vby = w[VY_B + j]
                vpar_a = vax * ex + vay * ey
                vpar_b = vbx * ex + vby * ey
                @if magnetic
                bperp_a = bax * -ey + bay * ex
                bperp_b = w[BX_B + j] * -ey + w[BY_B + j] * ex
                @else
                bperp_a = 0.0
                bperp_b = 0.0
                @end
                @if second_order
                rho_r, rho_l, p_r, p_l, v_r, v_l = reconstruct(
                    w[R + j], rhoa, rhob, pa, pb, vpar_a, vpar_b, along(ga0, ga1, ex, ey),
                    along(w[GRAD_B0 + j], w[GRAD_B1 + j], ex, ey), along(ga2, ga3, ex, ey),
                    along(w[GRAD_B2 + j], w[GRAD_B3 + j], ex, ey), along2(ga4, ga5, ga6, ga7, ex, ey),
                    along2(w[GRAD_B4 + j], w[GRAD_B5 + j], w[GRAD_B6 + j], w[GRAD_B7 + j], ex, ey))
                shock = is_shock(vpar_a - vpar_b, cs2a + bperp_a * bperp_a / rhoa,
                                 w[CS2_B + j] + bperp_b * bperp_b / rhob)
                rho_r = rhoa if shock else rho_r
                rho_l = rhob if shock else rho_l
                p_r = pa if shock else p_r
                p_l = pb if shock else p_l
                v_r = vpar_a if shock else v_r
                v_l = vpar_b if shock else v_l
                @else
                rho_r = rhoa
                rho_l = rhob
                p_r = pa
                p_l = pb
                v_r = vpar_a
                v_l = vpar_b
                @end
                pt_l, c_l, g_l, pt_r, c_r, g_r = compressive_states(gamma, rho_r, rho_l, p_r, p_l, bperp_a,
                                                                    bperp_b)
                p_star, iterate = acoustic_start(pt_l, v_l, c_l, pt_r, v_r, c_r)
                w[P_STAR + j] = p_star
                w[ITERATE + j] = 1.0 if iterate else 0.0
                w[PT_L + j] = pt_l
                w[V_L + j] = v_l
                w[C_L + j] = c_l
                w[G_L + j] = g_l
                w[PT_R + j] = pt_r
                w[V_R + j] = v_r
                w[C_R + j] = c_r
                w[G_R + j] = g_r
            for j in range(m):
                if w[ITERATE + j] != 0.0:
                    w[P_STAR + j] = iterate_pressure(w[P_STAR + j], w[PT_L + j], w[V_L + j], w[C_L + j],
                                                     w[G_L + j], w[PT_R + j], w[V_R + j], w[C_R + j],
                                                     w[G_R + j])
                                                     @end
            for j in range(m):
                r = w[R + j]
                ex = w[EX + j]
                ey = w[EY + j]
                fa = kfa * w[FA + j]
                fb = w[FB + j]
                rhob = w[RHO_B + j]
                pb = w[PRESS_B + j]
                aa = fa * afa
                ab = fb * w[A_FAC_B + j]
                g = aa + ab
                vbx = w[VX_B + j]
                vby = w[VY_B + j]
                vabx = vax - vbx
                vaby = vay - vby
                vdote = vabx * ex + vaby * ey
                @if magnetic
                bbx = w[BX_B + j]
                bby = w[BY_B + j]
                bae = bax * ex + bay * ey
                bbe = bbx * ex + bby * ey
                dbx = bax - bbx
                dby = bay - bby
                dbe = dbx * ex + dby * ey
                pta = pa + 0.5 * ba2
                ptb = pb + 0.5 * (bbx * bbx + bby * bby)
                tax = -pta * ex + bax * bae
                tay = -pta * ey + bay * bae
                tbx = -ptb * ex + bbx * bbe
                tby = -ptb * ey + bby * bbe
                @else
                tax = -pa * ex
                tay = -pa * ey
                tbx = -pb * ex
                tby = -pb * ey
                @end
                @if artificial or adiabatic
                stdx = aa * tax + ab * tbx  # the standard (eq 7) pair force
                stdy = aa * tay + ab * tby
                @end
                @if artificial or riemann
                fbar = 0.5 * (fa * ioma + fb * w[INV_OMEGA_B + j])
                rhobar = 0.5 * (rhoa + rhob)
                @end
                @if central
                pfx, pfy = central_stress(g, tax, tay, tbx, tby)
                @end
                @if artificial
                @if magnetic
                v_sig = 0.5 * (fast_speed_along(cs2a, bax, bay, ex, ey, rhoa)
                               + fast_speed_along(w[CS2_B + j], bbx, bby, ex, ey, rhob))
                @else
                v_sig = 0.5 * (cfa + w[CF_B + j])
                @end
                visc = artificial_viscosity(alpha_v, v_sig, vdote, rhobar, fbar)
                pfx = stdx + visc * ex
                pfy = stdy + visc * ey
                @if magnetic
                kres = artificial_resistivity(alpha_b, v_sig, rhobar, fbar)
                ddx = kres * dbx
                ddy = kres * dby
                @end
                @end
                @if riemann
                p_star = w[P_STAR + j]
                @if magnetic
                pfx, pfy, bpar = riemann_magnetic_stress(
                    g, p_star, ex, ey, bae, bbe, sqrt_rhoa, w[SQRT_RHO_B + j], vax * -ey + vay * ex,
                    vbx * -ey + vby * ex, bax * -ey + bay * ex, bbx * -ey + bby * ex)
                kres = riemann_resistivity(bpar, rhobar, fbar)
                ddx = kres * (dbx - ex * dbe)
                ddy = kres * (dby - ey * dbe)
                @else
                pfx = g * (-p_star * ex)
                pfy = g * (-p_star * ey)
                @end
                @end
                w[PF_X + j] = pfx
                w[PF_Y + j] = pfy
                w[DIVV_A + j] = vdote * fa
                w[DIVV_B + j] = vdote * fb
                w[SIG + j] = 0.5 * (cfa + w[CF_B + j]) + abs(vdote)
                w[SKIP + j] = 1.0 if ((fa == 0.0) & (fb == 0.0)) | (r == 0.0) else 0.0
                @if adiabatic
                q = work_to_heat(vabx, vaby, pfx, pfy, stdx, stdy)
                @if magnetic and not central
                @if artificial
                q += -0.5 * kres * (dbx * dbx + dby * dby)  # resistive heating
                @else
                q += -0.5 * kres * ((dbx - ex * dbe) ** 2 + (dby - ey * dbe) ** 2)  # resistive heating
                @end
                @end
                @if artificial
                cond = artificial_conduction(alpha_u, pa, pb, ua, w[U_B + j], rhobar, fbar)
                w[HEAT_A + j] = q + cond
                w[HEAT_B + j] = q - cond
                @else
                w[HEAT_A + j] = q
                @end
                @end
                @if xi
                xi_a, xi_b = xi_sums(bae, bbe, aa, ab, fa, fb, afa, w[A_FAC_B + j], XI_OWN_H)
                w[XI_A + j] = xi_a
                w[XI_B + j] = xi_b
                @end
                @if magnetic
                w[IND_AX + j] = vabx * bae * fa
                w[IND_AY + j] = vaby * bae * fa
                w[IND_BX + j] = vabx * bbe * fb
                w[IND_BY + j] = vaby * bbe * fb
                w[DIVB_A + j] = dbe * fa
                w[DIVB_B + j] = dbe * fb
                @end
                @if cleaning
                clx, cly = cleaning_flux(psia, w[PSI_B + j], aa, ab, ex, ey)
                @end
                @if magnetic and not central and cleaning
                w[DIS_X + j] = ddx - clx
                w[DIS_Y + j] = ddy - cly
                @elif magnetic and not central
                w[DIS_X + j] = ddx
                w[DIS_Y + j] = ddy
                @elif cleaning
                w[DIS_X + j] = -clx
                w[DIS_Y + j] = -cly
                @end
            for j in range(m):
                if w[SKIP + j] != 0.0:
                    continue
                mb = w[MASS_B + j]
                pfx = w[PF_X + j]
                pfy = w[PF_Y + j]
                s = w[SIG + j]
                fx += mb * pfx
                fy += mb * pfy
                div_va += mb * w[DIVV_A + j]
                @if xi
                xi_sum += mb * w[XI_A + j]
                @end
                @if magnetic
                indx += mb * w[IND_AX + j]
                indy += mb * w[IND_AY + j]
                div_ba += mb * w[DIVB_A + j]
                @end
                @if magnetic and (not central or cleaning)
                dissx += mb * w[DIS_X + j]
                dissy += mb * w[DIS_Y + j]
                @end
                @if adiabatic
                heat += mb * w[HEAT_A + j]
                @end
                if s > vmax:
                    vmax = s
                t = partner[taken[j]]
                if t >= 0:
                    row = base + t - first
                    acc[row, FX] -= ma * pfx
                    acc[row, FY] -= ma * pfy
                    acc[row, DIVV] += ma * w[DIVV_B + j]
                    @if xi
                    acc[row, XI] -= ma * w[XI_B + j]
                    @end
                    @if magnetic
                    acc[row, INDX] += ma * w[IND_BX + j]
                    acc[row, INDY] += ma * w[IND_BY + j]
                    acc[row, DIVB] += ma * w[DIVB_B + j]
                    @end
                    @if magnetic and (not central or cleaning)
                    acc[row, DISX] -= ma * w[DIS_X + j]
                    acc[row, DISY] -= ma * w[DIS_Y + j]
                    @end
                    @if adiabatic and artificial
                    acc[row, HEAT] += ma * w[HEAT_B + j]
                    @elif adiabatic
                    acc[row, HEAT] += ma * w[HEAT_A + j]
                    @end
                    if s > acc[row, VSIG]:
                        acc[row, VSIG] = s
        row = base + a - first
        acc[row, FX] += fx
        acc[row, FY] += fy
        acc[row, DIVV] += div_va
        @if xi
        acc[row, XI] += xi_sum
        @end
        @if magnetic
        acc[row, INDX] += indx
        acc[row, INDY] += indy
        acc[row, DIVB] += div_ba
        @end
        @if magnetic and (not central or cleaning)
        acc[row, DISX] += dissx
        acc[row, DISY] += dissy
        @end
        @if adiabatic
        acc[row, HEAT] += heat
        @end
        if vmax > acc[row, VSIG]:
            acc[row, VSIG] = vmax


@numba.njit(**PAIR_JIT)
def rates({rates_args}):
    """The effect set's rates of the real particles: dv/dt, div v and the timestep signal speed, and as the
    set names them d(B/rho)/dt and div B (a field), du/dt (the energy equation).

    The pair blocks (pair_block) in parallel, then their sums added in block order. pair_block is a
    function of its own, compiled once with the same flags: numba's parfor passes copy the IR of a prange
    body many times over, and a short body keeps the set's cold compile within bounds.
    """
    for c in prange(PAIR_BLOCKS):
        pair_block(np.int64(c), {block_args})  # (the gufunc's index is unsigned: one signature, one compile)
    for a in prange(n_real):
        tot = acc[a]  # the blocks' sums are reduced into block 0's row (no allocation per particle)
        base = n_real
        for c in range(1, PAIR_BLOCKS):
            first = c * n_real // PAIR_BLOCKS
            if a >= first:
                for i in range(N_ACC - 1):
                    tot[i] += acc[base + a - first, i]
                tot[VSIG] = max(tot[VSIG], acc[base + a - first, VSIG])
            base += n_real - first
        @if xi
        dv[a, 0] = tot[FX] - xi * tab[a, BX] * tot[XI]
        dv[a, 1] = tot[FY] - xi * tab[a, BY] * tot[XI]
        @else
        dv[a, 0] = tot[FX]
        dv[a, 1] = tot[FY]
        @end
        div_v[a] = -tot[DIVV] * tab[a, INV_OMEGA] / tab[a, RHO]
        @if magnetic and (not central or cleaning)
        db[a, 0] = -tab[a, A_FAC] * tot[INDX] + tot[DISX]
        db[a, 1] = -tab[a, A_FAC] * tot[INDY] + tot[DISY]
        @elif magnetic
        db[a, 0] = -tab[a, A_FAC] * tot[INDX]
        db[a, 1] = -tab[a, A_FAC] * tot[INDY]
        @end
        @if magnetic
        div_B[a] = -tot[DIVB] * tab[a, INV_OMEGA] / tab[a, RHO]
        @end
        @if adiabatic
        du[a] = tab[a, PRESS] * tab[a, A_FAC] * tot[DIVV] + tot[HEAT]
        @end
        vsig[a] = tot[VSIG]
'''

# the pair terms a loop may call, by module (a set imports only those its source calls)
TERMS = {"forces": ("along", "along2", "artificial_conduction", "artificial_resistivity", "artificial_viscosity",
                    "central_stress", "cleaning_flux", "compressive_states", "fast_speed_along", "is_shock",
                    "reconstruct", "riemann_magnetic_stress", "riemann_resistivity", "work_to_heat", "xi_sums"),
         "riemann": ("acoustic_start", "iterate_pressure")}

HEADER = '''"""Pair loop for the effect set {name} (generated by spmrepro.sim.pairloop; do not edit).

{effects}
"""
import math

import numba
import numpy as np
from numba import prange

from spmrepro.kernels import shape_d1_row
from spmrepro.sim.forces import {forces_imports}
{riemann_imports}

BLOCK_JIT = dict(PAIR_JIT, parallel=False)

PAIR_BLOCKS = {blocks}
ROW_CHUNKS = {row_chunks}
CHUNK = {chunk}
XI_OWN_H = {xi_own_h}
{columns}
N_COL = {n_col}
{accumulators}
N_ACC = {n_acc}
{scratch}
N_SCRATCH = {n_scratch}
'''


def _preprocess(text: str, flags: dict[str, bool]) -> str:
    """Keep the lines of TEMPLATE whose `@if`/`@elif`/`@else`/`@end` conditions hold (nestable)."""
    out, stack = [], []  # stack entries: [this branch active, some branch taken, parent active]
    for line in text.splitlines():
        directive = re.match(r"\s*@(if|elif|else|end)\b\s*(.*)$", line)
        active = all(entry[0] for entry in stack)
        if directive is None:
            if active:
                out.append(line)
            continue
        word, cond = directive.groups()
        if word == "if":
            value = bool(eval(cond, {}, dict(flags)))  # noqa: S307 (conditions are TEMPLATE's own)
            stack.append([value, value])
        elif word == "elif":
            top = stack[-1]
            top[0] = not top[1] and bool(eval(cond, {}, dict(flags)))  # noqa: S307
            top[1] = top[1] or top[0]
        elif word == "else":
            top = stack[-1]
            top[0] = not top[1]
            top[1] = True
        else:
            stack.pop()
    if stack:
        raise ValueError("TEMPLATE: unbalanced @if")
    return "\n".join(out) + "\n"


def source(effects: EffectSet) -> str:
    """The generated module's text for this set."""
    flags = effects.flags
    cols, accs, rows = columns(effects), accumulators(effects), scratch(effects)
    body = _preprocess(TEMPLATE, flags).format(
        pack_args=_args(PACK_ARGS, flags), gradient_args=_args(GRADIENT_ARGS, flags),
        rates_args=_args(RATES_ARGS, flags), block_args=_args(BLOCK_ARGS, flags))
    signatures = {"pack": _signature(PACK_ARGS, flags), "rates": _signature(RATES_ARGS, flags)}
    if effects.second_order:
        signatures["gradients"] = _signature(GRADIENT_ARGS, flags)
    terms = {module: [name for name in names if re.search(rf"\b{name}\(", body)] for module, names in TERMS.items()}
    header = HEADER.format(
        name=effects.name, effects="\n".join(f"{k}: {v}" for k, v in asdict(effects).items()),
        forces_imports=", ".join(["PAIR_JIT", "row_distances"] + terms["forces"]),
        riemann_imports=f"from spmrepro.sim.riemann import {', '.join(terms['riemann'])}" if terms["riemann"] else "",
        blocks=PAIR_BLOCKS, row_chunks=ROW_CHUNKS, xi_own_h=effects.xi_own_h,
        columns="(" + ", ".join(cols) + ",) = range(%d)" % len(cols), n_col=len(cols),
        accumulators="(" + ", ".join(accs) + ",) = range(%d)" % len(accs), n_acc=len(accs), chunk=CHUNK,
        scratch="(" + ", ".join(rows) + ",) = range(0, %d, CHUNK)" % (len(rows) * CHUNK), n_scratch=len(rows))
    return header + body + f"\n\n# compiled by pairloop.pair_loop, each for this signature only\nSIGNATURES = {signatures!r}\n"


@lru_cache(maxsize=1)
def _code_digest() -> str:
    """Digest of everything a generated module compiles: this template and the term modules' source."""
    modules = (sys.modules[__name__], forces, riemann, kernels, tabulated_exp)
    return files_digest([m.__file__ for m in modules], f"numba {numba.__version__}",
                        Path(kernels.__file__).resolve().parent, length=12)


def pairloop_dir() -> Path:
    if "SPMREPRO_PAIRLOOP_DIR" in os.environ:
        return Path(os.environ["SPMREPRO_PAIRLOOP_DIR"])
    here = Path(__file__).with_name("_pairloops")
    try:
        here.mkdir(exist_ok=True)
        if os.access(here, os.W_OK):
            return here
    except OSError:
        pass
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "spmrepro" / "pairloops"


def module_path(effects: EffectSet) -> Path:
    return pairloop_dir() / f"pairloop_{effects.name.replace('-', '_')}_{_code_digest()}.py"


@lru_cache(maxsize=None)
def pair_loop(effects: EffectSet):
    """The compiled module of this set (pack, gradients if second order, rates), generated if needed.

    Under an exclusive lock on the set's lock file: write the module if it is missing (never rewrite
    it: numba's cache is keyed on its modification time), then import it, which compiles or loads
    the cache. A concurrent job for the same set waits at the lock and then only loads.

    A set that is not in numba's cache is compiled in a child process, and every process, the first
    too, then loads it from the cache. numba compiles a prange body twice, alone and again inside its
    caller; a process that compiles runs the first, the cache keeps the second, and with fastmath LLVM
    may fuse different multiply-adds in the two (docs/explanation/determinism.md). So whatever a
    template's arithmetic, every process runs the same machine code and gives the same bits.
    """
    path = module_path(effects)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if not path.exists():
                tmp = path.with_suffix(f".{os.getpid()}.tmp")
                tmp.write_text(source(effects))
                os.replace(tmp, path)
            module = _import(path)
            module.compiled_in_child = not _in_cache(module)  # (this process asked for the compile)
            if module.compiled_in_child:
                _compile_in_child(path)
            _compile(module)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return module


def _import(path: Path):
    """Execute the generated module: its functions are defined, not yet compiled."""
    name = f"spmrepro_pairloops.{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # the cached code's environment is found by this name
    spec.loader.exec_module(module)
    return module


def _in_cache(module) -> bool:
    """Whether numba's disk cache has an entry for every function of the module and its signature (read from
    the cache's index, which is how the dispatcher's own lookup starts; nothing is loaded or compiled)."""
    for name, sig in module.SIGNATURES.items():
        f = getattr(module, name)
        f.targetctx.refresh()
        if f._cache._index_key(sig, f.targetctx.codegen()) not in f._cache._cache_file._load_index():
            return False
    return True


def _compile(module) -> None:
    """Compile (or load from the cache) each function for its signature; then no other signature is accepted."""
    for name, sig in module.SIGNATURES.items():
        f = getattr(module, name)
        f.compile(sig)
        f.disable_compile()


def _compile_in_child(path: Path) -> None:
    """Compile the module in a child process, which fills numba's disk cache, so that this process loads it."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    code = ("import sys; from pathlib import Path; from spmrepro.sim import pairloop; "
            "pairloop._compile(pairloop._import(Path(sys.argv[1])))")
    done = subprocess.run([sys.executable, "-c", code, str(path)], env=env, capture_output=True, text=True)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no message"])[-1]
        raise RuntimeError(f"compiling the pair loop {path.name} failed: {last}")
