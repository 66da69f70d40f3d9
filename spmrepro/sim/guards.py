"""Guards: stop on a NaN or a non-positive density, smoothing length or energy (issue 4 item 6).

`first_bad` scans the state once (numba) and returns the first offending particle and what is wrong,
so the message can name the step, the time and the particle.
"""
from __future__ import annotations

import math

import numba
import numpy as np

JIT = dict(cache=True, error_model="numpy")

PROBLEMS = ("density is not positive", "smoothing length is not positive", "internal energy is not positive",
            "B/rho is not finite", "psi is not finite", "x is not finite", "v is not finite")


class GuardError(RuntimeError):
    """The run hit an unphysical state; the message names step, time and particle."""


@numba.njit(**JIT)
def first_bad(rho, h, u, check_u, b, psi, x, v):
    """(particle, problem index into PROBLEMS), or (-1, -1) if the state is sound.

    The checks run in the order of PROBLEMS, each over all particles, so the cause is named before its
    consequences (a bad density spreads NaNs to neighbours' velocities within the same step).
    """
    n = rho.size
    for i in range(n):
        if not rho[i] > 0.0:
            return i, 0
    for i in range(n):
        if not h[i] > 0.0:
            return i, 1
    if check_u:
        for i in range(n):
            if not u[i] > 0.0:
                return i, 2
    for i in range(n):
        if not (math.isfinite(b[i, 0]) and math.isfinite(b[i, 1])):
            return i, 3
    for i in range(n):
        if not math.isfinite(psi[i]):
            return i, 4
    for i in range(n):
        if not (math.isfinite(x[i, 0]) and math.isfinite(x[i, 1])):
            return i, 5
    for i in range(n):
        if not (math.isfinite(v[i, 0]) and math.isfinite(v[i, 1])):
            return i, 6
    return -1, -1


def check(state, adiabatic: bool) -> None:
    """Raise GuardError naming step, time and the first bad particle."""
    i, problem = first_bad(state.rho, state.h, state.u, adiabatic, state.b, state.psi, state.x, state.v)
    if i >= 0:
        values = {0: state.rho, 1: state.h, 2: state.u, 3: state.b, 4: state.psi, 5: state.x, 6: state.v}[problem]
        raise GuardError(f"step {state.step}, t = {state.t:.6g}: particle {i}: {PROBLEMS[problem]} "
                         f"({np.asarray(values[i]).tolist()})")
