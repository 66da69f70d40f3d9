"""The Riemann stress of GSPM (eq 9, physics §6.4-6.6): g_ab T*.e from each pair's Riemann problem.

A pass over the chunk's pairs sets up the compressive problem along e (the states of both sides, first
order or reconstructed, reconstruction.py) and its second-order start (sim/riemann.py); a second iterates
the few pairs whose start is not exact. With a field, B*_perp comes from the Alfven characteristics and
the solver's dissipation of the field is a resistivity |B_par| rhobar^-5/2 Fbar (forces.riemann_resistivity).
"""
from . import reconstruction
from .term import Arg, Column, Term, lines

FIRST_ORDER = """
rho_r = rhoa
rho_l = rhob
p_r = pa
p_l = pb
v_r = vpar_a
v_l = vpar_b
"""


def _indent(text: str, spaces: int) -> str:
    return "".join(" " * spaces + line + "\n" if line else "\n" for line in text.strip("\n").split("\n"))


def solve(fx) -> str:
    if fx.magnetic:
        bperp = "bperp_a = bax * -ey + bay * ex\nbperp_b = w[BX_B + j] * -ey + w[BY_B + j] * ex\n"
    else:
        bperp = "bperp_a = 0.0\nbperp_b = 0.0\n"
    states = reconstruction.STATES if fx.second_order else FIRST_ORDER
    body = lines("""
ex = w[EX + j]
ey = w[EY + j]
rhob = w[RHO_B + j]
pb = w[PRESS_B + j]
vbx = w[VX_B + j]
vby = w[VY_B + j]
vpar_a = vax * ex + vay * ey
vpar_b = vbx * ex + vby * ey
""", bperp, states, """
pt_l, c_l, g_l, pt_r, c_r, g_r = compressive_states(gamma, rho_r, rho_l, p_r, p_l, bperp_a,
                                                    bperp_b)
p_star, iterate = pressure_start(pt_l, v_l, c_l, g_l, pt_r, v_r, c_r, g_r)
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
""")
    return "for j in range(m):\n" + _indent(body, 4) + """for j in range(m):
    if w[ITERATE + j] != 0.0:
        w[P_STAR + j] = iterate_pressure(w[P_STAR + j], w[PT_L + j], w[V_L + j], w[C_L + j],
                                         w[G_L + j], w[PT_R + j], w[V_R + j], w[C_R + j],
                                         w[G_R + j])
"""


def force(fx) -> str:
    if fx.magnetic:
        return """
p_star = w[P_STAR + j]
pfx, pfy, bpar = riemann_magnetic_stress(
    g, p_star, ex, ey, bae, bbe, sqrt_rhoa, w[SQRT_RHO_B + j], vax * -ey + vay * ex,
    vbx * -ey + vby * ex, bax * -ey + bay * ex, bbx * -ey + bby * ex)
kres = riemann_resistivity(bpar, rhobar, fbar)
ddx = kres * (dbx - ex * dbe)
ddy = kres * (dby - ey * dbe)
"""
    return """
p_star = w[P_STAR + j]
pfx = g * (-p_star * ex)
pfy = g * (-p_star * ey)
"""


def _field(fx, *items):
    return items if fx.magnetic else ()


TERM = Term(
    "riemann",
    stress="riemann",
    columns=lambda fx: _field(fx, Column("SQRT_RHO", "math.sqrt(rho[a])")),
    partner=lambda fx: _field(fx, "SQRT_RHO"),
    scratch=("P_STAR", "ITERATE", "PT_L", "V_L", "C_L", "G_L", "PT_R", "V_R", "C_R", "G_R"),
    parameters=(Arg("gamma", "float64", lambda c: c.physics.eos.gamma),),
    code={"load": lambda fx: "sqrt_rhoa = tab[a, SQRT_RHO]\n" if fx.magnetic else "", "solve": solve, "force": force},
)
