"""Guards: stop on a NaN or a non-positive density, smoothing length or energy.

`first_bad` scans the state once (numba) and returns the first offending particle and what is wrong,
so the message can name the step, the time and the particle.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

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


@numba.njit(parallel=True, **JIT)
def all_sound(rho, h, u, check_u, b, psi, x, v):
    """True if no particle fails a check of first_bad (one parallel pass; first_bad names the culprit)."""
    bad = 0
    for i in prange(rho.size):
        sound = (rho[i] > 0.0 and h[i] > 0.0 and (u[i] > 0.0 or not check_u) and math.isfinite(b[i, 0])
                 and math.isfinite(b[i, 1]) and math.isfinite(psi[i]) and math.isfinite(x[i, 0])
                 and math.isfinite(x[i, 1]) and math.isfinite(v[i, 0]) and math.isfinite(v[i, 1]))
        bad += 0 if sound else 1
    return bad == 0


def check(state, adiabatic: bool) -> None:
    """Raise GuardError naming step, time and the first bad particle."""
    arrays = (state.rho, state.h, state.u, adiabatic, state.b, state.psi, state.x, state.v)
    if all_sound(*arrays):
        return
    i, problem = first_bad(*arrays)
    if i >= 0:
        values = {0: state.rho, 1: state.h, 2: state.u, 3: state.b, 4: state.psi, 5: state.x, 6: state.v}[problem]
        raise GuardError(f"step {state.step}, t = {state.t:.6g}: particle {i}: {PROBLEMS[problem]} "
                         f"({np.asarray(values[i]).tolist()})")


# -- the tensile instability ---------------------------------------------------------------------------
def xi_min(beta: float) -> float:
    """The smallest xi with a stable compressible mode at k = pi/dx along B: (1 - beta)/2 for beta < 1, else 0
    (paper eq 26, physics §5)."""
    return max(0.0, 0.5 * (1.0 - beta))


def conserved_energy(state, physics) -> float:
    """The energy the particle equations conserve in the absence of dissipation, xi-term and drag:
    kinetic + magnetic + cleaning + internal, where the isothermal gas's internal energy is
    sum m c^2 ln rho (du = P/rho^2 drho with P = c^2 rho) and tanh gravity adds its potential
    sum m g0 s ln cosh(x/s). Dissipation (Riemann or artificial terms, drag, psi damping) only lowers it;
    the leapfrog's own error is second order in dt and bounded for a stable run.
    """
    s, ph = state, physics
    B = s.B
    e = 0.5 * float((s.m * (s.v[:, 0] ** 2 + s.v[:, 1] ** 2)).sum())
    e += 0.5 * float((s.m * (B[:, 0] ** 2 + B[:, 1] ** 2) / s.rho).sum())
    if ph.eos.adiabatic:
        e += float((s.m * s.u).sum())
    else:
        e += ph.eos.sound_speed ** 2 * float((s.m * np.log(s.rho)).sum())
    if ph.gravity is not None:
        g = ph.gravity
        e += g.g0 * g.scale * float((s.m * np.log(np.cosh(s.x[:, 0] / g.scale))).sum())
    return e


CLUMP_SEPARATION = 0.1   # a near pair: closer than this fraction of the local mean spacing sqrt(m / rho)
CLUMP_FRACTION = 0.01    # stop once this fraction of the particles is in near pairs


@numba.njit(parallel=True, **JIT)
def nearest_in_rows(x, start, count, nbr, n_real, parent):
    """Per real particle a: the distance to the nearest other particle in its neighbour row
    nbr[start[a] : start[a] + count[a]] (extended indices; x: any (N_ext, >= 2) array with the positions in
    columns 0 and 1; parent: the real particle each ghost images). A ghost counts as its parent, except a's
    own images. A wall mirror of b is never nearer to a than b itself (the normal distances add), so the
    minimum is the nearest real particle, or periodic image, as a k-d tree with minimum images finds it.
    inf for a row with no other particle."""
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
