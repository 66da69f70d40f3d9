"""The pair terms of the rates loop, one numba function per physical term (physics §5, §6, §7).

The term modules of `terms/`, assembled by `pairloop.py` into a scene's pair loop, call the functions
below; this module holds their arithmetic. Each function is compiled inline into the loop.
Magnetic fields are HL units (no 4 pi).

Notation (physics §3, §5.3, §6.6): e = (x_a - x_b)/r, F_a = dW/dr(r, h_a) <= 0,
A_a = F_a / (Omega_a rho_a^2), g_ab = A_a + A_b, Fbar = (F_a/Omega_a + F_b/Omega_b)/2,
T.e = -(P + B^2/2) e + B (B.e). Every force below is per unit partner mass m_b.

Stress treatments (the pair force before the xi term):
  central     g_ab (T_a + T_b).e / 2                             (physics §6.6 "central", linear = eq 19)
  artificial  (A_a T_a + A_b T_b).e + viscosity                  (eq 7 + physics §5.3)
  riemann     g_ab T*.e,  T*.e = -(P*_t - B_par^2/2) e + B_par B*_perp e_perp   (eq 9, physics §6.6)
The energy equation is the one conjugate to each force (physics §5.3 ideal term, plus
-1/2 sum m_b v_ab.(f_ab - f_ab^standard), which returns to heat the work of the non-standard part of the
pair force: physics §6.8 generalised so that total energy is conserved exactly for xi = 0).
"""
from __future__ import annotations

import math

import numba

from .riemann import alfven_field_star

C_SHOCK = 3.0  # [I02] first-order switch (physics §6.3)

# gradient layout: d rho/dx, d rho/dy, dP/dx, dP/dy, dvx/dx, dvx/dy, dvy/dx, dvy/dy
N_GRAD = 8

INLINE = dict(inline="always")
# The pair loops (pairloop.py) let LLVM fuse multiply-adds and multiply by reciprocals: results move
# at round-off only and the loops run faster. No nnan/ninf/reassoc: NaNs and infs propagate as
# IEEE says, so the guards (guards.py) still see them.
PAIR_JIT = dict(cache=True, error_model="numpy", parallel=True, fastmath={"contract", "arcp"})


@numba.njit(**INLINE)
def row_distances(a, x, start, count, nbr, r):
    """r[k] = |x_a - x_b| for the neighbours b = nbr[start[a] + k]; x: any (N, >= 2) array with the
    positions in columns 0 and 1 (the pair loop's gradients read them from its table)."""
    row = start[a]
    for k in range(count[a]):
        b = nbr[row + k]
        dx = x[a, 0] - x[b, 0]
        dy = x[a, 1] - x[b, 1]
        r[k] = math.sqrt(dx * dx + dy * dy)


@numba.njit(cache=True, error_model="numpy")
def reflect_gradients(n_real, parent, flip, grad):
    """Fill the ghost rows of grad (N_GRAD layout) from their parents': d q/d x_j changes sign with a
    mirror in x_j, d v_i/d x_j with mirrors in x_i and x_j."""
    for g in range(parent.size):
        sx = -1.0 if flip[g, 0] else 1.0
        sy = -1.0 if flip[g, 1] else 1.0
        p = parent[g]
        row = n_real + g
        grad[row, 0] = grad[p, 0] * sx
        grad[row, 1] = grad[p, 1] * sy
        grad[row, 2] = grad[p, 2] * sx
        grad[row, 3] = grad[p, 3] * sy
        grad[row, 4] = grad[p, 4] * (sx * sx)
        grad[row, 5] = grad[p, 5] * (sx * sy)
        grad[row, 6] = grad[p, 6] * (sy * sx)
        grad[row, 7] = grad[p, 7] * (sy * sy)


# -- stress treatments ---------------------------------------------------------------------------------
@numba.njit(**INLINE)
def central_stress(g, tax, tay, tbx, tby):
    """g_ab (T_a + T_b).e / 2 (physics §6.6 "central"; its linearisation is eq 19)."""
    return 0.5 * g * (tax + tbx), 0.5 * g * (tay + tby)


