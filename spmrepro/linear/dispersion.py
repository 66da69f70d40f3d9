"""Dispersion relation of linearised SPMHD on a square lattice (paper eqs 19-21, 31, 36).

Units: rho0 = 1, isothermal sound speed c = 1 (so P0 = 1), Delta x = 1, B0 along x with
beta = 8 pi P0 / B0^2 (Gaussian units); b = B0/sqrt(4 pi rho0) is the Alfven velocity, c_a^2 = 2/beta.

A displacement delta x ~ exp i(k.x - omega t) obeys -omega^2 delta x = A delta x, so det(omega^2 + A) = 0
(eq 19): omega^2 are the eigenvalues of -A, and delta x the corresponding right eigenvectors.

  standard / GSPM (eqs 20, 21), T0 = -(P0 + B0^2/8pi) I + (1 - xi) B0 B0/4pi:
    A = (2/rho0) T0 (Psi - phi psi) - (1/rho0) [P0 phi psi + (1/4pi)(B0^2 I - B0 B0)(phi . psi)]
  Morris (eq 36, with the 1/rho0 that the printed last term lacks):
    A = (2/rho0)(P0 + B0^2/8pi)(phi psi - Psi) - (phi/rho0)[P0 psi + (1/4pi)(B0^2 psi - (B0.psi) B0)]
        + (B0.psi)/(4 pi rho0) [(B0.psi) I - B0 psi]
where (phi psi)^{mu nu} = phi^mu psi^nu. Both were re-derived by linearising eqs 6-8 (with the
corrected sign of eq 8) and eq 34; see spmrepro.linear.errata.
With a smoothing length tied to the density (h_mode="variable", the engine's grad-h equations) the
matrices are eqs V10 and V12 of docs/explanation/linear-derivation.md (`_variable_h_matrix`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kernels import KERNELS
from .lattice import NORMS, grad_h_sums, lattice_sums

FORMULATIONS = ("standard", "morris")
H_MODES = ("constant", "variable")
XI_FORMS = ("symmetric", "paper")  # the xi term's B_b part with grad W(h_b) or grad W(h_a): physics.xi_form


def alfven_speed_squared(beta):
    """c_a^2 = B0^2/(4 pi rho0) = 2 P0/(beta rho0) = 2/beta."""
    return 2.0 / np.asarray(beta, dtype=float)


def exact_phase_velocities(beta, theta):
    """Fast and slow magnetosonic phase speeds (eq 31, with its missing factor 1/2 restored).

    c_f,s^2 = [c^2 + c_a^2 +- sqrt((c^2 + c_a^2)^2 - 4 c^2 c_a^2 cos^2 theta)] / 2; the slow one is
    evaluated as c^2 c_a^2 cos^2 theta / c_f^2, which has no cancellation.
    """
    return _exact_from_cos2(beta, np.cos(theta) ** 2)


def _exact_from_cos2(beta, cos2):
    ca2 = alfven_speed_squared(beta)
    total = 1.0 + ca2
    fast2 = 0.5 * (total + np.sqrt(total ** 2 - 4.0 * ca2 * cos2))
    slow2 = ca2 * cos2 / fast2
    return np.sqrt(fast2), np.sqrt(slow2)


def stress_matrix(sums, beta, xi, formulation="standard", grad_h=None, xi_form="symmetric"):
    """The matrix A^{mu nu} of eq 20 (standard/GSPM) or eq 36 (Morris), shape (..., 2, 2), real.

    With `grad_h` (lattice.GradHSums) the smoothing length follows the density (grad-h SPH): eq V10
    (standard, xi_form "symmetric" or "paper") or eq V12 (Morris) instead.
    """
    if grad_h is not None:
        return _variable_h_matrix(sums, grad_h, beta, xi, formulation, xi_form)
    ca2 = alfven_speed_squared(beta)
    ca = np.sqrt(ca2)
    p0 = 1.0
    psi, phi, Psi = sums.psi, sums.phi, sums.Psi
    eye = np.eye(2)
    b = np.array([1.0, 0.0]) * ca
    bb = np.outer(b, b)
    phi_psi = phi[..., :, None] * psi[..., None, :]
    phi_dot_psi = np.einsum("...i,...i->...", phi, psi)[..., None, None]
    if formulation == "standard":
        t0 = -(p0 + 0.5 * ca2) * eye + (1.0 - xi) * bb
        a = (2.0 * np.einsum("ij,...jk->...ik", t0, Psi - phi_psi)
             - (p0 * phi_psi + (ca2 * eye - bb) * phi_dot_psi))
    elif formulation == "morris":
        b_psi = np.einsum("i,...i->...", b, psi)[..., None, None]
        inner = p0 * psi + ca2 * psi - b_psi[..., 0] * b
        a = (2.0 * (p0 + 0.5 * ca2) * (phi_psi - Psi)
             - phi[..., :, None] * inner[..., None, :]
             + b_psi * (b_psi * eye - b[:, None] * psi[..., None, :]))
    else:
        raise InputError(f"formulation: unknown formulation {formulation!r} (choose from {', '.join(FORMULATIONS)})")
    return a.real


def _variable_h_matrix(sums, grad_h, beta, xi, formulation, xi_form):
    """A^{mu nu} of grad-h SPMHD (docs/explanation/linear-derivation.md, eqs V10 and V12), rho0 = P0 = 1.

    With Omega = Omega0, delta rho/rho0 = (psi . dx)/Omega (V6), delta h = -(h/2) delta rho/rho0 (V1),
    delta Omega/Omega = w . dx (V7) and delta B = [B0 psi - (B0 . psi) I] dx / Omega (V8):
      standard  A = (1/Omega) {2 T0' Psi - T0' phi (2 psi/Omega + w) - (h/2Omega) T0h phi_h psi - D/Omega}
                T0' = T0 - xi B0B0/4pi, T0h = T0 - xi_h B0B0/4pi, xi_h = xi ("symmetric") or 0 ("paper"),
                D = P0 phi psi + (1/4pi)(B0^2 I - B0 B0)(phi . psi)
      Morris    A = (1/Omega) {p_t [-2 Psi + phi (2 psi/Omega + w) + (h/2Omega) phi_h psi] - phi E/Omega
                               + (B0.psi)[(B0.psi) I - B0 psi]/4pi},  p_t = P0 + B0^2/8pi,
                E = P0 psi + (1/4pi)(B0^2 psi - (B0.psi) B0)
    """
    ca2 = alfven_speed_squared(beta)
    p0 = 1.0
    om, h = grad_h.omega0, grad_h.h
    psi, phi, Psi = sums.psi, sums.phi, sums.Psi
    psi_h = grad_h.psi_h
    phi_h = -psi_h
    eye = np.eye(2)
    b = np.array([1.0, 0.0]) * np.sqrt(ca2)
    bb = np.outer(b, b)

    def outer(u, v):
        return u[..., :, None] * v[..., None, :]

    c_omega = 1.5 * (om - 1.0) + 0.25 * h * h * grad_h.sigma_hh
    w = (0.5 * h * psi_h - c_omega * psi / om) / om
    density_row = 2.0 * psi / om + w  # 2 delta rho/rho0 + delta Omega/Omega, per unit dx
    h_kernel = -0.5 * h / om * outer(phi_h, psi)  # phi_h delta h, per unit dx
    if formulation == "standard":
        if xi_form not in XI_FORMS:
            raise InputError(f"xi_form: unknown form {xi_form!r} (choose from {', '.join(XI_FORMS)})")
        t0 = -(p0 + 0.5 * ca2) * eye + (1.0 - xi) * bb
        t0h = t0 if xi_form == "symmetric" else t0 + xi * bb
        phi_psi = outer(phi, psi)
        phi_dot_psi = np.einsum("...i,...i->...", phi, psi)[..., None, None]
        d = p0 * phi_psi + (ca2 * eye - bb) * phi_dot_psi
        a = (2.0 * np.einsum("ij,...jk->...ik", t0, Psi)
             - outer(np.einsum("ij,...j->...i", t0, phi), density_row)
             + np.einsum("ij,...jk->...ik", t0h, h_kernel)
             - d / om)
    elif formulation == "morris":
        pt = p0 + 0.5 * ca2
        b_psi = np.einsum("i,...i->...", b, psi)[..., None, None]
        inner = p0 * psi + ca2 * psi - b_psi[..., 0] * b
        a = (pt * (-2.0 * Psi + outer(phi, density_row) - h_kernel)
             - outer(phi, inner) / om
             + b_psi * (b_psi * eye - b[:, None] * psi[..., None, :]))
    else:
        raise InputError(f"formulation: unknown formulation {formulation!r} (choose from {', '.join(FORMULATIONS)})")
    return (a / om).real


@dataclass(frozen=True)
class Mode:
    """One branch of eq 19 at every wavevector (arrays of the wavevector shape)."""

    omega2: np.ndarray
    phase_velocity: np.ndarray
    exact_phase_velocity: np.ndarray
    ratio: np.ndarray
    stable: np.ndarray
    compressible: np.ndarray
    eigenvector: np.ndarray


@dataclass(frozen=True)
class Dispersion:
    """Both branches: `fast` has the larger omega^2, `slow` the smaller (the paper's convention)."""

    kx: np.ndarray
    ky: np.ndarray
    k: np.ndarray
    theta: np.ndarray
    fast: Mode
    slow: Mode
    parameters: dict


def _eigen_2x2(m):
    """Eigenvalues (larger first, by real part) and unit right eigenvectors of real 2x2 matrices m.

    The roots use q = tr/2 + sign(tr) sqrt(disc), lambda = q and det/q, which keeps the small root
    accurate when the two differ by orders of magnitude. A complex pair (disc < 0) is returned as
    complex numbers. At an exact degeneracy (any vector is an eigenvector) the axes x, y are returned.
    """
    a, b, c, d = m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1]
    half_tr = 0.5 * (a + d)
    det = a * d - b * c
    disc = (0.5 * (a - d)) ** 2 + b * c
    root = np.sqrt(disc.astype(complex))
    q = half_tr + np.where(half_tr >= 0, 1.0, -1.0) * root
    q_safe = np.where(q == 0, 1.0, q)
    other = np.where(q == 0, 0.0, det / q_safe)
    lam = np.stack([q, other], axis=-1)
    order = np.argsort(-lam.real, axis=-1)
    lam = np.take_along_axis(lam, order, axis=-1)

    scale = np.abs(a) + np.abs(b) + np.abs(c) + np.abs(d)
    vecs = []
    for i, fallback in ((0, (1.0, 0.0)), (1, (0.0, 1.0))):
        li = lam[..., i]
        v1 = np.stack([b + 0 * li, li - a], axis=-1)
        v2 = np.stack([li - d, c + 0 * li], axis=-1)
        n1 = np.sum(np.abs(v1) ** 2, axis=-1)
        n2 = np.sum(np.abs(v2) ** 2, axis=-1)
        v = np.where((n1 >= n2)[..., None], v1, v2)
        norm = np.sqrt(np.maximum(n1, n2))
        degenerate = norm <= 1e-12 * scale
        v = np.where(degenerate[..., None], np.array(fallback, dtype=complex), v / np.where(degenerate, 1.0, norm)[..., None])
        vecs.append(v)
    return lam, np.stack(vecs, axis=-2), scale


