"""The terms of the pair loop, one module each; `TERMS` is the order the loop computes them in.

Each module declares one `Term` (term.py): what it reads of a particle and its partner, its scratch rows,
its pair sums, its arguments and its code for each phase of the loop. sim/pairloop.py assembles an effect
set's loop from the terms the set selects (`selected`); a term's code may use what an earlier term in
TERMS computes.
"""
from ...errors import InputError
from . import (artificial, central, cleaning, energy, field_dissipation, kernel_means, magnetic, pressure,
               reconstruction, riemann, standard_force, viscosity_switch, xi)
from .term import Arg, Column, Function, LoopInputs, PairSum, Term

TERMS: tuple[Term, ...] = (
    pressure.TERM,
    xi.TERM,
    magnetic.TERM,
    standard_force.TERM,
    kernel_means.TERM,
    central.TERM,
    viscosity_switch.TERM,
    artificial.TERM,
    reconstruction.TERM,
    riemann.TERM,
    cleaning.TERM,
    field_dissipation.TERM,
    energy.TERM,
)

STRESS_KINDS = tuple(term.stress for term in TERMS if term.stress)  # the choices of physics.stress


def check_stress(kind: str) -> None:
    """Raise InputError naming physics.stress unless `kind` is one of STRESS_KINDS."""
    if kind not in STRESS_KINDS:
        raise InputError(f"physics.stress: {kind!r} is not one of {', '.join(STRESS_KINDS)}")


def selected(effects) -> list[Term]:
    """The terms of this effect set's loop, in TERMS order."""
    return [term for term in TERMS if term.selected(effects)]


__all__ = ["Arg", "Column", "Function", "LoopInputs", "PairSum", "STRESS_KINDS", "TERMS", "Term", "check_stress",
           "selected"]
