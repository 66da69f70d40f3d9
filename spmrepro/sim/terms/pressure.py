"""Kinematics and gas pressure: what every pair loop reads and computes (physics §5.1, §6.6).

The table holds each particle's position, velocity, mass, 1/h, the kernel factor KFAC = C_2 / h^3 (so
F = KFAC f'(r/h)), rho, 1/Omega, A_FAC = 1/(Omega rho^2), P and the fast speed c_f (the signal speed's
base); X and Y first, since forces.row_distances reads positions from columns 0 and 1. Inverses are
precomputed so the pair loop multiplies instead of dividing.

Without a field the stress of each side is T.e = -P e (with one, the magnetic term writes the total
stress). The loop's skeleton sums the pair force into dv/dt and v_ab.e F into div v:
dv_a/dt = sum_b m_b f_ab, div v_a = -sum_b m_b v_ab.e F_a / (Omega_a rho_a).
"""
from .term import F1, F2, Arg, Column, Term

# c_s^2 in the table, for the terms that read it (artificial stress, second-order reconstruction)
SOUND_SPEED2 = Column("CS2", "cs2[a]")
CS2 = Arg("cs2", F1, lambda c: c.cs2)

GAS_STRESS = """
tax = -pa * ex
tay = -pa * ey
tbx = -pb * ex
tby = -pb * ey
"""

TERM = Term(
    "pressure",
    columns=(Column("X", "x_ext[i, 0]"), Column("Y", "x_ext[i, 1]"), Column("VX", "sx * v[a, 0]"),
             Column("VY", "sy * v[a, 1]"), Column("MASS", "m[a]"), Column("INV_H", "1.0 / h[a]"),
             Column("KFAC", "cnorm / (h[a] * h[a] * h[a])"), Column("RHO", "rho[a]"),
             Column("INV_OMEGA", "1.0 / omega[a]"), Column("A_FAC", "1.0 / (omega[a] * rho[a] * rho[a])"),
             Column("PRESS", "P[a]"), Column("CF", "cf[a]")),
    inputs=(Arg("x_ext", F2, lambda c: c.x_ext), Arg("v", F2, lambda c: c.state.v), Arg("m", F1, lambda c: c.state.m),
            Arg("h", F1, lambda c: c.state.h), Arg("rho", F1, lambda c: c.state.rho),
            Arg("omega", F1, lambda c: c.state.omega), Arg("P", F1, lambda c: c.P), Arg("cf", F1, lambda c: c.cf)),
    partner=("MASS", "RHO", "PRESS", "A_FAC", "VX", "VY", "CF"),
    outputs=(Arg("dv", F2), Arg("div_v", F1)),
    rates=(("dv[a, 0]", "tot[FX]"), ("dv[a, 1]", "tot[FY]"),
           ("div_v[a]", "-tot[DIVV] * tab[a, INV_OMEGA] / tab[a, RHO]")),
    code={"force": lambda fx: "" if fx.magnetic else GAS_STRESS},
)