def validate_scheme(kernel, h_over_dx, beta, xi, formulation, norm, h_mode, xi_form, norms=NORMS):
    """Raise InputError naming the first bad scheme parameter (any lattice) and its value."""
    if kernel not in KERNELS:
        raise InputError(f"kernel: unknown kernel {kernel!r} (choose from {', '.join(KERNELS)})")
    for name, value in (("h_over_dx", h_over_dx), ("beta", beta)):
        if not (isinstance(value, (int, float, np.floating, np.integer)) and math.isfinite(value) and value > 0):
            raise InputError(f"{name}: must be a positive number, got {value!r}")
    if not (isinstance(xi, (int, float, np.floating, np.integer)) and 0.0 <= xi <= 1.0):
        raise InputError(f"xi: must be in [0, 1], got {xi!r}")
    if formulation not in FORMULATIONS:
        raise InputError(f"formulation: unknown formulation {formulation!r} (choose from {', '.join(FORMULATIONS)})")
    if norm not in norms:
        raise InputError(f"norm: unknown normalisation {norm!r} (choose from {', '.join(norms)})")
    if h_mode not in H_MODES:
        raise InputError(f"h_mode: unknown smoothing-length mode {h_mode!r} (choose from {', '.join(H_MODES)})")
    if xi_form not in XI_FORMS:
        raise InputError(f"xi_form: unknown form {xi_form!r} (choose from {', '.join(XI_FORMS)})")


