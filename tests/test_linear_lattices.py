"""The dispersion solver on Bravais lattices (spmrepro.linear.bravais, .general) against independent routes:
SPMHD accelerations on displaced particles, the continuum, the square lattice's factorised sums."""
import itertools
import math

import numpy as np
import pytest

from spmrepro.errors import InputError
from spmrepro.kernels import get_kernel
from spmrepro.linear import (LATTICES, dispersion, exact_phase_velocities, grad_h_sums, lattice_dispersion,
                             lattice_sums, stress_matrix, xi_min)
from spmrepro.linear.bravais import bravais_sums, make_lattice

FIELDS_2D = [(1.0, 0.0), (math.cos(0.35), math.sin(0.35))]
FIELDS_3D = [(1.0, 0.0, 0.0), (1.0, 1.0, 1.0), (0.3, -0.5, 0.81)]


# ---------------------------------------------------------------------------------------------------------
# An independent SPMHD: eqs 4-9 evaluated on the particles of a periodic box of lattice cells.

def _neighbour_offsets(primitive, radius):
    """Integer coefficient vectors n (all of them, 0 included) with |n . primitive| < radius."""
    d = primitive.shape[0]
    reach = int(math.ceil(radius / np.linalg.svd(primitive, compute_uv=False).min())) + 1
    n = np.array(list(itertools.product(range(-reach, reach + 1), repeat=d)), dtype=float)
    return n[np.linalg.norm(n @ primitive, axis=1) < radius].astype(int)


class ParticleBox:
    """n^d primitive cells of a lattice, periodic; every pair within the kernel support, images included."""

    def __init__(self, lattice, kernel, h, n, beta, xi, b_hat, formulation="standard", variable_h=False,
                 xi_form="symmetric"):
        self.lat, self.kern, self.h, self.n = lattice, get_kernel(kernel), h, n
        self.d = d = lattice.dim
        self.cells = np.array(list(itertools.product(range(n), repeat=d)))
        self.x0 = self.cells @ lattice.primitive
        self.offsets = _neighbour_offsets(lattice.primitive, self.kern.support * h * 1.05)
        self.partner = np.array([[np.ravel_multi_index(tuple((c + o) % n), (n,) * d) for o in self.offsets]
                                 for c in self.cells])
        self.shift = -(self.offsets @ lattice.primitive)  # x_a0 - x_b0 for each offset
        r0 = np.linalg.norm(self.shift, axis=1)
        self.m = 1.0 / self.kern.W(r0, h, d).sum()  # rho0 = 1 (the 'sph' norm)
        self.h_fact = h * (1.0 / self.m) ** (1.0 / d)
        self.b0 = np.asarray(b_hat, float) / np.linalg.norm(b_hat) * math.sqrt(8 * math.pi / beta)
        self.xi, self.formulation, self.variable_h, self.xi_form = xi, formulation, variable_h, xi_form

    def _w(self, r, h):
        return self.kern.W(r, np.broadcast_to(h, r.shape), self.d)

    def _dw(self, r, h):
        return self.kern.dW(r, np.broadcast_to(h, r.shape), self.d)

    def acceleration(self, disp):
        d, m, n_part = self.d, self.m, len(self.cells)
        sep = self.shift[None, :, :] + disp[:, None, :] - disp[self.partner]
        r = np.linalg.norm(sep, axis=-1)
        safe = np.where(r == 0, 1.0, r)
        unit = sep / safe[..., None]
        h = np.full(n_part, self.h)
        if self.variable_h:  # rho_a = sum_b m W(r_ab, h_a) with h_a = h_fact (m/rho_a)^(1/d), by Newton in h
            for _ in range(30):
                w = self._w(r, h[:, None])
                dw = self._dw(r, h[:, None])
                dhw = -(d * w + r * dw) / h[:, None]
                f = m * w.sum(1) - m * (self.h_fact / h) ** d
                h = h - f / (m * dhw.sum(1) + d * m * self.h_fact ** d / h ** (d + 1))
        w = self._w(r, h[:, None])
        dw = self._dw(r, h[:, None])
        rho = m * w.sum(1)
        omega = 1.0 + h / (d * rho) * (m * (-(d * w + r * dw) / h[:, None]).sum(1)) if self.variable_h \
            else np.ones(n_part)
        # B/rho from the induction equation (eq 8 with its minus sign, Omega_a) integrated to first order
        sep0 = np.broadcast_to(self.shift, sep.shape)
        r0 = np.linalg.norm(sep0, axis=-1)
        grad0 = np.where(r0 == 0, 0.0, self._dw(r0, self.h))[..., None] * sep0 / np.where(r0 == 0, 1.0, r0)[..., None]
        omega0 = 1.0 + (self.h / d) * m * (-(d * self._w(r0, self.h) + r0 * self._dw(r0, self.h)) / self.h).sum(1) \
            if self.variable_h else np.ones(n_part)
        ddisp = disp[:, None, :] - disp[self.partner]
        b_over_rho = self.b0 - m / omega0[:, None] * np.einsum("abi,abj,j->ai", ddisp, grad0, self.b0)
        B = rho[:, None] * b_over_rho
        P = rho  # c = 1
        T = (-(P + np.einsum("ai,ai->a", B, B) / (8 * math.pi))[:, None, None] * np.eye(d)
             + B[:, :, None] * B[:, None, :] / (4 * math.pi))
        grad_a = np.where(r == 0, 0.0, dw)[..., None] * unit  # grad_a W(h_a)
        hb = h[self.partner]
        grad_b = np.where(r == 0, 0.0, self._dw(r, hb))[..., None] * unit  # grad_a W(h_b)
        if self.formulation == "morris":  # eq 34 with its isotropic gradient along mu, and Omega, W(h_a), W(h_b)
            p_tot = P + np.einsum("ai,ai->a", B, B) / (8 * math.pi)
            qa = p_tot / (omega * rho ** 2)
            iso = -m * (qa[:, None, None] * grad_a + qa[self.partner][..., None] * grad_b).sum(1)
            BB = B[:, :, None] * B[:, None, :]
            aniso = (BB[self.partner] - BB[:, None]) / (rho[:, None] * rho[self.partner])[..., None, None]
            return iso + m / (4 * math.pi) * np.einsum("abij,abj->ai", aniso, 0.5 * (grad_a + grad_b))
        Sa = T / (omega * rho ** 2)[:, None, None]
        Sb = Sa[self.partner]
        acc = m * (np.einsum("aij,abj->ai", Sa, grad_a) + np.einsum("abij,abj->ai", Sb, grad_b))
        Ua = B / (omega * rho ** 2)[:, None]
        Ub = Ua[self.partner]
        grad_star = grad_b if self.xi_form == "symmetric" else grad_a
        div = m * (np.einsum("ai,abi->a", Ua, grad_a) + np.einsum("abi,abi->a", Ub, grad_star))
        return acc - self.xi * B / (4 * math.pi) * div[:, None]


