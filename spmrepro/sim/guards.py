"""Guards: stop on a NaN or a non-positive density, smoothing length or energy.

GUARDS is the table of checks, in the order they are made. `check` runs them all in one parallel pass
(numba) and, only if a particle fails, scans them one by one to name the first failing check and particle,
so the message can name the step, the time and the particle.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba import prange

JIT = dict(cache=True, error_model="numpy")


class GuardError(RuntimeError):
    """The run hit an unphysical state; the message names step, time and particle."""


class Guard(NamedTuple):
    """One check of the state: every component of the State array `field` must be `must_be`, "positive"
    (> 0, so NaN fails) or "finite"; `quantity` names it in the message. adiabatic_only: u is evolved only
    with the energy equation."""

    field: str
    quantity: str
    must_be: str
    adiabatic_only: bool = False

    @property
    def problem(self) -> str:
        return f"{self.quantity} is not {self.must_be}"


# in this order, so the cause is named before its consequences (a bad density spreads NaNs to neighbours'
# velocities within the same step)
GUARDS = (Guard("rho", "density", "positive"), Guard("h", "smoothing length", "positive"),
          Guard("u", "internal energy", "positive", adiabatic_only=True), Guard("b", "B/rho", "finite"),
          Guard("psi", "psi", "finite"), Guard("x", "x", "finite"), Guard("v", "v", "finite"))


def guards_for(adiabatic: bool) -> tuple[Guard, ...]:
    """The checks that apply to a run: u is checked only when it is evolved."""
    return tuple(g for g in GUARDS if adiabatic or not g.adiabatic_only)


def _columns(state, guards) -> tuple[np.ndarray, ...]:
    """Each guard's array as a C-contiguous (N, components) view (one numba type for all)."""
    arrays = (getattr(state, g.field) for g in guards)
    return tuple(np.ascontiguousarray(q[:, None] if q.ndim == 1 else q) for q in arrays)


@numba.njit(parallel=True, **JIT)
def _all_sound(columns, positive):
    """True if every component of every particle passes: columns[c] > 0 where positive[c], else finite."""
    bad = 0
    for i in prange(columns[0].shape[0]):
        sound = True
        for c in range(len(columns)):
            q = columns[c]
            for j in range(q.shape[1]):
                if not (q[i, j] > 0.0 if positive[c] else math.isfinite(q[i, j])):
                    sound = False
        bad += 0 if sound else 1
    return bad == 0


def all_sound(state, adiabatic: bool) -> bool:
    """True if no particle fails a check of GUARDS (one parallel pass; first_bad names the culprit)."""
    guards = guards_for(adiabatic)
    return bool(_all_sound(_columns(state, guards), np.array([g.must_be == "positive" for g in guards])))


def first_bad(state, adiabatic: bool) -> tuple[int, Guard] | None:
    """(particle, guard) of the first failure, check by check in the order of GUARDS, each over all
    particles; None if the state is sound."""
    guards = guards_for(adiabatic)
    for guard, q in zip(guards, _columns(state, guards)):
        sound = q > 0.0 if guard.must_be == "positive" else np.isfinite(q)
        bad = np.flatnonzero(~sound.all(axis=1))
        if bad.size:
            return int(bad[0]), guard
    return None


def check(state, adiabatic: bool) -> None:
    """Raise GuardError naming step, time and the first bad particle."""
    if all_sound(state, adiabatic):
        return
    found = first_bad(state, adiabatic)
    if found is not None:
        i, guard = found
        raise GuardError(f"step {state.step}, t = {state.t:.6g}: particle {i}: {guard.problem} "
                         f"({np.asarray(getattr(state, guard.field)[i]).tolist()})")


# -- the tensile instability ---------------------------------------------------------------------------
def xi_min(beta: float) -> float:
    """The smallest xi with a stable compressible mode at k = pi/dx along B: (1 - beta)/2 for beta < 1, else 0
    (paper eq 26, physics §5)."""
    return max(0.0, 0.5 * (1.0 - beta))


