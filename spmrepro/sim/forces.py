"""The pair loops: gradients for reconstruction, and every rate of change (spec §5, §6, §7).

One numba loop, parallel over real particles a; each a gathers over its neighbours b, so no writes
race. Pair terms are written so that the a-b and b-a evaluations are exact negatives (total momentum
is then conserved to round-off for xi = 0). Magnetic fields are HL units (no 4 pi).

Notation (spec §3, §5.3, §6.6): e = (x_a - x_b)/r, F_a = dW/dr(r, h_a) <= 0,
A_a = F_a / (Omega_a rho_a^2), g_ab = A_a + A_b, Fbar = (F_a/Omega_a + F_b/Omega_b)/2,
T.e = -(P + B^2/2) e + B (B.e).

Stress treatments (the pair force per unit m_b, before the xi term):
  CENTRAL     g_ab (T_a + T_b).e / 2                             (spec §6.6 "central", linear = eq 19)
  ARTIFICIAL  (A_a T_a + A_b T_b).e + viscosity                  (eq 7 + spec §5.3)
  RIEMANN     g_ab T*.e,  T*.e = -(P*_t - B_par^2/2) e + B_par B*_perp e_perp   (eq 9, spec §6.6)
The energy equation is the one conjugate to each force (spec §5.3 ideal term, plus
-1/2 sum m_b v_ab.(f_ab - f_ab^standard), which returns to heat the work of the non-standard part of the
pair force: spec §6.8 generalised so that total energy is conserved exactly for xi = 0).
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from ..kernels import shape_d1
from .riemann import alfven_star, total_pressure_star

JIT = dict(cache=True, error_model="numpy")

CENTRAL, ARTIFICIAL, RIEMANN = 0, 1, 2
STRESS_KINDS = {"central": CENTRAL, "artificial": ARTIFICIAL, "riemann": RIEMANN}
C_SHOCK = 3.0  # [I02] first-order switch (spec §6.3)

# gradient layout: d rho/dx, d rho/dy, dP/dx, dP/dy, dvx/dx, dvx/dy, dvy/dx, dvy/dy
N_GRAD = 8


@numba.njit(parallel=True, **JIT)
def gradients(n_real, x, v, m, h, rho, P, start, nbr, kid, cnorm, grad):
    """(grad q)_a = sum_b m_b/rho_b (q_b - q_a) grad_a W_ab(h_a) for q = rho, P, v_x, v_y (spec §6.3)."""
    for a in prange(n_real):
        ha = h[a]
        acc = np.zeros(N_GRAD)
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = math.sqrt(dx * dx + dy * dy)
            fa = cnorm / (ha * ha * ha) * shape_d1(kid, r / ha)
            if fa == 0.0 or r == 0.0:
                continue
            wx = m[b] / rho[b] * fa * dx / r
            wy = m[b] / rho[b] * fa * dy / r
            dq = rho[b] - rho[a]
            acc[0] += dq * wx
            acc[1] += dq * wy
            dq = P[b] - P[a]
            acc[2] += dq * wx
            acc[3] += dq * wy
            dq = v[b, 0] - v[a, 0]
            acc[4] += dq * wx
            acc[5] += dq * wy
            dq = v[b, 1] - v[a, 1]
            acc[6] += dq * wx
            acc[7] += dq * wy
        for i in range(N_GRAD):
            grad[a, i] = acc[i]


@numba.njit(inline="always")
def _minmod3(p, q, r):
    if p > 0.0 and q > 0.0 and r > 0.0:
        return min(p, min(q, r))
    if p < 0.0 and q < 0.0 and r < 0.0:
        return max(p, max(q, r))
    return 0.0


@numba.njit(inline="always")
def _half_jump(qa, qb, slope):
    """Limited half-spacing change mm(2D, d, 2(2d - D))/2 with D = q_a - q_b, d = slope*ds (spec §6.3)."""
    delta = qa - qb
    return 0.5 * _minmod3(2.0 * delta, slope, 2.0 * (2.0 * slope - delta))


@numba.njit(inline="always")
def _fast_speed_along(cs2, bx, by, ex, ey, rho):
    """Fast magnetosonic speed along e (spec §5.3, HL units)."""
    va2 = (bx * bx + by * by) / rho
    be = bx * ex + by * ey
    s = cs2 + va2
    disc = max(s * s - 4.0 * cs2 * be * be / rho, 0.0)
    return math.sqrt(0.5 * (s + math.sqrt(disc)))


@numba.njit(parallel=True, **JIT)
def rates(n_real, x, v, m, h, rho, omega, B, P, cs2, cf, u, psi, grad, start, nbr, kid, cnorm,
          stress, xi, gamma, adiabatic, cleaning, second_order, alpha_v, alpha_b, alpha_u,
          dv, db, du, divB, divv, vsig):
    """Accumulate dv/dt, d(B/rho)/dt, du/dt, div B, div v and the timestep signal speed for a < n_real.

    gamma: adiabatic index used in the reconstructed sound speed (1 for isothermal, P = c^2 rho).
    alpha_v, alpha_b, alpha_u: artificial viscosity/resistivity/conductivity (used by ARTIFICIAL only).
    Cleaning adds -grad(psi)/rho to d(B/rho)/dt in the conjugate form of spec §7.
    """
    for a in prange(n_real):
        ha = h[a]
        rhoa = rho[a]
        oma = omega[a]
        bax = B[a, 0]
        bay = B[a, 1]
        ba2 = bax * bax + bay * bay
        vax = v[a, 0]
        vay = v[a, 1]
        fx = 0.0
        fy = 0.0
        xi_sum = 0.0
        indx = 0.0
        indy = 0.0
        dissx = 0.0
        dissy = 0.0
        div_b = 0.0
        div_v = 0.0
        heat = 0.0
        vmax = 0.0
        for k in range(start[a], start[a + 1]):
            b = nbr[k]
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            r = math.sqrt(dx * dx + dy * dy)
            hb = h[b]
            fa = cnorm / (ha * ha * ha) * shape_d1(kid, r / ha)
            fb = cnorm / (hb * hb * hb) * shape_d1(kid, r / hb)
            if (fa == 0.0 and fb == 0.0) or r == 0.0:
                continue
            ex = dx / r
            ey = dy / r
            rhob = rho[b]
            omb = omega[b]
            mb = m[b]
            aa = fa / (oma * rhoa * rhoa)
            ab = fb / (omb * rhob * rhob)
            g = aa + ab
            bbx = B[b, 0]
            bby = B[b, 1]
            bae = bax * ex + bay * ey
            bbe = bbx * ex + bby * ey
            vabx = vax - v[b, 0]
            vaby = vay - v[b, 1]
            vdote = vabx * ex + vaby * ey
            pta = P[a] + 0.5 * ba2
            ptb = P[b] + 0.5 * (bbx * bbx + bby * bby)
            tax = -pta * ex + bax * bae
            tay = -pta * ey + bay * bae
            tbx = -ptb * ex + bbx * bbe
            tby = -ptb * ey + bby * bbe
            stdx = aa * tax + ab * tbx
            stdy = aa * tay + ab * tby
            if stress == CENTRAL:
                pfx = 0.5 * g * (tax + tbx)
                pfy = 0.5 * g * (tay + tby)
            elif stress == ARTIFICIAL:
                pfx = stdx
                pfy = stdy
                fbar = 0.5 * (fa / oma + fb / omb)
                rhobar = 0.5 * (rhoa + rhob)
                vfa = _fast_speed_along(cs2[a], bax, bay, ex, ey, rhoa)
                vfb = _fast_speed_along(cs2[b], bbx, bby, ex, ey, rhob)
                if vdote < 0.0:
                    visc = alpha_v * (0.5 * (vfa + vfb) - vdote) / rhobar * vdote * fbar
                    pfx += visc * ex
                    pfy += visc * ey
                kres = alpha_b * 0.5 * (vfa + vfb) / (rhobar * rhobar) * fbar
                dbx = bax - bbx
                dby = bay - bby
                dissx += mb * kres * dbx
                dissy += mb * kres * dby
                if adiabatic:
                    heat -= 0.5 * mb * kres * (dbx * dbx + dby * dby)
                    vsig_u = math.sqrt(abs(P[a] - P[b]) / rhobar)
                    heat += mb * alpha_u * vsig_u / rhobar * (u[a] - u[b]) * fbar
            else:
                epx = -ey
                epy = ex
                bpar = 0.5 * (bae + bbe)
                sign_b = 1.0 if bpar >= 0.0 else -1.0
                bperp_a = bax * epx + bay * epy
                bperp_b = bbx * epx + bby * epy
                vpar_a = vax * ex + vay * ey
                vpar_b = v[b, 0] * ex + v[b, 1] * ey
                rho_r = rhoa
                rho_l = rhob
                p_r = P[a]
                p_l = P[b]
                v_r = vpar_a
                v_l = vpar_b
                if second_order:
                    cpa = math.sqrt(cs2[a] + bperp_a * bperp_a / rhoa)
                    cpb = math.sqrt(cs2[b] + bperp_b * bperp_b / rhob)
                    if C_SHOCK * (-vdote) <= min(cpa, cpb):
                        rho_r = rhoa - _half_jump(rhoa, rhob, r * (grad[a, 0] * ex + grad[a, 1] * ey))
                        rho_l = rhob + _half_jump(rhoa, rhob, r * (grad[b, 0] * ex + grad[b, 1] * ey))
                        p_r = P[a] - _half_jump(P[a], P[b], r * (grad[a, 2] * ex + grad[a, 3] * ey))
                        p_l = P[b] + _half_jump(P[a], P[b], r * (grad[b, 2] * ex + grad[b, 3] * ey))
                        sva = (ex * (grad[a, 4] * ex + grad[a, 5] * ey) + ey * (grad[a, 6] * ex + grad[a, 7] * ey))
                        svb = (ex * (grad[b, 4] * ex + grad[b, 5] * ey) + ey * (grad[b, 6] * ex + grad[b, 7] * ey))
                        if sva * svb > 0.0:
                            v_r = vpar_a - _half_jump(vpar_a, vpar_b, r * sva)
                            v_l = vpar_b + _half_jump(vpar_a, vpar_b, r * svb)
                        if rho_r <= 0.0 or rho_l <= 0.0:
                            rho_r = rhoa
                            rho_l = rhob
                        if p_r <= 0.0 or p_l <= 0.0:
                            p_r = P[a]
                            p_l = P[b]
                ptr = p_r + 0.5 * bperp_a * bperp_a
                ptl = p_l + 0.5 * bperp_b * bperp_b
                c2r = gamma * p_r / rho_r + bperp_a * bperp_a / rho_r
                c2l = gamma * p_l / rho_l + bperp_b * bperp_b / rho_l
                cr = math.sqrt(rho_r * c2r)
                cl = math.sqrt(rho_l * c2l)
                p_star, _ = total_pressure_star(ptl, v_l, cl, rho_l * c2l / ptl, ptr, v_r, cr, rho_r * c2r / ptr)
                vperp_a = vax * epx + vay * epy
                vperp_b = v[b, 0] * epx + v[b, 1] * epy
                _, bperp_star = alfven_star(rhob, vperp_b, bperp_b, rhoa, vperp_a, bperp_a, sign_b)
                pn = -(p_star - 0.5 * bpar * bpar)
                pt = bpar * bperp_star
                pfx = g * (pn * ex + pt * epx)
                pfy = g * (pn * ey + pt * epy)
                fbar = 0.5 * (fa / oma + fb / omb)
                rhobar = 0.5 * (rhoa + rhob)
                kres = abs(bpar) / math.sqrt(rhobar) / (rhobar * rhobar) * fbar
                dbx = bax - bbx
                dby = bay - bby
                dbe = dbx * ex + dby * ey
                dpx = dbx - ex * dbe
                dpy = dby - ey * dbe
                dissx += mb * kres * dpx
                dissy += mb * kres * dpy
                if adiabatic:
                    heat -= 0.5 * mb * kres * (dpx * dpx + dpy * dpy)
            fx += mb * pfx
            fy += mb * pfy
            if adiabatic:
                heat -= 0.5 * mb * (vabx * (pfx - stdx) + vaby * (pfy - stdy))
            xi_sum += mb * (bae * aa + bbe * fa / (omb * rhob * rhob))
            indx += mb * vabx * bae * fa
            indy += mb * vaby * bae * fa
            div_b += mb * ((bax - bbx) * ex + (bay - bby) * ey) * fa
            div_v += mb * vdote * fa
            if cleaning:
                cl_ = mb * (psi[a] * aa + psi[b] * ab)
                dissx -= cl_ * ex
                dissy -= cl_ * ey
            s = 0.5 * (cf[a] + cf[b]) + abs(vdote)
            if s > vmax:
                vmax = s
        dv[a, 0] = fx - xi * bax * xi_sum
        dv[a, 1] = fy - xi * bay * xi_sum
        inv = 1.0 / (oma * rhoa * rhoa)
        db[a, 0] = -inv * indx + dissx
        db[a, 1] = -inv * indy + dissy
        divB[a] = -div_b / (oma * rhoa)
        divv[a] = -div_v / (oma * rhoa)
        if adiabatic:
            du[a] = P[a] * inv * div_v + heat
        vsig[a] = vmax
