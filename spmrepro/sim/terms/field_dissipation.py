"""The non-ideal change of B/rho: the stress treatment's field dissipation (k (B_a - B_b) for the artificial
stress, its part normal to e for the Riemann stress) and cleaning's flux, summed without the ideal
induction's 1/(Omega rho^2) (physics §5.3, §6.7, §7).

Present whenever a term contributes to it: a dissipative stress with a field, or cleaning.
"""
from .term import PairSum, Term


def pair(fx) -> str:
    parts = {"x": [], "y": []}
    for axis in parts:
        if fx.stress != "central":
            parts[axis].append(f"dd{axis}")
        if fx.cleaning:
            parts[axis].append(f"- cl{axis}" if parts[axis] else f"-cl{axis}")
    return "".join(f"w[DIS_{axis.upper()} + j] = {' '.join(terms)}\n" for axis, terms in parts.items())


TERM = Term(
    "field_dissipation",
    needs=lambda fx: fx.magnetic and (fx.stress != "central" or fx.cleaning),
    scratch=("DIS_X", "DIS_Y"),
    sums=(PairSum("DISX", "dissx", "DIS_X", "DIS_X", "-"), PairSum("DISY", "dissy", "DIS_Y", "DIS_Y", "-")),
    rates=(("db[a, 0]", "+ tot[DISX]"), ("db[a, 1]", "+ tot[DISY]")),
    code={"pair": pair},
)
