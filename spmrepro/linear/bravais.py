"""Bravais lattices in 2D and 3D and the lattice sums psi, phi, Psi on them (paper eqs 22-24, any lattice).

Spacing convention: every lattice has one particle per cell of volume dx^d (area dx^2 in 2D), the number
density of the square or simple cubic lattice of spacing dx. Lengths are in units of dx, wavevectors in
units of pi/dx, so h/dx means the same on every lattice: it is the engine's h_fact in
h = h_fact (m/rho)^(1/d), and the same number of neighbours lies within the kernel's support (to the
lattice's discreteness). The nearest-neighbour distance is then 1 (square, sc), (2/sqrt 3)^(1/2) = 1.0746
(hexagonal), 2^(1/3) sqrt(3)/2 = 1.0911 (bcc) and 4^(1/3)/sqrt 2 = 1.1225 (fcc).

For a lattice vector r (both r and -r are lattice vectors: every Bravais lattice has inversion symmetry),
d_mu W is odd and d_mu d_nu W even in r, and sum_r d_mu W = 0, so with s^mu = sum (m0/rho0) sin(k.r) d_mu W

    psi = i s,   phi = -i s,   Psi^{mu nu} = sum (m0/rho0) 2 sin^2(k.r/2) d_mu d_nu W,

taken over one of each pair +-r (times 2) and vectorised over the wavevectors: a (n_k x n_r) matrix of
phases times the (n_r x d) and (n_r x d^2) kernel derivatives. 2 sin^2(k.r/2) is 1 - cos k.r without its
cancellation at small k. The square lattice's factorised sums (`spmrepro.linear.lattice`) are the same
numbers by another route.

With a variable smoothing length h = h_fact (m/rho)^(1/d) (grad-h SPH) the h-derivatives enter: with
W = C h^-d f(r/h) and W' = dW/dr,

    d_h W = -(d W + r W')/h,   d_h W' = -((d + 1) W' + r W'')/h,
    d_h^2 W = (d (d + 1) W + 2 (d + 1) r W' + r^2 W'')/h^2,
    s_h^mu = sum (m0/rho0) sin(k.r) d_h d_mu W,   sigma_h = sum (m0/rho0) d_h W,   sigma_hh likewise,
    Omega0 = 1 + (h/d) sigma_h                       (self term r = 0 included in sigma_h, sigma_hh).
"""
from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..kernels import get_kernel
from .lattice import GradHSums, LatticeSums

LATTICE_NORMS = ("sph", "cell")
K_CHUNK = 2048  # wavevectors per block of the phase matrix (bounds its memory to K_CHUNK x n_r doubles)


@dataclass(frozen=True)
class Lattice:
    """A Bravais lattice, one particle per cell (`make_lattice` scales the cell to volume dx^d = 1).

    primitive: rows a_i (d x d), units dx. reciprocal: rows b_i with a_i . b_j = 2 delta_ij, i.e. the
    reciprocal vectors 2 pi a*_i in units of pi/dx, the units of every wavevector here. points: the first
    Brillouin zone's high-symmetry points by their conventional names, Cartesian, units pi/dx.
    """

    name: str
    primitive: np.ndarray
    points: dict = field(default_factory=dict)

    @property
    def dim(self) -> int:
        return self.primitive.shape[0]

    @property
    def reciprocal(self) -> np.ndarray:
        return 2.0 * np.linalg.inv(self.primitive).T

    @property
    def cell_volume(self) -> float:
        return abs(float(np.linalg.det(self.primitive)))

    def vectors(self, radius: float) -> tuple[np.ndarray, np.ndarray]:
        """(integer coefficients n, Cartesian vectors r = n . primitive) of every lattice vector with
        0 < |r| <= radius, one of each pair +-r (the first non-zero coefficient positive)."""
        span = [int(math.floor(radius * np.linalg.norm(b) / 2.0)) + 1 for b in self.reciprocal]
        coeffs = np.array(list(itertools.product(*[range(-m, m + 1) for m in span])), dtype=float)
        first = np.array([row[np.flatnonzero(row)[0]] if row.any() else 0.0 for row in coeffs])
        r = coeffs @ self.primitive
        keep = (first > 0) & (np.linalg.norm(r, axis=1) <= radius * (1.0 + 1e-12))
        return coeffs[keep], r[keep]

    def reduce_to_first_zone(self, k) -> np.ndarray:
        """k (..., d) moved by reciprocal lattice vectors into the first Brillouin zone (the Wigner-Seitz
        cell of the reciprocal lattice: no reciprocal vector G is nearer than the origin)."""
        k = np.array(k, dtype=float)
        shells = self._reciprocal_shell()
        for _ in range(64):
            dist = np.linalg.norm(k[..., None, :] - shells, axis=-1)
            best = np.argmin(dist, axis=-1)
            move = np.min(dist, axis=-1) < np.linalg.norm(k, axis=-1) * (1.0 - 1e-12)
            if not move.any():
                return k
            k = k - np.where(move[..., None], shells[best], 0.0)
        return k

    def in_first_zone(self, k) -> np.ndarray:
        """Whether each k (..., d) lies in the closed first Brillouin zone."""
        k = np.asarray(k, dtype=float)
        g = self._reciprocal_shell()
        return np.all(np.linalg.norm(k[..., None, :] - g, axis=-1) >= np.linalg.norm(k, axis=-1)[..., None]
                      * (1.0 - 1e-12) - 1e-12, axis=-1)

    def _reciprocal_shell(self) -> np.ndarray:
        """The non-zero reciprocal vectors with coefficients in -2..2 (they contain every zone face)."""
        coeffs = np.array([c for c in itertools.product(range(-2, 3), repeat=self.dim) if any(c)], dtype=float)
        return coeffs @ self.reciprocal