def finite_difference_matrix(box, k, eps=1e-4):
    """A(k) column by column from the accelerations under dx = +-eps e cos(pi k.x0), projected on
    cos(pi k.x0): central differences at eps and 2 eps combined by Richardson's rule, (4 D(eps) - D(2 eps))/3,
    which removes their O(eps^2) error. Also the largest sin(pi k.x0) projection (zero for a real A)."""
    phase = math.pi * box.x0 @ k
    c, s = np.cos(phase), np.sin(phase)
    columns, leak = [], 0.0
    for e in np.eye(box.d):
        diffs = [(box.acceleration(step * c[:, None] * e) - box.acceleration(-step * c[:, None] * e)) / (2 * step)
                 for step in (eps, 2 * eps)]
        diff = (4 * diffs[0] - diffs[1]) / 3
        columns.append(c @ diff / (c @ c))
        leak = max(leak, float(np.max(np.abs(s @ diff))) / len(c))
    return np.array(columns).T, leak


def commensurate_wavevectors(lattice, n, count, seed):
    """`count` wavevectors k = (m/n) . reciprocal, periodic on the n^d box, m not all zero; includes m = n/2 e_1."""
    rng = np.random.default_rng(seed)
    picks = [np.eye(lattice.dim, dtype=int)[0] * (n // 2)]
    while len(picks) < count:
        m = rng.integers(0, n, lattice.dim)
        if m.any():
            picks.append(m)
    return [p / n @ lattice.reciprocal for p in picks]


BRUTE_CASES = [
    ("square", "cubic", 1.2, 6), ("hexagonal", "quintic", 1.1, 6), ("hexagonal", "cubic", 1.2, 6),
    ("sc", "cubic", 1.2, 4), ("bcc", "truncated-gaussian", 0.9, 4), ("fcc", "quintic", 0.9, 4), ("fcc", "cubic", 1.3, 4),
]


SCHEMES = [("standard", 0.0, "constant", "symmetric"), ("standard", 0.5, "constant", "symmetric"),
           ("standard", 1.0, "constant", "symmetric"), ("morris", 0.0, "constant", "symmetric"),
           ("standard", 0.5, "variable", "symmetric"), ("standard", 0.5, "variable", "paper"),
           ("morris", 0.0, "variable", "symmetric")]


@pytest.mark.parametrize("name,kernel,h,n", BRUTE_CASES)
@pytest.mark.parametrize("formulation,xi,h_mode,xi_form", SCHEMES)
def test_matrix_is_the_particles_linearisation(name, kernel, h, n, formulation, xi, h_mode, xi_form):
    """Eqs 4-9 on the particles of a periodic box of n^d cells (numpy, `ParticleBox`): eq 7 (standard, with
    the xi term; constant h or h = h_fact (m/rho)^(1/d) with Omega and W(h_a), W(h_b), the xi term's B_b part
    with W(h_b) or, 'paper', W(h_a)) or eq 34 (Morris), with eq 6 and the integrated eq 8. The difference
    quotient of dv/dt, projected on the wave, is A(k) e (dv/dt = A dx) for every polarisation e, every field
    direction (along an axis and off it), at four commensurate wavevectors (one on the zone face).

    Tolerance 1e-8 of max|A|. The central difference's error is C eps^2 with C up to ~1e2 dx^-2 relative to
    max|A| (measured: sc, cubic, k on the zone face), 1e-6 at eps = 1e-4; Richardson's rule leaves
    O(C^2 eps^4) ~ 1e-12 and the round-off eps_mach * sum|terms| / eps ~ 1e-10 (sum|terms|/max|A| ~ 1e2)."""
    lattice = LATTICES[name]
    fields = FIELDS_2D if lattice.dim == 2 else FIELDS_3D
    worst = 0.0
    for field in fields:
        box = ParticleBox(lattice, kernel, h, n, 0.1, xi, field, formulation, h_mode == "variable", xi_form)
        for k in commensurate_wavevectors(lattice, n, 4, seed=len(name)):
            brute, leak = finite_difference_matrix(box, k)
            a = lattice_dispersion(lattice, kernel, h, 0.1, xi, k, field=field, formulation=formulation,
                                   h_mode=h_mode, xi_form=xi_form).A
            scale = np.max(np.abs(a))
            assert leak < 1e-8 * scale
            worst = max(worst, np.max(np.abs(brute - a)) / scale)
            assert np.allclose(brute, a, rtol=0, atol=1e-8 * scale), (field, k)
    print(f"{name} {kernel} h={h} {formulation} xi={xi} {h_mode}/{xi_form}: max |FD - A| / max|A| = {worst:.2e}")


def test_particle_check_tells_the_schemes_apart():
    """The particle check above discriminates: in 3D with B0 off the axes, eq 20's printed field term
    (P0 phi psi + (b^2 I - b b)(phi . psi), exact in 2D) misses the particles' A by far more than its
    tolerance, and so does the constant-h matrix on the variable-h particles."""
    lattice, field = LATTICES["fcc"], (0.3, -0.5, 0.81)
    k = np.array([1, 0, 2]) / 4 @ lattice.reciprocal  # a generic wavevector (s has no zero component)
    brute, _ = finite_difference_matrix(ParticleBox(lattice, "quintic", 0.9, 4, 0.1, 0.5, field), k)
    res = lattice_dispersion(lattice, "quintic", 0.9, 0.1, 0.5, k, field=field)
    sums, _ = bravais_sums(lattice, "quintic", 0.9, k)
    s = sums.psi.imag
    b = res.field * math.sqrt(20.0)
    printed = res.A + _general_minus_printed_field_term(s, b)  # A with eq 20's field term
    scale = np.abs(res.A).max()
    assert np.abs(brute - res.A).max() < 1e-8 * scale
    assert np.abs(brute - printed).max() > 1e-3 * scale

    brute_var, _ = finite_difference_matrix(ParticleBox(lattice, "quintic", 0.9, 4, 0.1, 0.5, field,
                                                        variable_h=True), k)
    assert np.abs(brute_var - res.A).max() > 1e-3 * scale


def _general_minus_printed_field_term(s, b):
    """D_general - D_printed, which A = ... - D turns into A_printed - A_general."""
    bs = s @ b
    general = (b @ b) * np.outer(s, s) - bs * (np.outer(s, b) + np.outer(b, s)) + bs ** 2 * np.eye(3)
    printed = (b @ b * np.eye(3) - np.outer(b, b)) * (s @ s)
    return general - printed