@numba.njit(**INLINE)
def fast_speed_along(cs2, bx, by, ex, ey, rho):
    """Fast magnetosonic speed along e (physics §5.3, HL units)."""
    va2 = (bx * bx + by * by) / rho
    be = bx * ex + by * ey
    s = cs2 + va2
    disc = max(s * s - 4.0 * cs2 * be * be / rho, 0.0)
    return math.sqrt(0.5 * (s + math.sqrt(disc)))


@numba.njit(**INLINE)
def artificial_viscosity(alpha_v, v_sig, vdote, rhobar, fbar):
    """Pair viscosity along e, alpha_v (v_sig - v_ab.e) v_ab.e Fbar / rhobar for approaching pairs (physics §5.3)."""
    if vdote < 0.0:
        return alpha_v * (v_sig - vdote) / rhobar * vdote * fbar
    return 0.0


@numba.njit(**INLINE)
def artificial_resistivity(alpha_b, v_sig, rhobar, fbar):
    """Coefficient k of d(B/rho)/dt += k (B_a - B_b), k = alpha_B v_sig Fbar / rhobar^2 (physics §5.3)."""
    return alpha_b * v_sig / (rhobar * rhobar) * fbar


@numba.njit(**INLINE)
def artificial_conduction(alpha_u, pa, pb, ua, ub, rhobar, fbar):
    """Conduction alpha_u sqrt(|P_a - P_b| / rhobar) (u_a - u_b) Fbar / rhobar (physics §5.3)."""
    return alpha_u * math.sqrt(abs(pa - pb) / rhobar) / rhobar * (ua - ub) * fbar


@numba.njit(**INLINE)
def _minmod3(p, q, r):
    """minmod(p, q, r): the smallest in magnitude if all three share a sign, else 0.

    Written without branches (the smallest is positive only if all are, the largest negative only if
    all are): the signs of smooth-flow slopes are noise, so branches on them are mispredicted. Returns exactly the value the branching form returns.
    """
    return max(min(p, min(q, r)), 0.0) + min(max(p, max(q, r)), 0.0)


@numba.njit(**INLINE)
def half_jump(qa, qb, slope):
    """Limited half-spacing change mm(2D, d, 2(2d - D))/2 with D = q_a - q_b, d = slope*ds (physics §6.3)."""
    delta = qa - qb
    return 0.5 * _minmod3(2.0 * delta, slope, 2.0 * (2.0 * slope - delta))


@numba.njit(**INLINE)
def reconstruct(r, rhoa, rhob, pa, pb, vpar_a, vpar_b, drho_a, drho_b, dp_a, dp_b, dv_a, dv_b):
    """Second-order states at the pair midpoint (physics §6.3): rho, P and v_par of R (= a) and L (= b).

    d*_a, d*_b: the slopes along e of rho, P (e.grad q) and v_par (e.(grad v).e) at a and b. v_par is
    reconstructed only where both velocity slopes agree in sign; a non-positive reconstructed rho or P
    falls back to first order. Without branches (selects), so that it vectorises over a chunk of pairs.
    """
    rho_r = rhoa - half_jump(rhoa, rhob, r * drho_a)
    rho_l = rhob + half_jump(rhoa, rhob, r * drho_b)
    p_r = pa - half_jump(pa, pb, r * dp_a)
    p_l = pb + half_jump(pa, pb, r * dp_b)
    agree = dv_a * dv_b > 0.0
    v_r_rec = vpar_a - half_jump(vpar_a, vpar_b, r * dv_a)
    v_l_rec = vpar_b + half_jump(vpar_a, vpar_b, r * dv_b)
    v_r = v_r_rec if agree else vpar_a
    v_l = v_l_rec if agree else vpar_b
    rho_ok = (rho_r > 0.0) & (rho_l > 0.0)
    p_ok = (p_r > 0.0) & (p_l > 0.0)
    return (rho_r if rho_ok else rhoa, rho_l if rho_ok else rhob, p_r if p_ok else pa, p_l if p_ok else pb,
            v_r, v_l)


@numba.njit(**INLINE)
def along(gx, gy, ex, ey):
    """The slope along e of a scalar with gradient (gx, gy)."""
    return gx * ex + gy * ey


@numba.njit(**INLINE)
def along2(gxx, gxy, gyx, gyy, ex, ey):
    """The slope along e of v.e: e.(grad v).e, with (grad v)_ij = d v_i / d x_j."""
    return ex * (gxx * ex + gxy * ey) + ey * (gyx * ex + gyy * ey)


