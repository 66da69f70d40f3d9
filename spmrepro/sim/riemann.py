"""Pairwise Riemann problems of GSPM (physics §6.4, §6.5), as numba scalar functions.

`total_pressure_star` (`pressure_start`, then `iterate_pressure` where the start is not exact): the
compressive 1D problem along the pair axis, unknowns (rho, v_par) with total pressure
P_t = P + B_perp^2/2 (HL units) and an effective index Gamma = rho c_perp^2 / P_t per side; the
two-shock/rarefaction iteration of van Leer as written in [CW03] eqs 17-23 (physics §6.4).
`alfven_star`: the method of characteristics for the transverse field and velocity (physics §6.5, HL).

Convention (physics §6.2): particle b is the left state L, particle a the right state R, the axis points
from b to a.
"""
from __future__ import annotations

import math

import numba

RIEMANN_ITERATIONS = 5
RELATIVE_TOLERANCE = 1e-6
PRESSURE_FLOOR = 1e-12
NEAR_ONE = 1e-3
START_LIMIT = 1e-2


@numba.njit(inline="always")
def _wave(x, c, gam):
    """Lagrangian wave speed W_K and its slope Z_K at x = P*/P_K (physics §6.4).

    Within |x - 1| < NEAR_ONE both are their second-order Taylor series (error ~|x-1|^3 < 1e-9,
    far below the iteration tolerance), which keeps pow/log out of the smooth-flow pairs.
    """
    d = x - 1.0
    a = (gam + 1.0) / (2.0 * gam)
    if abs(d) < NEAR_ONE:
        if d >= 0.0:
            w = c * (1.0 + 0.5 * a * d - 0.125 * a * a * d * d)
            r = w / c
            return w, c * 2.0 * r * r * r / (r * r + 1.0)
        w = c * (1.0 + 0.5 * a * d + (0.25 * a * a - a * (1.0 + a) / 6.0) * d * d)
        return w, c * (1.0 + a * d + 0.5 * a * (a - 1.0) * d * d)
    if x >= 1.0:
        w = c * math.sqrt(1.0 + a * d)
        return w, 2.0 * w * w * w / (w * w + c * c)
    if gam - 1.0 < 1e-6:
        return c * (1.0 - x) / (-math.log(x)), c * x
    e = 1.0 - a
    xe = x ** e
    return c * e * (1.0 - x) / (1.0 - xe), c * x / xe


@numba.njit(inline="always")
def acoustic_pressure(pl, vl, cl, pr, vr, cr):
    """P*_0 of the linearised balance v_L - (P* - P_L)/C_L = v_R + (P* - P_R)/C_R (physics §6.4)."""
    return (cr * pl + cl * pr - cl * cr * (vr - vl)) / (cl + cr)


@numba.njit(inline="always")
def pressure_start(pl, vl, cl, gl, pr, vr, cr, gr):
    """P* of the compressive problem to second order in the jumps, and whether it must be iterated
    (physics §6.4).

    To first order in d_K = P*/P_K - 1 both wave branches are W_K = C_K (1 + a_K d_K / 2), a_K =
    (Gamma_K + 1) / (2 Gamma_K). The acoustic P*_0 solves the linear balance; its second-order correction is
    eps = [C_L C_R / (C_L + C_R)] sum_K a_K (P*_0 - P_K)^2 / (2 P_K C_K). The start's error is O(jump^3)
    (the branches differ at second order in d): where it lies within START_LIMIT of both sides' pressures,
    that is below the iteration's tolerance and it is the answer. Written without branches (selects and `&`)
    so that the pair loop computes it for a chunk of pairs in one vectorised loop.
    """
    floor = PRESSURE_FLOOR * min(pl, pr)
    p0 = acoustic_pressure(pl, vl, cl, pr, vr, cr)
    dl = p0 - pl
    dr = p0 - pr
    al = (gl + 1.0) / (2.0 * gl)
    ar = (gr + 1.0) / (2.0 * gr)
    eps = cl * cr / (cl + cr) * (al * dl * dl / (2.0 * pl * cl) + ar * dr * dr / (2.0 * pr * cr))
    p = max(floor, p0 + eps)
    exact = (abs(p - pl) < START_LIMIT * pl) & (abs(p - pr) < START_LIMIT * pr)
    return p, not exact


@numba.njit(inline="always")
def pressure_update(p, pl, vl, cl, gl, pr, vr, cr, gr):
    """One update of P* in the two-shock/rarefaction iteration ([CW03] eqs 17-23, physics §6.4), and whether
    it has converged: |dP*| < RELATIVE_TOLERANCE P*."""
    floor = PRESSURE_FLOOR * min(pl, pr)
    wl, zl = _wave(p / pl, cl, gl)
    wr, zr = _wave(p / pr, cr, gr)
    vls = vl - (p - pl) / wl
    vrs = vr + (p - pr) / wr
    p_new = max(floor, p - zl * zr * (vrs - vls) / (zl + zr))
    return p_new, abs(p_new - p) < RELATIVE_TOLERANCE * p


