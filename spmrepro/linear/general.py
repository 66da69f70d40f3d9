"""Dispersion relation of linearised SPMHD on any Bravais lattice in 2D or 3D (paper eqs 19-24, 36).

Units as in `spmrepro.linear.dispersion`: rho0 = 1, c = 1 (P0 = 1), beta = 8 pi P0/B0^2, b = B0/sqrt(4 pi)
with |b|^2 = c_a^2 = 2/beta; lengths in dx, wavevectors in pi/dx (dx^d the volume per particle,
`spmrepro.linear.bravais`). B0 points along a unit vector b_hat of the lattice's space (default: x).

With psi = i s, phi = -i s (real s, `bravais.bravais_sums`), the perturbed stress phi^nu dT^{mu nu} of
eq 20 is -D dx in any dimension, with

    D = (P0 + b^2) s s^T - (b.s)(s b^T + b s^T) + (b.s)^2 I,

from dP = c^2 rho0 (psi.dx) and dB = B0 (psi.dx) - (B0.psi) dx. In 2D with B0 in the plane
this equals eq 20's P0 phi psi + (b^2 I - b b)(phi.psi); in 3D it does not (the difference is the part
of s across B0 that the plane hides), and D is the general form. Then

    standard / GSPM  A = 2 T0 (Psi - s s^T) - D,     T0 = -(P0 + b^2/2) I + (1 - xi) b b^T      (eqs 20, 21)
    Morris           A = 2 p_t (s s^T - Psi) - D,    p_t = P0 + b^2/2                             (eq 36)

(eq 36 is eq 20 at xi = 1 on every lattice). With a variable smoothing length the matrices are eqs V10
and V12 of docs/explanation/linear-derivation.md with h/2 -> h/d and the Omega coefficient of
`bravais` (docs/explanation/lattices.md).

Modes: the d eigenvalues omega^2 of -A (eq 19), sorted by size. In 2D the larger is `fast`, the smaller
`slow` (the paper's convention, as on the square lattice). In 3D the Alfven-like branch is the one whose
eigenvector lies most along e_A = b_hat x k_hat / |b_hat x k_hat| (for k along B0, where e_A is undefined
and the two transverse continuum branches are degenerate, along b_hat x e_j with e_j the coordinate axis
least aligned with b_hat); of the other two the larger is `fast`, the smaller `slow`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .bravais import LATTICE_NORMS, Lattice, bravais_sums, get_lattice
from .dispersion import FORMULATIONS, XI_FORMS, Mode, _exact_from_cos2, alfven_speed_squared, validate_scheme


@dataclass(frozen=True)
class LatticeDispersion:
    """All d branches of eq 19 at every wavevector k (..., d): `modes` maps 'fast', 'slow' (and in 3D
    'alfven') to a Mode with arrays of the wavevector shape (its eigenvector a complex unit vector, real up
    to a phase where omega^2 is real); `omega2` (..., d) are the eigenvalues of -A by size (largest first,
    real part), `A` the matrix itself (..., d, d); cos_theta = k_hat . field (1 at k = 0)."""

    lattice: str
    k: np.ndarray
    k_abs: np.ndarray
    cos_theta: np.ndarray
    field: np.ndarray
    modes: dict
    omega2: np.ndarray
    A: np.ndarray
    parameters: dict

    @property
    def fast(self) -> Mode:
        return self.modes["fast"]

    @property
    def slow(self) -> Mode:
        return self.modes["slow"]

    @property
    def alfven(self) -> Mode | None:
        return self.modes.get("alfven")


def field_direction(field, dim: int) -> np.ndarray:
    """The unit vector of B0 (default: the first axis); InputError naming `field` if it is not a finite,
    non-zero vector of `dim` components."""
    if field is None:
        return np.eye(dim)[0]
    b = np.asarray(field, dtype=float)
    if b.shape != (dim,) or not np.all(np.isfinite(b)) or not np.linalg.norm(b) > 0:
        raise InputError(f"field: need a non-zero direction of {dim} finite components, got {field!r}")
    return b / np.linalg.norm(b)


def _outer(u, v):
    return u[..., :, None] * v[..., None, :]


def _field_stress(s, b, p0, ca2):
    """D = (P0 + b^2) s s^T - (b.s)(s b^T + b s^T) + (b.s)^2 I: minus phi^nu dT^{mu nu} per unit dx."""
    bs = np.einsum("...i,i->...", s, b)[..., None, None]
    eye = np.eye(s.shape[-1])
    return (p0 + ca2) * _outer(s, s) - bs * (s[..., :, None] * b + b[:, None] * s[..., None, :]) + bs ** 2 * eye


def lattice_matrix(sums, b_hat, beta, xi, formulation="standard", grad_h=None, xi_form="symmetric") -> np.ndarray:
    """A (..., d, d), real: eqs 20-21 or 36 with the dimension-general field stress D; with `grad_h`
    (bravais GradHSums) eqs V10/V12 in d dimensions."""
    ca2 = float(alfven_speed_squared(beta))
    p0 = 1.0
    s = sums.psi.imag
    Psi = sums.Psi.real
    d = s.shape[-1]
    eye = np.eye(d)
    b = np.asarray(b_hat, float) * math.sqrt(ca2)
    bb = np.outer(b, b)
    D = _field_stress(s, b, p0, ca2)
    t0 = -(p0 + 0.5 * ca2) * eye + (1.0 - xi) * bb
    pt = p0 + 0.5 * ca2
    if formulation not in FORMULATIONS:
        raise InputError(f"formulation: unknown formulation {formulation!r} (choose from {', '.join(FORMULATIONS)})")
    if grad_h is None:
        if formulation == "standard":
            return 2.0 * np.einsum("ij,...jk->...ik", t0, Psi - _outer(s, s)) - D
        return 2.0 * pt * (_outer(s, s) - Psi) - D
    om, h = grad_h.omega0, grad_h.h
    s_h = grad_h.psi_h.imag
    c_omega = (d + 1) / d * (om - 1.0) + (h / d) ** 2 * grad_h.sigma_hh
    w = ((h / d) * s_h - c_omega * s / om) / om  # delta Omega/Omega = i w . dx
    density_row = _outer(s, 2.0 * s / om + w)  # phi (2 psi/Omega + w)^T
    h_kernel = -(h / d) / om * _outer(s_h, s)  # phi_h delta h per unit dx
    if formulation == "standard":
        if xi_form not in XI_FORMS:
            raise InputError(f"xi_form: unknown form {xi_form!r} (choose from {', '.join(XI_FORMS)})")
        t0h = t0 if xi_form == "symmetric" else t0 + xi * bb
        a = (2.0 * np.einsum("ij,...jk->...ik", t0, Psi) - np.einsum("ij,...jk->...ik", t0, density_row)
             + np.einsum("ij,...jk->...ik", t0h, h_kernel) - D / om)
    else:
        bs = np.einsum("...i,i->...", s, b)[..., None, None]
        field_term = bs * (b[:, None] * s[..., None, :]) - bs ** 2 * eye  # (B0.psi)[(B0.psi) I - B0 psi^T]
        e_term = (p0 + ca2) * _outer(s, s) - bs * (s[..., :, None] * b)  # phi E^T
        a = pt * (-2.0 * Psi + density_row - h_kernel) - e_term / om + field_term
    return a / om


def validate_lattice_parameters(lattice, kernel, h_over_dx, beta, xi, k, formulation, norm, h_mode, xi_form):
    """Raise InputError naming the first bad parameter and its value."""
    validate_scheme(kernel, h_over_dx, beta, xi, formulation, norm, h_mode, xi_form, norms=LATTICE_NORMS)
    k = np.asarray(k, dtype=float)
    if k.ndim == 0 or k.shape[-1] != lattice.dim:
        raise InputError(f"k: the {lattice.name} lattice needs wavevectors with {lattice.dim} components, "
                         f"got shape {k.shape}")
    if not np.all(np.isfinite(k)):
        raise InputError("k: must be finite")


def stability_tolerance(a) -> np.ndarray:
    """64 ulp of the matrix's scale sum |A_ij| (..., ): omega^2 is real and not negative to within it."""
    return 64 * np.finfo(float).eps * np.abs(a).sum(axis=(-1, -2))