def make_lattice(name: str, primitive, points: dict | None = None) -> Lattice:
    """A lattice from primitive vectors (rows) in any length unit L, rescaled to cell volume 1 (dx^d);
    `points` (Cartesian wavevectors in units of pi/L) are rescaled with them to units of pi/dx."""
    a = np.array(primitive, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] not in (2, 3) or not np.all(np.isfinite(a)):
        raise InputError(f"primitive: need 2 or 3 finite primitive vectors of that dimension, got {primitive!r}")
    volume = abs(float(np.linalg.det(a)))
    if not volume > 1e-12 * np.prod(np.linalg.norm(a, axis=1)):
        raise InputError(f"primitive: the vectors {primitive!r} are linearly dependent")
    scale = volume ** (-1.0 / a.shape[0])
    return Lattice(name=name, primitive=a * scale,
                   points={key: np.array(p, float) / scale for key, p in (points or {}).items()})


_S3 = math.sqrt(3.0)
LATTICES = {
    "square": make_lattice("square", [[1, 0], [0, 1]],
                           {"Gamma": [0, 0], "X": [1, 0], "M": [1, 1]}),
    "hexagonal": make_lattice("hexagonal", [[1, 0], [0.5, _S3 / 2]],
                              {"Gamma": [0, 0], "K": [4 / 3, 0], "M": [1, 1 / _S3]}),
    "sc": make_lattice("sc", np.eye(3),
                       {"Gamma": [0, 0, 0], "X": [1, 0, 0], "M": [1, 1, 0], "R": [1, 1, 1]}),
    "bcc": make_lattice("bcc", 0.5 * np.array([[-1, 1, 1], [1, -1, 1], [1, 1, -1]]),
                        {"Gamma": [0, 0, 0], "H": [2, 0, 0], "N": [1, 1, 0], "P": [1, 1, 1]}),
    "fcc": make_lattice("fcc", 0.5 * np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]]),
                        {"Gamma": [0, 0, 0], "X": [2, 0, 0], "L": [1, 1, 1], "W": [2, 1, 0], "K": [1.5, 1.5, 0]}),
}
"""The named lattices. Primitive vectors (before rescaling to cell volume dx^d): square and sc the unit
axes; hexagonal a1 = (1, 0), a2 = (1/2, sqrt3/2), a nearest neighbour along x; bcc and fcc the usual
halves of the cube of side 1 with the cube axes along x, y, z. The hexagonal K point lies along x (along a
nearest-neighbour bond), M along the bond's normal direction of the zone face (M = (b1 + b2)/2)."""


def get_lattice(name) -> Lattice:
    """The named lattice, or a Lattice passed through; InputError naming the choices otherwise."""
    if isinstance(name, Lattice):
        return name
    try:
        return LATTICES[name]
    except (KeyError, TypeError):
        raise InputError(f"lattice: unknown lattice {name!r} (choose from {', '.join(LATTICES)})") from None


@dataclass(frozen=True)
class KernelOnBravais:
    """Kernel derivatives at one of each pair +-r of lattice vectors within the support (rows of r):
    dW (n, d), ddW (n, d, d), dh_dW (n, d) = d_h d_mu W; and the full sums over every lattice vector,
    self term included: sum_W = sum W, sum_dhW = sum d_h W, sum_dhhW = sum d_h^2 W."""

    r: np.ndarray
    dW: np.ndarray
    ddW: np.ndarray
    dh_dW: np.ndarray
    sum_W: float
    sum_dhW: float
    sum_dhhW: float


