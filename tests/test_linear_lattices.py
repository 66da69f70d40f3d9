"""The dispersion solver on Bravais lattices (spmrepro.linear.bravais, .general) against independent routes:
SPMHD accelerations on displaced particles, the continuum, the square lattice's factorised sums."""
import itertools
import math

import numpy as np
import pytest

from spmrepro.errors import InputError
from spmrepro.kernels import get_kernel
from spmrepro.linear import (LATTICES, dispersion, grad_h_sums, lattice_dispersion,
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


# ---------------------------------------------------------------------------------------------------------
# The square lattice by both routes.

@pytest.mark.parametrize("kernel", ["gaussian", "truncated-gaussian", "cubic", "quintic", "wendland-c2"])
@pytest.mark.parametrize("formulation", ["standard", "morris"])
@pytest.mark.parametrize("h_mode,xi_form", [("constant", "symmetric"), ("variable", "symmetric"), ("variable", "paper")])
def test_square_lattice_by_both_routes(kernel, formulation, h_mode, xi_form):
    """The general sums over lattice vectors reproduce the square lattice's factorised sums: A to 1e-14 of
    max|A| (measured: 1e-15), both branches' omega^2 to 1e-13 of the fast one, the same compressible flags;
    norm 'cell' is the square's 'dx2'."""
    rng = np.random.default_rng(3)
    kx, ky = rng.uniform(-1, 1, 40), rng.uniform(-1, 1, 40)
    k = np.stack([kx, ky], -1)
    for norm, square_norm in (("sph", "sph"), ("cell", "dx2")):
        sq = dispersion(kernel, 1.2, 0.1, 0.5, kx, ky, formulation=formulation, norm=square_norm,
                        h_mode=h_mode, xi_form=xi_form)
        gen = lattice_dispersion("square", kernel, 1.2, 0.1, 0.5, k, formulation=formulation, norm=norm,
                                 h_mode=h_mode, xi_form=xi_form)
        grad_h = grad_h_sums(kernel, 1.2, kx, ky, norm=square_norm) if h_mode == "variable" else None
        a = stress_matrix(lattice_sums(kernel, 1.2, kx, ky, norm=square_norm), 0.1, 0.5, formulation,
                          grad_h=grad_h, xi_form=xi_form)
        assert np.abs(gen.A - a).max() < 1e-14 * np.abs(a).max()
        for name in ("fast", "slow"):
            ours, theirs = getattr(gen, name), getattr(sq, name)
            assert np.abs(ours.omega2 - theirs.omega2).max() < 1e-13 * np.abs(sq.fast.omega2).max()
            assert np.array_equal(ours.compressible, theirs.compressible)
            assert np.array_equal(ours.stable, theirs.stable)
            assert np.allclose(ours.exact_phase_velocity, theirs.exact_phase_velocity, rtol=1e-14, atol=0)


# ---------------------------------------------------------------------------------------------------------
# The continuum.

def _smallest_reciprocal(lattice):
    return min(np.linalg.norm(g) for g in lattice._reciprocal_shell())


@pytest.mark.parametrize("name", list(LATTICES))
def test_gaussian_sums_are_the_continuum_integrals(name):
    """Eqs 27, 29 on every lattice: for the Gaussian, psi -> -ik What, Psi -> k k What, What = exp(-(kh)^2/4)
    (k in physical units). By Poisson's summation formula the lattice sum differs from the integral by the
    transform at k - G for the reciprocal vectors G, exp(-(pi (|G| - |k|) h)^2/4) each: at h = 2 dx and
    |k| <= 0.3 pi/dx, below 4e-13 for the shortest |G| (2 pi/dx, square and sc); tolerance 1e-11."""
    lattice = LATTICES[name]
    rng = np.random.default_rng(11)
    directions = rng.normal(size=(12, lattice.dim))
    k = 0.3 * rng.uniform(0.05, 1, (12, 1)) * directions / np.linalg.norm(directions, axis=1, keepdims=True)
    h = 2.0
    sums, _ = bravais_sums(lattice, "gaussian", h, k)
    kp = math.pi * k
    w_hat = np.exp(-(h * h) * np.sum(kp * kp, axis=1) / 4)
    assert _smallest_reciprocal(lattice) >= 2.0 - 1e-12
    assert np.abs(sums.psi - (-1j * kp * w_hat[:, None])).max() < 1e-11
    assert np.abs(sums.Psi - kp[:, :, None] * kp[:, None, :] * w_hat[:, None, None]).max() < 1e-11


def _ideal_mhd_speeds(beta, cos_theta):
    """Fast, slow and Alfven speeds of isothermal ideal MHD (c = 1) at cos(angle to B0)."""
    ca2 = 2.0 / beta
    root = np.sqrt((1 + ca2) ** 2 - 4 * ca2 * cos_theta ** 2)
    return np.sqrt(0.5 * (1 + ca2 + root)), np.sqrt(0.5 * (1 + ca2 - root)), np.sqrt(ca2) * np.abs(cos_theta)


@pytest.mark.parametrize("name", list(LATTICES))
@pytest.mark.parametrize("h_mode", ["constant", "variable"])
@pytest.mark.parametrize("formulation", ["standard", "morris"])
def test_long_wavelength_limit_is_ideal_mhd(name, h_mode, formulation):
    """At |k| = 1e-5 pi/dx the Gaussian at h = 2 dx gives the fast, slow (and in 3D Alfven) speeds of ideal
    MHD at angle theta to B0, for fields along and off the axes, xi = 0, 1/2, 1, beta = 0.01, 0.1, 1.

    Tolerance: the Gaussian's long-wave error. A departs from the ideal k^2 [...] by terms of relative size
    (kh)^2 with coefficients up to |T0| + P0 + c_a^2 <= 1 + 2 c_a^2 (Psi - s s = k k What (1 - What),
    What^2 = 1 - (kh)^2/2, and the variable h's h d_h What = -(kh)^2 What/2), so |delta v|/v <=
    (1 + 2 c_a^2)(kh)^2/v^2 with a factor 2 for the eigenvectors' conditioning; angles with cos^2 theta < 0.05
    are left out (there the slow speed, and the error's denominator, vanish)."""
    lattice = LATTICES[name]
    fields = FIELDS_2D if lattice.dim == 2 else FIELDS_3D
    rng = np.random.default_rng(5)
    k_abs, h = 1e-5, 2.0
    worst = 0.0
    for field in fields:
        directions = rng.normal(size=(20, lattice.dim))
        k = k_abs * directions / np.linalg.norm(directions, axis=1, keepdims=True)
        for beta in (0.01, 0.1, 1.0):
            for xi in (0.0, 0.5, 1.0):
                res = lattice_dispersion(lattice, "gaussian", h, beta, xi, k, field=field, formulation=formulation,
                                         h_mode=h_mode)
                keep = res.cos_theta ** 2 >= 0.05
                fast, slow, alfven = _ideal_mhd_speeds(beta, res.cos_theta)
                tol = 2 * (1 + 4 / beta) * (math.pi * k_abs * h) ** 2
                for mode, exact in ((res.fast, fast), (res.slow, slow), (res.alfven, alfven)):
                    if mode is None:
                        continue
                    rel = np.abs(mode.phase_velocity / exact - 1)[keep]
                    assert np.all(rel <= tol / exact[keep] ** 2), (field, beta, xi)
                    assert np.allclose(mode.exact_phase_velocity, exact, rtol=1e-9, atol=0)  # `exact`: its root cancels
                    worst = max(worst, float(rel.max()))
    print(f"{name} {h_mode} {formulation}: max |v/v_MHD - 1| = {worst:.1e}")


# ---------------------------------------------------------------------------------------------------------
# 3D: the field along a lattice axis and off it.

ZONE_FACE_ALONG_X = [("sc", "X"), ("bcc", "H"), ("fcc", "X")]


@pytest.mark.parametrize("name,point", ZONE_FACE_ALONG_X)
@pytest.mark.parametrize("kernel", ["truncated-gaussian", "cubic", "quintic"])
def test_field_along_axis_zone_point_is_eq25(name, point, kernel):
    """B0 along the cube axis x and k at the zone point on that axis (sc X, bcc H, fcc X, where 2k is a
    reciprocal vector): every sine sum vanishes, A = 2 T0 Psi, Psi is diagonal (the cube's mirrors), and the
    compressible branch is eq 25, omega^2 = 2 P0 (1 - (1 - 2 xi)/beta) Psi^xx: stable just above
    xi_min = (1 - beta)/2 and unstable just below (eq 26), as on the square lattice."""
    lattice = LATTICES[name]
    k = lattice.points[point]
    sums, _ = bravais_sums(lattice, kernel, 1.2, k)
    assert np.abs(sums.psi).max() < 1e-13
    assert np.abs(sums.Psi - np.diag(np.diag(sums.Psi))).max() < 1e-13
    for beta in (0.1, 0.01):
        threshold = float(xi_min(beta))
        for xi, stable in ((threshold + 1e-3, True), (threshold - 1e-3, False)):
            res = lattice_dispersion(lattice, kernel, 1.2, beta, xi, k)
            mode = next(m for m in res.modes.values() if m.compressible)
            expected = 2.0 * (1.0 - (1.0 - 2.0 * xi) / beta) * sums.Psi[0, 0].real
            assert mode.omega2 == pytest.approx(expected, rel=1e-12, abs=1e-13)
            assert bool(mode.stable) is stable


@pytest.mark.parametrize("name", ["sc", "bcc", "fcc"])
def test_field_along_axis_decouples_the_alfven_wave(name):
    """B0 along x and k in the (x, y) plane: z -> -z maps the lattice and the field to themselves, so the
    z polarisation decouples (A^xz = A^yz = 0); the Alfven-like branch is it, with omega^2 = -A^zz, and the
    in-plane branches are the 2 x 2 block's."""
    lattice = LATTICES[name]
    rng = np.random.default_rng(2)
    k = np.concatenate([rng.uniform(-1, 1, (30, 2)), np.zeros((30, 1))], axis=1)
    res = lattice_dispersion(lattice, "quintic", 1.2, 0.1, 0.5, k)
    scale = np.abs(res.A).max()
    assert np.abs(res.A[:, :2, 2]).max() < 1e-14 * scale and np.abs(res.A[:, 2, :2]).max() < 1e-14 * scale
    assert np.allclose(res.alfven.omega2, -res.A[:, 2, 2], rtol=1e-12, atol=1e-14 * scale)
    assert np.allclose(np.abs(res.alfven.eigenvector[:, 2]), 1.0, rtol=0, atol=1e-12)
    plane = np.linalg.eigvals(-res.A[:, :2, :2]).real
    assert np.allclose(np.sort(plane, axis=1)[:, ::-1], np.stack([res.fast.omega2, res.slow.omega2], 1),
                       rtol=1e-12, atol=1e-13 * scale)


@pytest.mark.parametrize("name", ["sc", "bcc", "fcc"])
def test_field_off_axis_follows_the_cube_symmetry(name):
    """B0 along (1, 1, 1) and off every symmetry axis: a permutation of the cube axes maps each lattice to
    itself, so rotating k and B0 together leaves every omega^2 unchanged, while rotating k alone does not
    (the field direction matters: the branches couple, A has no zero entry)."""
    lattice = LATTICES[name]
    rng = np.random.default_rng(4)
    k = rng.uniform(-1, 1, (30, 3))
    perm = [1, 2, 0]
    for field in ((1.0, 1.0, 1.0), (0.3, -0.5, 0.81)):
        field = np.array(field)
        res = lattice_dispersion(lattice, "cubic", 1.2, 0.1, 0.5, k, field=field)
        turned = lattice_dispersion(lattice, "cubic", 1.2, 0.1, 0.5, k[:, perm], field=field[perm])
        assert np.allclose(res.omega2, turned.omega2, rtol=1e-12, atol=1e-13 * np.abs(res.omega2).max())
        assert np.min(np.abs(res.A)) > 0
    generic = lattice_dispersion(lattice, "cubic", 1.2, 0.1, 0.5, k, field=(0.3, -0.5, 0.81))
    k_only = lattice_dispersion(lattice, "cubic", 1.2, 0.1, 0.5, k[:, perm], field=(0.3, -0.5, 0.81))
    assert np.abs(generic.omega2 - k_only.omega2).max() > 1e-3 * np.abs(generic.omega2).max()


# ---------------------------------------------------------------------------------------------------------
# Lattice structures and input.

NEAREST = {"square": 1.0, "hexagonal": (2 / math.sqrt(3)) ** 0.5, "sc": 1.0,
           "bcc": 2 ** (1 / 3) * math.sqrt(3) / 2, "fcc": 4 ** (1 / 3) / math.sqrt(2)}
COORDINATION = {"square": 4, "hexagonal": 6, "sc": 6, "bcc": 8, "fcc": 12}


@pytest.mark.parametrize("name", list(LATTICES))
def test_lattice_conventions(name):
    """One particle per cell of volume dx^d; a_i . b_j = 2 delta_ij (b in units pi/dx); the nearest
    neighbours at the distance and in the number the lattice type has; every named point in the closed first
    zone, Gamma inside and the others on its boundary; reduce_to_first_zone moves by reciprocal vectors only;
    the sums are periodic in k with the reciprocal lattice."""
    lattice = LATTICES[name]
    assert lattice.cell_volume == pytest.approx(1.0, rel=1e-14)
    assert np.allclose(lattice.primitive @ lattice.reciprocal.T, 2 * np.eye(lattice.dim), atol=1e-14)
    _, r = lattice.vectors(1.5 * NEAREST[name])
    dist = np.linalg.norm(r, axis=1)
    assert dist.min() == pytest.approx(NEAREST[name], rel=1e-12)
    assert 2 * np.sum(np.isclose(dist, NEAREST[name], rtol=1e-12)) == COORDINATION[name]
    for point, k in lattice.points.items():
        assert lattice.in_first_zone(k)
        assert bool(lattice.in_first_zone(1.001 * k)) == (point == "Gamma")
    rng = np.random.default_rng(9)
    k = rng.uniform(-3, 3, (50, lattice.dim))
    reduced = lattice.reduce_to_first_zone(k)
    assert lattice.in_first_zone(reduced).all()
    coeff = (k - reduced) @ lattice.primitive.T / 2
    assert np.allclose(coeff, np.round(coeff), atol=1e-9)
    a, b = (lattice_dispersion(lattice, "quintic", 1.2, 0.1, 0.5, kk).A for kk in (k, reduced))
    assert np.allclose(a, b, rtol=0, atol=1e-11 * np.abs(a).max())


def test_custom_primitive_vectors_are_rescaled():
    """make_lattice takes primitive vectors in any unit and rescales them to cell volume 1: a square lattice
    given with spacing 3 is the square lattice."""
    big = make_lattice("square3", [[3, 0], [0, 3]], {"X": [1, 0]})
    assert np.allclose(big.primitive, np.eye(2)) and np.allclose(big.points["X"], [3, 0])
    k = np.array([[0.3, 0.1]])
    assert np.allclose(lattice_dispersion(big, "cubic", 1.2, 0.1, 0.5, k).A,
                       lattice_dispersion("square", "cubic", 1.2, 0.1, 0.5, k).A, rtol=1e-14, atol=0)


@pytest.mark.parametrize("kwargs,key", [
    ({"lattice": "triangular"}, "lattice:"), ({"k": [0.1, 0.2]}, "k:"), ({"k": [0.1, np.nan, 0.0]}, "k:"),
    ({"field": (0, 0, 0)}, "field:"), ({"field": (1, 0)}, "field:"), ({"norm": "dx2"}, "norm:"),
    ({"kernel": "spline"}, "kernel:"), ({"xi": 1.5}, "xi:"), ({"h_mode": "adaptive"}, "h_mode:"),
])
def test_bad_input_names_the_key(kwargs, key):
    args = dict(lattice="bcc", kernel="cubic", h_over_dx=1.2, beta=0.1, xi=0.5, k=[0.1, 0.2, 0.0])
    args.update(kwargs)
    with pytest.raises(InputError, match=f"^{key}"):
        lattice_dispersion(args.pop("lattice"), args.pop("kernel"), args.pop("h_over_dx"), args.pop("beta"),
                           args.pop("xi"), args.pop("k"), **args)
    with pytest.raises(InputError, match="^primitive:"):
        make_lattice("flat", [[1, 0], [2, 0]])


@pytest.mark.parametrize("name", ["sc", "bcc", "fcc"])
def test_wave_along_the_field_in_3d(name):
    """k along B0 (x), where the Alfven direction b x k is undefined: the sound wave is the compressible
    branch, labelled slow at beta < 2 (c < c_a) and fast at beta > 2; the two transverse branches are
    degenerate (the cube's four-fold axis) at the Alfven speed, one labelled alfven, the other fast or slow."""
    k = np.array([[1e-4, 0.0, 0.0]])
    for beta, sound in ((0.1, "slow"), (10.0, "fast")):
        res = lattice_dispersion(name, "gaussian", 2.0, beta, 0.5, k)
        ca = math.sqrt(2 / beta)
        bound = 2 * (1 + 4 / beta) * (math.pi * 1e-4 * 2.0) ** 2  # the long-wave bound above, times v^2
        assert res.modes[sound].compressible[0]
        assert res.modes[sound].phase_velocity[0] == pytest.approx(1.0, rel=bound)
        transverse = [m for m in res.modes.values() if not m.compressible[0]]
        assert len(transverse) == 2 and any(m is res.alfven for m in transverse)
        for mode in transverse:
            assert mode.phase_velocity[0] == pytest.approx(ca, rel=bound / ca ** 2)