def _alfven_axis(k_hat, b_hat):
    """e_A = b_hat x k_hat / |.|; for k along B0, b_hat x e_j with e_j the axis least aligned with b_hat."""
    cross = np.cross(b_hat, k_hat)
    norm = np.linalg.norm(cross, axis=-1)
    fallback = np.cross(b_hat, np.eye(3)[int(np.argmin(np.abs(b_hat)))])
    fallback /= np.linalg.norm(fallback)
    parallel = ~(norm > 1e-12)
    return np.where(parallel[..., None], fallback, cross / np.where(parallel, 1.0, norm)[..., None])


def lattice_dispersion(lattice, kernel, h_over_dx, beta, xi, k, field=None, formulation="standard", norm="sph",
                       h_mode="constant", xi_form="symmetric") -> LatticeDispersion:
    """Solve eq 19 on `lattice` (a name of bravais.LATTICES or a bravais.Lattice) at wavevectors k (..., d),
    Cartesian, units pi/dx, with B0 along `field` (d components, normalised; default the first axis).

    Arguments as `dispersion.dispersion`; norm 'cell' is the square lattice's 'dx2' (m0/rho0 = dx^d). The
    sums are periodic in k with the reciprocal lattice, so any finite k is accepted. At k = 0 omega^2 = 0
    and the phase velocity, ratio and compressibility are NaN, NaN and False.
    """
    lat: Lattice = get_lattice(lattice)
    validate_lattice_parameters(lat, kernel, h_over_dx, beta, xi, k, formulation, norm, h_mode, xi_form)
    b_hat = field_direction(field, lat.dim)
    k = np.asarray(k, dtype=float)
    sums, grad_h = bravais_sums(lat, kernel, h_over_dx, k, norm=norm, grad_h=h_mode == "variable")
    params = dict(lattice=lat.name, kernel=kernel, h_over_dx=float(h_over_dx), beta=float(beta), xi=float(xi),
                  formulation=formulation, norm=norm, h_mode=h_mode, xi_form=xi_form)
    return dispersion_from_sums(lat.name, k, sums, grad_h, b_hat, params)