CLUMP_SEPARATION = 0.1   # a near pair: closer than this fraction of the local mean spacing sqrt(m / rho)
CLUMP_FRACTION = 0.01    # stop once this fraction of the particles is in near pairs


@numba.njit(parallel=True, **JIT)
def nearest_in_rows(x, rows, n_real, parent):
    """Per real particle a: the distance to the nearest other particle in its row of `rows` (a
    neighbours.NeighbourList), nbr[start[a] : start[a] + count[a]] (extended indices; x: any (N_ext, >= 2)
    array with the positions in columns 0 and 1; parent: the real particle each ghost images). A ghost counts
    as its parent, except a's own images. A wall mirror of b is never nearer to a than b itself (the normal
    distances add), so the minimum is the nearest real particle, or periodic image, as a k-d tree with
    minimum images finds it. inf for a row with no other particle."""
    start, count, nbr = rows.start, rows.count, rows.nbr
    out = np.empty(n_real)
    for a in prange(n_real):
        d2 = math.inf
        for k in range(start[a], start[a] + count[a]):
            b = nbr[k]
            if b >= n_real and parent[b - n_real] == a:
                continue
            dx = x[a, 0] - x[b, 0]
            dy = x[a, 1] - x[b, 1]
            d2 = min(d2, dx * dx + dy * dy)
        out[a] = math.sqrt(d2)
    return out


def check_clumping(state, separation: np.ndarray) -> None:
    """Stop on the tensile (pairing) instability: raise GuardError once more than CLUMP_FRACTION of the
    particles sit closer than CLUMP_SEPARATION mean spacings to a neighbour.

    SPH pressure between neighbours is repulsive, so in a stable run neighbours stay at about the local
    mean spacing: 1 on the lattice, >= 0.25 behind a 16-fold one-dimensional compression (the beta = 0.1
    colliding-flow plateau), and a shock front leaves them well above CLUMP_SEPARATION. Below xi_min the
    magnetic tension term is attractive at the kernel scale and particles pair up, the separation
    falling to a small fraction of the spacing within a few steps.

    `separation`: per particle, the distance to its nearest neighbour over the local mean spacing
    h / h_fact ~ sqrt(m / rho) (Engine.near_pair_separation): 1 on a square lattice, ~1/sqrt(C) where a shock
    compresses by C along one axis, -> 0 where particles pair up.
    """
    if state.n < 2:
        return
    near = separation < CLUMP_SEPARATION
    if near.mean() > CLUMP_FRACTION:
        a = int(np.argmin(separation))
        close = state.x[near]
        raise GuardError(
            f"step {state.step}, t = {state.t:.6g}: tensile instability: {int(near.sum())} of {state.n} particles "
            f"({100 * near.mean():.1f} %) are in clumps (a neighbour closer than {CLUMP_SEPARATION:g} of the mean "
            f"spacing), in x = [{close[:, 0].min():.4g}, {close[:, 0].max():.4g}], y = [{close[:, 1].min():.4g}, "
            f"{close[:, 1].max():.4g}]; closest pair at particle {a}, x = ({state.x[a, 0]:.4g}, {state.x[a, 1]:.4g})")


def xi_warning(scene) -> str | None:
    """A one-line warning if the scene's xi is below xi_min = (1 - beta)/2 for its smallest initial beta, else None."""
    ph, s = scene.physics, scene.state
    if not ph.magnetic:
        return None
    B2 = s.B[:, 0] ** 2 + s.B[:, 1] ** 2
    if not (B2 > 0).any():
        return None
    pressure = ph.eos.pressure(s.rho, s.u)
    beta = float((2.0 * pressure[B2 > 0] / B2[B2 > 0]).min())   # Heaviside-Lorentz: beta = P / (B^2 / 2)
    if ph.xi >= xi_min(beta):
        return None
    return (f"physics.xi = {ph.xi:g} is below xi_min = (1 - beta)/2 = {xi_min(beta):.4g} for beta = {beta:.4g} "
            "(paper eq 26): expect the tensile instability; the run stops (exit 3) if particles clump")