def _kernel_on_vectors(lattice: Lattice, kernel_name: str, h: float) -> KernelOnBravais:
    kernel = get_kernel(kernel_name)
    d = lattice.dim
    _, r_vec = lattice.vectors(kernel.support * h)
    r = np.linalg.norm(r_vec, axis=1)
    w, dw, d2w = kernel.W(r, h, d), kernel.dW(r, h, d), kernel.d2W(r, h, d)
    e = r_vec / r[:, None]
    ee = e[:, :, None] * e[:, None, :]
    ddw = d2w[:, None, None] * ee + (dw / r)[:, None, None] * (np.eye(d) - ee)
    w0 = float(kernel.W(0.0, h, d))
    dhw = -(d * w + r * dw) / h
    dhhw = (d * (d + 1) * w + 2 * (d + 1) * r * dw + r * r * d2w) / h ** 2
    return KernelOnBravais(
        r=r_vec, dW=dw[:, None] * e, ddW=ddw, dh_dW=(-((d + 1) * dw + r * d2w) / h)[:, None] * e,
        sum_W=w0 + 2.0 * float(w.sum()), sum_dhW=-d * w0 / h + 2.0 * float(dhw.sum()),
        sum_dhhW=d * (d + 1) * w0 / h ** 2 + 2.0 * float(dhhw.sum()))


@functools.lru_cache(maxsize=64)
def _cached_kernel(lattice_name: str, kernel_name: str, h: float) -> KernelOnBravais:
    return _kernel_on_vectors(LATTICES[lattice_name], kernel_name, h)


def kernel_on_bravais(lattice, kernel_name: str, h_over_dx: float) -> KernelOnBravais:
    """Kernel derivatives on the lattice's vectors within the kernel's support (cached for named lattices)."""
    lattice = get_lattice(lattice)
    if LATTICES.get(lattice.name) is lattice:
        return _cached_kernel(lattice.name, kernel_name, float(h_over_dx))
    return _kernel_on_vectors(lattice, kernel_name, float(h_over_dx))


def volume_per_particle(lattice, kernel_name: str, h_over_dx: float, norm: str = "sph") -> float:
    """m0/rho0: 1/sum_b W(r_b) (the lattice's summation density, 'sph') or the cell volume dx^d = 1 ('cell')."""
    if norm == "sph":
        return 1.0 / kernel_on_bravais(lattice, kernel_name, h_over_dx).sum_W
    if norm == "cell":
        return get_lattice(lattice).cell_volume
    raise InputError(f"norm: unknown normalisation {norm!r} (choose from {', '.join(LATTICE_NORMS)})")


def bravais_sums(lattice, kernel: str, h_over_dx: float, k, norm: str = "sph",
                 grad_h: bool = False) -> tuple[LatticeSums, GradHSums | None]:
    """Eqs 22-24 (and with grad_h, eqs V2, V5 generalised to d dimensions) at wavevectors k (..., d),
    Cartesian, units pi/dx. Returns (LatticeSums with psi, phi (..., d), Psi (..., d, d); GradHSums or None)."""
    lattice = get_lattice(lattice)
    d = lattice.dim
    k = np.asarray(k, dtype=float)
    if k.shape[-1:] != (d,):
        raise InputError(f"k: the {lattice.name} lattice needs wavevectors with {d} components, got shape {k.shape}")
    ker = kernel_on_bravais(lattice, kernel, h_over_dx)
    scale = volume_per_particle(lattice, kernel, h_over_dx, norm)
    flat = k.reshape(-1, d)
    s = np.empty((flat.shape[0], d))
    Psi = np.empty((flat.shape[0], d * d))
    s_h = np.empty((flat.shape[0], d)) if grad_h else None
    ddw = ker.ddW.reshape(-1, d * d)
    for start in range(0, flat.shape[0], K_CHUNK):
        block = slice(start, start + K_CHUNK)
        phase = (math.pi * flat[block]) @ ker.r.T
        sin = np.sin(phase)
        s[block] = sin @ ker.dW
        Psi[block] = (np.sin(0.5 * phase) ** 2) @ ddw
        if grad_h:
            s_h[block] = sin @ ker.dh_dW
    s *= 2.0 * scale
    Psi *= 4.0 * scale
    shape = k.shape[:-1]
    sums = LatticeSums(psi=1j * s.reshape(*shape, d), phi=-1j * s.reshape(*shape, d),
                       Psi=Psi.reshape(*shape, d, d).astype(complex))
    if not grad_h:
        return sums, None
    h = float(h_over_dx)
    sigma_h = scale * ker.sum_dhW
    grad = GradHSums(psi_h=1j * (2.0 * scale) * s_h.reshape(*shape, d), sigma_h=sigma_h,
                     sigma_hh=scale * ker.sum_dhhW, omega0=1.0 + h * sigma_h / d, h=h)
    return sums, grad