def dispersion_from_sums(lattice_name, k, sums, grad_h, b_hat, params) -> LatticeDispersion:
    """Eq 19 from lattice sums already computed at k (`bravais.bravais_sums`): the matrix of
    `lattice_matrix` with params' beta, xi, formulation, xi_form, its eigen-solve and the modes. The sums
    depend on the lattice, kernel and h only, so a scan over beta, xi or the field direction reuses them."""
    beta, xi = params["beta"], params["xi"]
    d = k.shape[-1]
    a = lattice_matrix(sums, b_hat, beta, xi, params["formulation"], grad_h=grad_h, xi_form=params["xi_form"])

    lam, vecs = np.linalg.eig(-a)
    lam = lam.astype(complex)
    vecs = vecs.astype(complex)
    order = np.argsort(-lam.real, axis=-1, kind="stable")
    lam = np.take_along_axis(lam, order, axis=-1)
    vecs = np.take_along_axis(vecs, order[..., None, :], axis=-1)  # columns are the eigenvectors
    vecs = np.swapaxes(vecs, -1, -2)  # (..., branch, component)

    k_abs = np.linalg.norm(k, axis=-1)
    origin = k_abs == 0
    k_hat = k / np.where(origin, 1.0, k_abs)[..., None]
    cos_theta = np.where(origin, 1.0, np.einsum("...i,i->...", k_hat, b_hat))
    fast_exact, slow_exact = _exact_from_cos2(beta, cos_theta ** 2)
    k_phys = math.pi * np.where(origin, np.nan, k_abs)
    tolerance = stability_tolerance(a)

    along = np.abs(np.einsum("...i,...ji->...j", k_hat, vecs))  # |k_hat . e| per branch (unit e)
    branch = np.broadcast_to(np.arange(d), lam.shape)
    if d == 2:
        picks = {"fast": np.zeros(k_abs.shape, int), "slow": np.ones(k_abs.shape, int)}
        exact = {"fast": fast_exact, "slow": slow_exact}
    else:
        e_a = _alfven_axis(k_hat, b_hat)
        alfvenic = np.abs(np.einsum("...i,...ji->...j", e_a, vecs))
        alfven = np.argmax(alfvenic, axis=-1)
        others = np.sort(np.where(branch == alfven[..., None], d, branch), axis=-1)[..., :2]
        picks = {"fast": others[..., 0], "alfven": alfven, "slow": others[..., 1]}
        exact = {"fast": fast_exact, "alfven": math.sqrt(float(alfven_speed_squared(beta))) * np.abs(cos_theta),
                 "slow": slow_exact}

    modes = {}
    for name, pick in picks.items():
        omega2 = np.take_along_axis(lam, pick[..., None], -1)[..., 0]
        v = np.take_along_axis(vecs, pick[..., None, None], -2)[..., 0, :]
        real = np.abs(omega2.imag) <= tolerance
        stable = real & (omega2.real >= -tolerance)
        vel = np.where(stable, np.sqrt(np.maximum(omega2.real, 0.0)) / k_phys, np.nan)
        ex = np.broadcast_to(exact[name], k_abs.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(ex > 0, vel / np.where(ex > 0, ex, 1.0), np.nan)
        proj = np.take_along_axis(along, pick[..., None], -1)[..., 0]
        modes[name] = Mode(omega2=omega2.real, phase_velocity=vel, exact_phase_velocity=np.array(ex), ratio=ratio,
                           stable=stable, compressible=(proj ** 2 >= 0.5) & ~origin, eigenvector=v)
    return LatticeDispersion(lattice=lattice_name, k=k, k_abs=k_abs, cos_theta=cos_theta, field=b_hat, modes=modes,
                             omega2=lam.real, A=a, parameters=params)