def validate_parameters(kernel, h_over_dx, beta, xi, kx, ky, formulation, norm, h_mode="constant",
                        xi_form="symmetric"):
    """Raise InputError naming the first bad parameter and its value."""
    validate_scheme(kernel, h_over_dx, beta, xi, formulation, norm, h_mode, xi_form)
    for name, value in (("kx", kx), ("ky", ky)):
        arr = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(arr)) or np.any(np.abs(arr) > 1.0):
            bad = arr[~(np.isfinite(arr) & (np.abs(arr) <= 1.0))].ravel()[0]
            raise InputError(f"{name}: must lie in [-1, 1] (units of pi/dx), got {float(bad)!r}")


def dispersion(kernel, h_over_dx, beta, xi, kx, ky, formulation="standard", norm="sph", grid=False,
               h_mode="constant", xi_form="symmetric") -> Dispersion:
    """Solve eq 19 (or eq 35 for Morris) at the wavevectors (kx, ky), in units of pi/Delta x.

    grid=False: kx, ky broadcast together, results have their shape. grid=True: kx, ky are 1D axes
    and results have shape (len(kx), len(ky)) ('ij' indexing). At k = 0 (a map's centre) omega^2 = 0 and
    the phase velocity, ratio and compressibility are undefined: NaN, NaN and False.

    h_mode "constant": h fixed, the paper's analysis (eqs 20, 36). "variable": h = h_fact (m/rho)^(1/2)
    with the grad-h factors Omega, as the particle engine's variable_h (eqs V10, V12); h_over_dx is then
    the unperturbed lattice's h. xi_form (variable h, standard formulation only): the B_b part of the
    xi term with grad W(h_b) ("symmetric") or grad W(h_a) ("paper"); at constant h they are one matrix.
    """
    validate_parameters(kernel, h_over_dx, beta, xi, kx, ky, formulation, norm, h_mode, xi_form)
    kx = np.asarray(kx, dtype=float)
    ky = np.asarray(ky, dtype=float)
    if grid:
        kxx, kyy = np.meshgrid(kx, ky, indexing="ij")
    else:
        kxx, kyy = np.broadcast_arrays(kx, ky)
    k = np.hypot(kxx, kyy)
    origin = k == 0
    sums = lattice_sums(kernel, h_over_dx, kx, ky, norm=norm, grid=grid)
    grad_h = grad_h_sums(kernel, h_over_dx, kx, ky, norm=norm, grid=grid) if h_mode == "variable" else None
    a = stress_matrix(sums, beta, xi, formulation, grad_h=grad_h, xi_form=xi_form)
    lam, vecs, scale = _eigen_2x2(-a)
    theta = np.arctan2(kyy, kxx)
    k_phys = math.pi * np.where(origin, np.nan, k)
    exact = _exact_from_cos2(beta, np.where(origin, 1.0, kxx / np.where(origin, 1.0, k)) ** 2)
    khat = np.stack([kxx, kyy], axis=-1) / k_phys[..., None]
    tolerance = 64 * np.finfo(float).eps * scale

    modes = []
    for i in (0, 1):
        omega2 = lam[..., i]
        real = np.abs(omega2.imag) <= tolerance
        stable = real & (omega2.real >= -tolerance)
        vel = np.where(stable, np.sqrt(np.maximum(omega2.real, 0.0)) / k_phys, np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(exact[i] > 0, vel / np.where(exact[i] > 0, exact[i], 1.0), np.nan)
        v = vecs[..., i, :]
        along = np.abs(np.einsum("...i,...i->...", khat, v))
        across = np.abs(khat[..., 0] * v[..., 1] - khat[..., 1] * v[..., 0])
        modes.append(Mode(omega2=omega2.real, phase_velocity=vel, exact_phase_velocity=exact[i],
                          ratio=ratio, stable=stable, compressible=(along >= across) & ~origin, eigenvector=v.real))
    params = dict(kernel=kernel, h_over_dx=float(h_over_dx), beta=float(beta), xi=float(xi),
                  formulation=formulation, norm=norm, h_mode=h_mode, xi_form=xi_form)
    return Dispersion(kx=kxx, ky=kyy, k=k, theta=theta, fast=modes[0], slow=modes[1], parameters=params)


def xi_min(beta):
    """Minimum correction for stability at k = pi/Delta x along B0 (eq 26): (1 - beta)/2."""
    return 0.5 * (1.0 - np.asarray(beta, dtype=float))
