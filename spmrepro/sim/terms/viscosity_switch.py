"""The time-dependent viscosity switch of the artificial stress (Morris & Monaghan 1997; physics §5.4).

Each particle carries its own viscosity coefficient alpha_a (the state's `alpha`), and a pair's viscosity
uses the mean alpha_ab = (alpha_a + alpha_b)/2 in place of the constant physics.alpha[0]. It evolves as

    d alpha_a/dt = -(alpha_a - alpha_min) / tau_a + max(-div v_a, 0) (alpha_max - alpha_a),
    tau_a = h_a / (decay c_f,a),

in the source form of Rosswog et al. (2000): a converging flow drives alpha_a towards alpha_max, and away
from compression it decays to alpha_min over 1/decay smoothing lengths crossed at the fast speed c_f
(the magnetosonic speed with a field). A particle crossing a shock of velocity jump dv at speed v_s gains
about ln((alpha_max - alpha_min)/(alpha_max - alpha)) = dv / v_s, so with alpha_max = 1 the Sod shock
reaches only alpha ~ 0.5 and rings behind; alpha_max = 2 (Rosswog et al. give 1.5 to 2) reaches ~0.9.
Resistivity and conduction keep their constant coefficients.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from .term import F1, Arg, Column, Term


@dataclass(frozen=True)
class ViscositySwitch:
    """alpha_min, the floor alpha decays to; alpha_max, the ceiling compression drives it towards; decay, the
    rate 1/tau in units of c_f / h (the scene's physics.viscosity_switch)."""

    alpha_min: float = 0.1
    alpha_max: float = 2.0
    decay: float = 0.1

    def __post_init__(self):
        if not self.alpha_min >= 0:
            raise InputError(f"physics.viscosity_switch.alpha_min: must be non-negative, got {self.alpha_min!r}")
        if not self.alpha_max > self.alpha_min:
            raise InputError(f"physics.viscosity_switch.alpha_max: must exceed alpha_min = {self.alpha_min!r}, "
                             f"got {self.alpha_max!r}")
        if not self.decay > 0:
            raise InputError(f"physics.viscosity_switch.decay: must be positive, got {self.decay!r}")

    def initial(self, n: int) -> np.ndarray:
        """alpha at the start of a run: the floor everywhere (compression raises it within a few steps)."""
        return np.full(n, self.alpha_min)

    def dalpha_dt(self, alpha, h, c_f, div_v) -> np.ndarray:
        """The module docstring's rate, per particle."""
        return (-(alpha - self.alpha_min) * (self.decay * c_f / h)
                + np.maximum(-div_v, 0.0) * (self.alpha_max - alpha))


TERM = Term(
    "viscosity_switch",
    needs=lambda fx: fx.viscosity_switch,
    columns=(Column("ALPHA", "alpha[a]"),),
    inputs=(Arg("alpha", F1, lambda c: c.state.alpha),),
    partner=("ALPHA",),
    code={"load": "alphaa = tab[a, ALPHA]\n", "force": "alpha_ab = 0.5 * (alphaa + w[ALPHA_B + j])\n"},
)
