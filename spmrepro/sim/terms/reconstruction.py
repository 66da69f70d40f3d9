"""Second-order reconstruction of the Riemann states (physics §6.3), with the first-order switch at shocks.

`gradients` computes grad rho, grad P and grad v per particle (pack's VOL = m/rho is its weight); the
Riemann stress's states at the pair midpoint are then limited extrapolations along e (forces.reconstruct,
`STATES`), except where a pair approaches faster than the switch allows (forces.is_shock).
"""
from .pressure import CS2, SOUND_SPEED2
from .term import COUNT, F2, KID, N_REAL, NBR, START, TAB, Arg, Column, Function, Term

GRADIENTS = '''

@numba.njit(**PAIR_JIT)
def gradients(n_real, tab, start, count, nbr, kid, grad):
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
'''

# the states R (= a) and L (= b) of the Riemann stress's problem (riemann.py's solve pass)
STATES = """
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
"""

GRAD = Arg("grad", F2, lambda c: c.grad)

TERM = Term(
    "reconstruction",
    needs=lambda fx: fx.second_order,
    columns=(SOUND_SPEED2, Column("VOL", "m[a] / rho[a]")),
    inputs=(CS2,),
    partner=("CS2",),
    scratch=tuple(f"GRAD_B{i}" for i in range(8)),
    arrays=(GRAD,),
    functions=(Function("gradients", GRADIENTS, (N_REAL, TAB, START, COUNT, NBR, KID, GRAD)),),
    code={"load": "cs2a = tab[a, CS2]\n" + "".join(f"ga{i} = grad[a, {i}]\n" for i in range(8)),
          "gather": "".join(f"w[GRAD_B{i} + j] = grad[b, {i}]\n" for i in range(8))},
)
