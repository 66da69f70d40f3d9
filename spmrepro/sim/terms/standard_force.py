"""The standard pair force (A_a T_a + A_b T_b).e of [I15] eq 7, A = F / (Omega rho^2).

The artificial stress adds its viscosity to it, and the energy equation returns to heat the work of
whatever a pair force adds to it (physics §5.3, §6.8).
"""
from .term import Term

TERM = Term(
    "standard_force",
    needs=lambda fx: fx.stress == "artificial" or fx.adiabatic,
    code={"force": """
stdx = aa * tax + ab * tbx  # the standard (eq 7) pair force
stdy = aa * tay + ab * tby
"""},
)
