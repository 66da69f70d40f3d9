"""Lattice sums psi, phi, Psi of the linearised SPMHD equations on a 2D square lattice (paper eqs 22-24).

Units: Delta x = 1, wavenumbers given in units of pi/Delta x. For a lattice vector r = x_a0 - x_b0,

    psi^mu     = sum_b (m0/rho0) (1 - e^{-ik.r}) d_mu W(r)                (22)
    phi^mu     = sum_b (m0/rho0) (1 + e^{-ik.r}) d_mu W(r)                (23)
    Psi^{mu nu} = sum_b (m0/rho0) (1 - e^{-ik.r}) d_mu d_nu W(r)          (24)

On the square lattice d_mu W is odd and d_mu d_nu W even under r -> -r, so with s^mu = sum (m0/rho0)
sin(k.r) d_mu W one has exactly psi = i s, phi = -i s, and Psi = sum (m0/rho0) (1 - cos k.r) dd W.
The trigonometric factors factorise per axis (k.r = a + b with a = k_x r_x, b = k_y r_y) and are
written without cancellation at small k:

    1 - cos(a + b) = c(a) + c(b) - c(a) c(b) + sin a sin b,    c(t) = 1 - cos t = 2 sin^2(t/2),

so every sum is a few small matrix products over the (2n+1) x (2n+1) block of lattice offsets.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kernels import get_kernel

NORMS = ("sph", "dx2")


@dataclass(frozen=True)
class KernelOnLattice:
    """Kernel and its derivatives at the lattice offsets r = (i, j), i, j in -n..n (arrays indexed [i, j])."""

    offsets: np.ndarray
    W: np.ndarray
    dWx: np.ndarray
    dWy: np.ndarray
    dWxx: np.ndarray
    dWxy: np.ndarray
    dWyy: np.ndarray


@functools.lru_cache(maxsize=64)
def kernel_on_lattice(kernel_name: str, h_over_dx: float) -> KernelOnLattice:
    """W, grad W and the Hessian of W at every lattice vector within the kernel's support."""
    kernel = get_kernel(kernel_name)
    n = int(math.floor(kernel.support * h_over_dx))
    offsets = np.arange(-n, n + 1, dtype=float)
    rx, ry = np.meshgrid(offsets, offsets, indexing="ij")
    r = np.hypot(rx, ry)
    w = kernel.W(r, h_over_dx, 2)
    dw = kernel.dW(r, h_over_dx, 2)
    d2w = kernel.d2W(r, h_over_dx, 2)
    centre = r == 0.0
    safe_r = np.where(centre, 1.0, r)
    ex, ey = rx / safe_r, ry / safe_r
    dw_over_r = np.where(centre, 0.0, dw / safe_r)

    def hessian(ea, eb, delta):
        """d_mu d_nu W = W'' e_mu e_nu + (W'/r)(delta_mu_nu - e_mu e_nu); zero at r = 0, where 1 - e^{-ik.r} = 0."""
        return np.where(centre, 0.0, d2w * ea * eb + dw_over_r * (delta - ea * eb))

    return KernelOnLattice(
        offsets=offsets, W=w, dWx=dw * ex, dWy=dw * ey,
        dWxx=hessian(ex, ex, 1.0), dWxy=hessian(ex, ey, 0.0), dWyy=hessian(ey, ey, 1.0),
    )


def mass_over_density(kernel_name: str, h_over_dx: float, norm: str = "sph") -> float:
    """m0/rho0: 1/sum_b W(x_b) (the lattice's own summation density, 'sph') or Delta x^2 = 1 ('dx2')."""
    if norm == "sph":
        return 1.0 / float(kernel_on_lattice(kernel_name, float(h_over_dx)).W.sum())
    if norm == "dx2":
        return 1.0
    raise InputError(f"norm: unknown normalisation {norm!r} (choose from {', '.join(NORMS)})")


@dataclass(frozen=True)
class LatticeSums:
    """psi (..., 2), phi (..., 2) and Psi (..., 2, 2), complex; eqs 22-24."""

    psi: np.ndarray
    phi: np.ndarray
    Psi: np.ndarray


def _bilinear(ax, f, ay, grid):
    """sum_ij ax[p, i] f[i, j] ay[q, j]: on the (p, q) grid, or for paired points p = q."""
    if grid:
        return ax @ f @ ay.T
    return np.einsum("pi,pi->p", ax @ f, ay)


def lattice_sums(kernel: str, h_over_dx: float, kx, ky, norm: str = "sph", grid: bool = False) -> LatticeSums:
    """Eqs 22-24 at wavevectors (kx, ky) in units of pi/Delta x.

    With grid=False, kx and ky have one shape and the sums are taken point by point; with grid=True
    they are 1D axes and the result has shape (len(kx), len(ky)) ('ij' indexing).
    """
    lat = kernel_on_lattice(kernel, float(h_over_dx))
    scale = mass_over_density(kernel, h_over_dx, norm)
    kx = np.asarray(kx, dtype=float)
    ky = np.asarray(ky, dtype=float)
    if grid:
        out_shape = (kx.size, ky.size)
    else:
        kx, ky = np.broadcast_arrays(kx, ky)
        out_shape = kx.shape
    a = math.pi * kx.reshape(-1, 1) * lat.offsets
    b = math.pi * ky.reshape(-1, 1) * lat.offsets
    sin_a, cos_a, vers_a = np.sin(a), np.cos(a), 2.0 * np.sin(0.5 * a) ** 2
    sin_b, cos_b, vers_b = np.sin(b), np.cos(b), 2.0 * np.sin(0.5 * b) ** 2
    ones_a, ones_b = np.ones_like(a), np.ones_like(b)

    def one_minus_cos(f):
        return (_bilinear(vers_a, f, ones_b, grid) + _bilinear(ones_a, f, vers_b, grid)
                - _bilinear(vers_a, f, vers_b, grid))

    s_x = _bilinear(sin_a, lat.dWx, cos_b, grid)
    s_y = _bilinear(cos_a, lat.dWy, sin_b, grid)
    psi_xx = one_minus_cos(lat.dWxx)
    psi_yy = one_minus_cos(lat.dWyy)
    psi_xy = _bilinear(sin_a, lat.dWxy, sin_b, grid)

    s = scale * np.stack([s_x, s_y], axis=-1).reshape(*out_shape, 2)
    Psi = scale * np.stack([np.stack([psi_xx, psi_xy], -1), np.stack([psi_xy, psi_yy], -1)], -2)
    return LatticeSums(psi=1j * s, phi=-1j * s, Psi=Psi.reshape(*out_shape, 2, 2).astype(complex))
