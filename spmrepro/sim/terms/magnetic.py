"""The field: magnetic stress, induction and div B (physics §5.1, §5.2; HL units).

The stress of each side is T.e = -(P + B^2/2) e + B (B.e). The ideal induction is
d(B/rho)_a/dt = -1/(Omega_a rho_a^2) sum_b m_b v_ab (B_a.e) F_a, and div B_a = -sum_b m_b (B_ab.e) F_a / (Omega_a rho_a).
A mirror ghost's field has its tangential component reversed (B is a pseudovector; physics §9).
"""
from .term import F1, F2, Arg, Column, PairSum, Term

STRESS = """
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
"""

INDUCTION = """
w[IND_AX + j] = vabx * bae * fa
w[IND_AY + j] = vaby * bae * fa
w[IND_BX + j] = vabx * bbe * fb
w[IND_BY + j] = vaby * bbe * fb
w[DIVB_A + j] = dbe * fa
w[DIVB_B + j] = dbe * fb
"""

TERM = Term(
    "magnetic",
    needs=lambda fx: fx.magnetic,
    columns=(Column("BX", "sy * B[a, 0]"), Column("BY", "sx * B[a, 1]")),
    inputs=(Arg("B", F2, lambda c: c.B),),
    partner=("BX", "BY"),
    scratch=("IND_AX", "IND_AY", "IND_BX", "IND_BY", "DIVB_A", "DIVB_B"),
    sums=(PairSum("INDX", "indx", "IND_AX", "IND_BX"), PairSum("INDY", "indy", "IND_AY", "IND_BY"),
          PairSum("DIVB", "div_ba", "DIVB_A", "DIVB_B")),
    outputs=(Arg("db", F2), Arg("div_B", F1)),
    rates=(("db[a, 0]", "-tab[a, A_FAC] * tot[INDX]"), ("db[a, 1]", "-tab[a, A_FAC] * tot[INDY]"),
           ("div_B[a]", "-tot[DIVB] * tab[a, INV_OMEGA] / tab[a, RHO]")),
    code={"load": "bax = tab[a, BX]\nbay = tab[a, BY]\nba2 = bax * bax + bay * bay\n",
          "force": STRESS, "pair": INDUCTION},
)
