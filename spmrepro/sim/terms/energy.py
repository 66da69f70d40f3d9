"""The energy equation (physics §5.3, §6.8): du_a/dt = P_a/(Omega_a rho_a^2) sum_b m_b v_ab.e F_a + heat.

The heat of a pair is the one conjugate to its force: -1/2 v_ab.(f_ab - f_ab^standard), the work of the
force's non-standard part (forces.work_to_heat; total energy is then conserved exactly for xi = 0), plus
the resistive heating of the stress treatment's field dissipation, plus for the artificial stress its
conduction alpha_u sqrt(|P_a - P_b| / rhobar) (u_a - u_b) Fbar / rhobar, which is antisymmetric: a's
side is HEAT_A, b's HEAT_B.
"""
from .term import F1, Arg, Column, PairSum, Term, lines


# u in the table, for the terms that read it (the artificial stress's conduction)
INTERNAL_ENERGY = Column("U", "u[a]")
U = Arg("u", F1, lambda c: c.state.u)


def _conduction(fx, *items):
    return items if fx.stress == "artificial" else ()


def pair(fx) -> str:
    heat = "q = work_to_heat(vabx, vaby, pfx, pfy, stdx, stdy)\n"
    if fx.magnetic and fx.stress == "artificial":
        heat += "q += -0.5 * kres * (dbx * dbx + dby * dby)  # resistive heating\n"
    elif fx.magnetic and fx.stress == "riemann":
        heat += "q += -0.5 * kres * ((dbx - ex * dbe) ** 2 + (dby - ey * dbe) ** 2)  # resistive heating\n"
    if fx.stress == "artificial":
        return lines(heat, """
cond = artificial_conduction(alpha_u, pa, pb, ua, w[U_B + j], rhobar, fbar)
w[HEAT_A + j] = q + cond
w[HEAT_B + j] = q - cond
""")
    return lines(heat, "w[HEAT_A + j] = q")


TERM = Term(
    "energy",
    needs=lambda fx: fx.adiabatic,
    columns=lambda fx: _conduction(fx, INTERNAL_ENERGY),
    inputs=lambda fx: _conduction(fx, U),
    partner=lambda fx: _conduction(fx, "U"),
    scratch=lambda fx: ("HEAT_A",) + _conduction(fx, "HEAT_B"),
    sums=lambda fx: (PairSum("HEAT", "heat", "HEAT_A", "HEAT_B" if fx.stress == "artificial" else "HEAT_A"),),
    parameters=lambda fx: _conduction(fx, Arg("alpha_u", "float64", lambda c: c.physics.alpha[2])),
    outputs=(Arg("du", F1),),
    rates=(("du[a]", "tab[a, PRESS] * tab[a, A_FAC] * tot[DIVV] + tot[HEAT]"),),
    code={"load": lambda fx: "ua = tab[a, U]\n" if fx.stress == "artificial" else "", "pair": pair},
)
