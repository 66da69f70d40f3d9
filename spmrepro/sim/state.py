"""Particle state as a structure of arrays, the simulation box, and lattice set-up (physics §1, §9, §10).

Magnetic fields are stored in Heaviside-Lorentz units (physics §1: B_HL = B_G / sqrt(4 pi)), so no 4 pi
appears in the particle loops; `gauss_to_hl` / `hl_to_gauss` convert at set-up and output.
The evolved field variable is b = B / rho (physics §5.2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..errors import InputError

SQRT_4PI = math.sqrt(4.0 * math.pi)

PERIODIC, WALL = 0, 1
BOUNDARY_KINDS = {"periodic": PERIODIC, "wall": WALL}


def gauss_to_hl(B):
    """Gaussian field -> Heaviside-Lorentz field (physics §1)."""
    return np.asarray(B, dtype=float) / SQRT_4PI


def hl_to_gauss(B):
    """Heaviside-Lorentz field -> Gaussian field (physics §1)."""
    return np.asarray(B, dtype=float) * SQRT_4PI


@dataclass(frozen=True)
class Box:
    """Axis-aligned 2D box [lo, hi) with a boundary kind per axis (PERIODIC or WALL, physics §9)."""

    lo: tuple[float, float]
    hi: tuple[float, float]
    boundary: tuple[int, int] = (PERIODIC, PERIODIC)

    def __post_init__(self):
        for axis in range(2):
            if not self.hi[axis] > self.lo[axis]:
                raise InputError(f"box: hi[{axis}] = {self.hi[axis]!r} must exceed lo[{axis}] = {self.lo[axis]!r}")
            if self.boundary[axis] not in (PERIODIC, WALL):
                raise InputError(f"box.boundary[{axis}]: unknown kind {self.boundary[axis]!r}")

    @property
    def length(self) -> np.ndarray:
        return np.array(self.hi, dtype=float) - np.array(self.lo, dtype=float)

    def wrap(self, x: np.ndarray) -> None:
        """Map positions back into the box along periodic axes, in place."""
        from .leapfrog import wrap_axis  # numba; numpy's floored remainder bit for bit

        for axis in range(2):
            if self.boundary[axis] == PERIODIC:
                wrap_axis(x, axis, self.lo[axis], self.hi[axis] - self.lo[axis])


    def reflect(self, x: np.ndarray, *vectors: np.ndarray) -> None:
        """Mirror particles that crossed a wall back inside (x -> 2 x_wall - x) and reverse the normal
        component of each of `vectors` (velocity, acceleration) for them, in place (physics §9 walls)."""
        for axis in range(2):
            if self.boundary[axis] != WALL:
                continue
            for wall, crossed in ((self.lo[axis], x[:, axis] < self.lo[axis]),
                                  (self.hi[axis], x[:, axis] > self.hi[axis])):
                if crossed.any():
                    x[crossed, axis] = 2.0 * wall - x[crossed, axis]
                    for vector in vectors:
                        vector[crossed, axis] *= -1.0


@dataclass
class State:
    """Evolved and derived per-particle arrays (N rows), plus time and step count.

    Evolved: x (N,2), v (N,2), b = B/rho (N,2, HL units), u (N,) specific internal energy (adiabatic
    runs; zeros otherwise), psi (N,) cleaning field (zeros without cleaning), alpha (N,) the viscosity
    coefficient of the artificial stress's switch (None without it).
    Derived by the density solve: rho, h, omega (grad-h factor, physics §4).
    """

    x: np.ndarray
    v: np.ndarray
    m: np.ndarray
    h: np.ndarray
    b: np.ndarray
    u: np.ndarray
    psi: np.ndarray
    rho: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray | None = None
    t: float = 0.0
    step: int = 0

    @property
    def n(self) -> int:
        return self.m.size

    @property
    def B(self) -> np.ndarray:
        """Magnetic field, HL units, B = rho b."""
        return self.rho[:, None] * self.b

    def arrays(self) -> dict[str, np.ndarray]:
        return {f.name: getattr(self, f.name) for f in fields(self)
                if f.name not in ("t", "step") and getattr(self, f.name) is not None}

    def copy(self) -> "State":
        return State(**{k: a.copy() for k, a in self.arrays().items()}, t=self.t, step=self.step)


def lattice_positions(box: Box, shape: tuple[int, int]) -> np.ndarray:
    """Square/rectangular lattice offset half a spacing from the box edges (physics §10), shape (nx*ny, 2)."""
    nx, ny = shape
    if nx < 1 or ny < 1:
        raise InputError(f"particles.lattice: need positive counts, got {list(shape)!r}")
    dx = (box.hi[0] - box.lo[0]) / nx
    dy = (box.hi[1] - box.lo[1]) / ny
    gx = box.lo[0] + (np.arange(nx) + 0.5) * dx
    gy = box.lo[1] + (np.arange(ny) + 0.5) * dy
    X, Y = np.meshgrid(gx, gy, indexing="ij")
    return np.ascontiguousarray(np.stack([X.ravel(), Y.ravel()], axis=1))


def particle_state(x: np.ndarray, box: Box, rho0: float, h_fact: float) -> State:
    """Equal-mass particles at rest at positions x filling `box` at density rho0: m = rho0 A / N and
    h = h_fact sqrt(A / N) (A the box area; h_fact dx on a square lattice); v, b, u, psi zero."""
    if not rho0 > 0:
        raise InputError(f"initial.density: must be positive, got {rho0!r}")
    if not h_fact > 0:
        raise InputError(f"h_fact: must be positive, got {h_fact!r}")
    n = x.shape[0]
    cell = (box.hi[0] - box.lo[0]) * (box.hi[1] - box.lo[1]) / n
    return State(
        x=np.ascontiguousarray(x, dtype=float),
        v=np.zeros((n, 2)),
        m=np.full(n, rho0 * cell),
        h=np.full(n, h_fact * math.sqrt(cell)),
        b=np.zeros((n, 2)),
        u=np.zeros(n),
        psi=np.zeros(n),
        rho=np.full(n, rho0),
        omega=np.ones(n),
    )


def uniform_state(box: Box, shape: tuple[int, int], rho0: float, h_fact: float, velocity=(0.0, 0.0),
                  B_hl=(0.0, 0.0), u0: float = 0.0) -> State:
    """A uniform lattice state: m = rho0 dx dy, h = h_fact sqrt(dx dy), v, B (HL) and u uniform."""
    state = particle_state(lattice_positions(box, shape), box, rho0, h_fact)
    state.v[:] = velocity
    state.b[:] = np.asarray(B_hl, dtype=float) / rho0
    state.u[:] = u0
    return state
