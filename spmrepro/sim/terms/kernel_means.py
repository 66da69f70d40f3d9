"""The pair means of the dissipative terms: Fbar = (F_a/Omega_a + F_b/Omega_b)/2 and rhobar = (rho_a + rho_b)/2
(physics §5.3, §6.6), for the artificial and the Riemann stress."""
from .term import Term

TERM = Term(
    "kernel_means",
    needs=lambda fx: fx.stress != "central",
    partner=("INV_OMEGA",),
    code={"force": """
fbar = 0.5 * (fa * ioma + fb * w[INV_OMEGA_B + j])
rhobar = 0.5 * (rhoa + rhob)
"""},
)
