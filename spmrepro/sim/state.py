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


LATTICE_KINDS = ("square", "hexagonal")
HEX_FIT = 1e-6  # relative mismatch allowed between the box height and ny hexagonal row spacings


def lattice_positions(box: Box, shape: tuple[int, int], kind: str = "square") -> np.ndarray:
    """Particle positions of a lattice filling the box, shape (nx*ny, 2) (physics §10).

    square: the rectangular lattice of nx x ny points offset half a spacing from the box edges.
    hexagonal: ny rows of nx particles spaced a = L_x/nx along x, every other row offset by a/2 (rows at
    x = lo + (i + 1/4) a and lo + (i + 3/4) a, so the columns of distinct x are spaced a/2 with half a column
    from each edge), rows dy = L_y/ny apart; a triangular lattice when dy = a sqrt(3)/2, which the box must
    give to HEX_FIT, with ny even and both axes periodic so the periodic images continue it.
    """
    nx, ny = shape
    if nx < 1 or ny < 1:
        raise InputError(f"particles.lattice: need positive counts, got {list(shape)!r}")
    if kind not in LATTICE_KINDS:
        raise InputError(f"particles.lattice_kind: unknown kind {kind!r} (choose from {', '.join(LATTICE_KINDS)})")
    dx = (box.hi[0] - box.lo[0]) / nx
    dy = (box.hi[1] - box.lo[1]) / ny
    if kind == "hexagonal":
        _check_hexagonal(box, nx, ny, dx, dy)
        gx = box.lo[0] + (np.arange(nx) + 0.25) * dx
        gy = box.lo[1] + (np.arange(ny) + 0.5) * dy
        X = gx[:, None] + 0.5 * dx * (np.arange(ny) % 2)[None, :]
        Y = np.broadcast_to(gy[None, :], X.shape)
        return np.ascontiguousarray(np.stack([X.ravel(), Y.ravel()], axis=1))
    gx = box.lo[0] + (np.arange(nx) + 0.5) * dx
    gy = box.lo[1] + (np.arange(ny) + 0.5) * dy
    X, Y = np.meshgrid(gx, gy, indexing="ij")
    return np.ascontiguousarray(np.stack([X.ravel(), Y.ravel()], axis=1))


def _check_hexagonal(box: Box, nx: int, ny: int, dx: float, dy: float) -> None:
    if box.boundary != (PERIODIC, PERIODIC):
        raise InputError("box.boundary: the hexagonal lattice needs [periodic, periodic] (a wall's mirror images "
                         "of offset rows are not the lattice)")
    if ny % 2:
        raise InputError(f"particles.lattice: the hexagonal lattice in a periodic box needs an even number of rows, "
                         f"got ny = {ny}")
    height = ny * dx * math.sqrt(3.0) / 2.0
    if abs(dy * ny - height) > HEX_FIT * height:
        raise InputError(f"box.hi[1]: the box height {dy * ny!r} does not hold the {ny} rows of the hexagonal "
                         f"lattice of spacing {dx!r} along x (particles.lattice {[nx, ny]}): the height must be "
                         f"{ny} x {dx!r} x sqrt(3)/2 = {height!r}, box.hi[1] = {box.lo[1] + height!r}")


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