@numba.njit(inline="always")
def two_rarefaction_start(pl, vl, cl, gl, pr, vr, cr, gr):
    """P* where both waves are rarefactions (physics §6.4), with one index z = (Gamma - 1) / (2 Gamma), the
    mean of the two sides'. Across a rarefaction v*_L = v_L + A_L (1 - (P*/P_L)^z), A_K = P_K / (C_K z), and
    the mirror image on the right, so

        P*^z = (A_L + A_R - (v_R - v_L)) / (A_L P_L^-z + A_R P_R^-z)    (floored where it is not positive:
                                                                          the waves open a vacuum)

    and for z -> 0 (isothermal) ln P* = (c_L ln P_L + c_R ln P_R - (v_R - v_L)) / (c_L + c_R), c_K = P_K / C_K.
    Exact where Gamma_L = Gamma_R. The acoustic start of a strong rarefaction is negative, floored to
    1e-12 P_K, and from there the iteration gains about one e-fold per update: this start replaces it.
    """
    floor = PRESSURE_FLOOR * min(pl, pr)
    z = 0.5 * ((gl - 1.0) / (2.0 * gl) + (gr - 1.0) / (2.0 * gr))
    if z < 1e-6:
        sl = pl / cl
        sr = pr / cr
        return max(floor, math.exp((sl * math.log(pl) + sr * math.log(pr) - (vr - vl)) / (sl + sr)))
    al = pl / (cl * z)
    ar = pr / (cr * z)
    top = al + ar - (vr - vl)
    if top <= 0.0:
        return floor
    return max(floor, (top / (al * pl ** -z + ar * pr ** -z)) ** (1.0 / z))


@numba.njit(inline="always")
def iterate_pressure_counted(p, pl, vl, cl, gl, pr, vr, cr, gr):
    """P* by the two-shock/rarefaction iteration from the start p, until |dP*| < 1e-6 P* or
    RIEMANN_ITERATIONS updates ([I02]: 5 are enough), and the number of updates taken; where the acoustic
    P* lies below both sides' pressures (both waves rarefactions), from `two_rarefaction_start` instead."""
    if acoustic_pressure(pl, vl, cl, pr, vr, cr) < min(pl, pr):
        p = two_rarefaction_start(pl, vl, cl, gl, pr, vr, cr, gr)
    n = 0
    for _ in range(RIEMANN_ITERATIONS):
        p, converged = pressure_update(p, pl, vl, cl, gl, pr, vr, cr, gr)
        n += 1
        if converged:
            break
    return p, n


@numba.njit(inline="always")
def iterate_pressure(p, pl, vl, cl, gl, pr, vr, cr, gr):
    """P* of `iterate_pressure_counted`."""
    return iterate_pressure_counted(p, pl, vl, cl, gl, pr, vr, cr, gr)[0]


@numba.njit(cache=True, inline="always")
def total_pressure_star(pl, vl, cl, gl, pr, vr, cr, gr):
    """P* of the compressive Riemann problem (the pair force needs only P*; physics §6.4): the second-order start,
    iterated where it is not exact. The pair loop calls the two parts in separate passes over a chunk.

    pl, pr: total pressures; vl, vr: velocities along the axis; cl, cr: Lagrangian impedances
    C = rho c_perp; gl, gr: effective indices Gamma (1 for isothermal gas with B_perp = 0).
    """
    p, iterate = pressure_start(pl, vl, cl, gl, pr, vr, cr, gr)
    if iterate:
        p = iterate_pressure(p, pl, vl, cl, gl, pr, vr, cr, gr)
    return p


@numba.njit(cache=True, inline="always")
def star_velocity(p, pl, vl, cl, gl, pr, vr, cr, gr):
    """v*_par at a given P* (physics §6.4 'Result'), for tests and diagnostics."""
    wl, zl = _wave(p / pl, cl, gl)
    wr, zr = _wave(p / pr, cr, gr)
    return (zl * (vl - (p - pl) / wl) + zr * (vr + (p - pr) / wr)) / (zl + zr)


@numba.njit(cache=True, inline="always")
def alfven_star(rho_l, vperp_l, bperp_l, rho_r, vperp_r, bperp_r, sign_b):
    """(v*_perp, B*_perp) from the Alfven characteristics (physics §6.5, HL units; sign_b = sign B_par)."""
    sl = math.sqrt(rho_l)
    sr = math.sqrt(rho_r)
    inv = 1.0 / (sl + sr)
    vs = (sl * vperp_l + sr * vperp_r + sign_b * (bperp_r - bperp_l)) * inv
    bs = (sr * bperp_l + sl * bperp_r + sign_b * sl * sr * (vperp_r - vperp_l)) * inv
    return vs, bs


@numba.njit(cache=True, inline="always")
def alfven_field_star(sqrt_rho_l, vperp_l, bperp_l, sqrt_rho_r, vperp_r, bperp_r, sign_b):
    """B*_perp of `alfven_star`, from precomputed sqrt(rho) (the pair loop needs only B*_perp)."""
    return (sqrt_rho_r * bperp_l + sqrt_rho_l * bperp_r
            + sign_b * sqrt_rho_l * sqrt_rho_r * (vperp_r - vperp_l)) / (sqrt_rho_l + sqrt_rho_r)
