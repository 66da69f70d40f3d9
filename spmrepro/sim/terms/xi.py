"""The xi correction ([I15] eq 7, after Borve): dv_a/dt -= xi B_a sum_b m_b (B_a A_a + B_b A_b).e with
A = F / (Omega rho^2), the magnetic force's term proportional to the discrete div B, taken off xi times.

Its two forms (the generated module's XI_OWN_H, forces.xi_sums): the B_b part with grad W(h_b)
("symmetric", [NDS]) or with grad W(h_a) as printed ("paper"). xi itself multiplies the sum in the
rates' last pass, so it is a parameter of `rates` only.
"""
from .term import Arg, PairSum, Term

TERM = Term(
    "xi",
    needs=lambda fx: fx.xi,
    scratch=("XI_A", "XI_B"),
    sums=(PairSum("XI", "xi_sum", "XI_A", "XI_B", "-"),),
    parameters=(Arg("xi", "float64", lambda c: c.physics.xi, pairs=False),),
    rates=(("dv[a, 0]", "- xi * tab[a, BX] * tot[XI]"), ("dv[a, 1]", "- xi * tab[a, BY] * tot[XI]")),
    code={"pair": """
xi_a, xi_b = xi_sums(bae, bbe, aa, ab, fa, fb, afa, w[A_FAC_B + j], XI_OWN_H)
w[XI_A + j] = xi_a
w[XI_B + j] = xi_b
"""},
)
