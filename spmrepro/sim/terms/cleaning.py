"""Dedner cleaning's force on the field: -grad(psi)/rho in conjugate form, (psi_a A_a + psi_b A_b) e (physics §7).

Its sum enters d(B/rho)/dt through the field's non-ideal change (field_dissipation.py); d psi/dt itself is
computed per particle after the pair loop (effects.Cleaning). A mirror ghost's psi is reversed (div B is
odd under the mirror).
"""
from .term import F1, Arg, Column, Term

TERM = Term(
    "cleaning",
    needs=lambda fx: fx.cleaning,
    columns=(Column("PSI", "sx * sy * psi[a]"),),
    inputs=(Arg("psi", F1, lambda c: c.state.psi),),
    partner=("PSI",),
    code={"load": "psia = tab[a, PSI]\n", "pair": "clx, cly = cleaning_flux(psia, w[PSI_B + j], aa, ab, ex, ey)\n"},
)