@numba.njit(**INLINE)
def is_shock(vdote, c2a, c2b):
    """First-order switch (physics §6.3): approaching faster than C_SHOCK^-1 of the slower perpendicular speed."""
    return (vdote < 0.0) & ((C_SHOCK * vdote) ** 2 > min(c2a, c2b))  # `&`, not `and`: no branch on vdote's sign


@numba.njit(**INLINE)
def compressive_states(gamma, rho_r, rho_l, p_r, p_l, bperp_a, bperp_b):
    """The sides of the pair's compressive Riemann problem (physics §6.4, eq 9): total pressures
    P_t = P + B_perp^2/2, Lagrangian impedances C = sqrt(rho (gamma P + B_perp^2)) and effective indices
    Gamma = C^2 / (rho P_t), as (P_t, C, Gamma) of L, then of R. B_perp = 0 for hydrodynamics."""
    ptr = p_r + 0.5 * bperp_a * bperp_a
    ptl = p_l + 0.5 * bperp_b * bperp_b
    imp2r = gamma * p_r + bperp_a * bperp_a
    imp2l = gamma * p_l + bperp_b * bperp_b
    return ptl, math.sqrt(rho_l * imp2l), imp2l / ptl, ptr, math.sqrt(rho_r * imp2r), imp2r / ptr


@numba.njit(**INLINE)
def riemann_magnetic_stress(g, p_star, ex, ey, bae, bbe, sqrt_rho_a, sqrt_rho_b, va_perp, vb_perp, ba_perp, bb_perp):
    """g_ab T*.e with B*_perp from the Alfven characteristics (eq 9, physics §6.5, §6.6).

    Returns the force and B_par (the mean of both sides), which sets the Riemann resistivity.
    """
    bpar = 0.5 * (bae + bbe)
    sign_b = 1.0 if bpar >= 0.0 else -1.0
    bperp_star = alfven_field_star(sqrt_rho_b, vb_perp, bb_perp, sqrt_rho_a, va_perp, ba_perp, sign_b)
    pn = -(p_star - 0.5 * bpar * bpar)
    pt = bpar * bperp_star
    return g * (pn * ex + pt * -ey), g * (pn * ey + pt * ex), bpar


@numba.njit(**INLINE)
def riemann_resistivity(bpar, rhobar, fbar):
    """Coefficient of the Riemann solver's dissipative field change, |B_par| rhobar^-5/2 Fbar (physics §6.6)."""
    inv_sqrt = 1.0 / math.sqrt(rhobar)
    return abs(bpar) * inv_sqrt * (inv_sqrt * inv_sqrt) * (inv_sqrt * inv_sqrt) * fbar


# -- magnetic terms ------------------------------------------------------------------------------------
@numba.njit(**INLINE)
def xi_sums(bae, bbe, aa, ab, fa, fb, afa, afb, own_h):
    """The pair's terms of sum_b m_b (B_a/(Om_a rho_a^2) grad W(h_a) + B_b/(Om_b rho_b^2) grad W(h)) . e
    for a and for b, whose product with -xi B_a is the Borve correction ([I15] eq 7).

    own_h: the B_b part uses grad W(h_b) ("symmetric", [NDS]); otherwise grad W(h_a) as printed.
    """
    if own_h:
        return bae * aa + bbe * ab, bbe * ab + bae * aa
    return bae * aa + bbe * (fa * afb), bbe * ab + bae * (fb * afa)


@numba.njit(**INLINE)
def cleaning_flux(psia, psib, aa, ab, ex, ey):
    """The pair's -grad(psi)/rho in conjugate form, (psi_a A_a + psi_b A_b) e (physics §7)."""
    c = psia * aa + psib * ab
    return c * ex, c * ey


# -- energy equation -----------------------------------------------------------------------------------
@numba.njit(**INLINE)
def work_to_heat(vabx, vaby, pfx, pfy, stdx, stdy):
    """-1/2 v_ab.(f_ab - f_ab^standard): the work of the pair force's non-standard part, returned to heat
    (physics §6.8 generalised; makes total energy conserved exactly for xi = 0)."""
    return -0.5 * (vabx * (pfx - stdx) + vaby * (pfy - stdy))
