"""The lattice dispersion solver against independent routes: brute-force sums, continuum limits
(eqs 27, 29, 31), the short-wavelength limit (eqs 25, 26) and the 1D cases (eqs 32, 33)."""
import math

import numpy as np
import pytest

from spmrepro.kernels import KERNELS, PAPER_KERNELS, get_kernel
from spmrepro.linear import dispersion, exact_phase_velocities, kernel_on_lattice, lattice_sums, xi_min

ALL_KERNELS = list(KERNELS)


def brute_force_sums(kernel, h, kx, ky, radius):
    """Eqs 22-24 summed term by term with complex exponentials, m0/rho0 = 1/sum W."""
    kern = get_kernel(kernel)
    n = int(radius * h) + 1
    psi = np.zeros(2, complex)
    phi = np.zeros(2, complex)
    Psi = np.zeros((2, 2), complex)
    total_w = 0.0
    k = math.pi * np.array([kx, ky])
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            r_vec = np.array([i, j], float)
            r = math.hypot(i, j)
            if r >= radius * h:
                continue
            total_w += kern.W(r, h)
            if r == 0:
                continue
            e = r_vec / r
            dw, d2w = kern.dW(r, h), kern.d2W(r, h)
            grad = dw * e
            hess = d2w * np.outer(e, e) + dw / r * (np.eye(2) - np.outer(e, e))
            phase = np.exp(-1j * k @ r_vec)
            psi += (1 - phase) * grad
            phi += (1 + phase) * grad
            Psi += (1 - phase) * hess
    return psi / total_w, phi / total_w, Psi / total_w


@pytest.mark.parametrize("kernel", ALL_KERNELS)
def test_factorised_sums_match_brute_force(kernel):
    rng = np.random.default_rng(7)
    kx, ky = rng.uniform(-1, 1, 5), rng.uniform(-1, 1, 5)
    sums = lattice_sums(kernel, 1.2, kx, ky)
    for p in range(5):
        psi, phi, Psi = brute_force_sums(kernel, 1.2, kx[p], ky[p], get_kernel(kernel).support)
        assert np.allclose(sums.psi[p], psi, atol=1e-13)
        assert np.allclose(sums.phi[p], phi, atol=1e-13)
        assert np.allclose(sums.Psi[p], Psi, atol=1e-13)


def test_grid_and_point_sums_agree():
    axis = np.linspace(-1, 1, 9)
    grid = lattice_sums("quintic", 1.2, axis, axis, grid=True)
    kx, ky = np.meshgrid(axis, axis, indexing="ij")
    points = lattice_sums("quintic", 1.2, kx, ky)
    assert np.allclose(grid.Psi, points.Psi, atol=1e-14) and np.allclose(grid.psi, points.psi, atol=1e-14)


def test_gaussian_summation_radius_is_converged():
    """Summing the Gaussian to 9h instead of 6h changes no sum by more than 1e-14."""
    for kx, ky in ((0.3, 0.1), (1.0, 0.0), (0.05, 0.7)):
        sums = lattice_sums("gaussian", 1.2, np.array([kx]), np.array([ky]))
        psi, _, Psi = brute_force_sums("gaussian", 1.2, kx, ky, 9.0)
        assert np.max(np.abs(sums.psi[0] - psi)) < 1e-14
        assert np.max(np.abs(sums.Psi[0] - Psi)) < 1e-14


@pytest.mark.parametrize("kx,ky", [(0.05, 0.0), (0.02, 0.04), (0.3, 0.2), (0.0, 0.5)])
def test_sums_reach_their_continuum_limits(kx, ky):
    """Eqs 27 and 29: psi -> -ik What, phi -> ik What, Psi -> k k What with What = exp(-h^2 k^2/4).

    For the Gaussian at h = 2 dx the lattice (aliasing) error is ~exp(-pi^2 h^2) ~ 1e-17, so the
    lattice sums equal the integrals to round-off at any k."""
    h = 2.0
    k = math.pi * np.array([kx, ky])
    w_hat = math.exp(-h * h * (k @ k) / 4)
    sums = lattice_sums("gaussian", h, np.array([kx]), np.array([ky]))
    assert np.allclose(sums.psi[0], -1j * k * w_hat, atol=1e-12)
    assert np.allclose(sums.phi[0], 1j * k * w_hat, atol=1e-12)
    assert np.allclose(sums.Psi[0], np.outer(k, k) * w_hat, atol=1e-12)


@pytest.mark.parametrize("formulation", ["standard", "morris"])
@pytest.mark.parametrize("beta", [1e-4, 0.01, 0.1, 1.0, 10.0])
@pytest.mark.parametrize("xi", [0.0, 0.5, 1.0])
def test_long_wavelength_limit(formulation, beta, xi):
    """At |k| dx/pi = 1e-6 the Gaussian at h = 2 dx reproduces the textbook speeds (eq 31, with the
    factor 1/2 restored) to 1e-6 relative, in every direction, for both formulations; also for xi below
    xi_min, which is unstable only near k = pi/dx."""
    theta = np.linspace(0.0, math.pi / 2 - 0.2, 9)
    k = 1e-6
    res = dispersion("gaussian", 2.0, beta, xi, k * np.cos(theta), k * np.sin(theta), formulation=formulation)
    fast, slow = exact_phase_velocities(beta, theta)
    assert np.allclose(res.fast.phase_velocity, fast, rtol=1e-6, atol=0)
    assert np.allclose(res.slow.phase_velocity, slow, rtol=1e-6, atol=0)


@pytest.mark.parametrize("kernel", ALL_KERNELS)
@pytest.mark.parametrize("xi", [0.3, 0.5, 0.8, 1.0])
def test_eq25_short_wavelength_limit(kernel, xi):
    """At k = (pi/dx, 0): phi = psi = 0 and the compressible mode has omega^2 = 2 P0/rho0 (1 - (1-2xi)/beta) Psi^xx."""
    beta = 0.1
    sums = lattice_sums(kernel, 1.2, np.array([1.0]), np.array([0.0]))
    assert np.max(np.abs(sums.psi)) < 1e-13 and np.max(np.abs(sums.phi)) < 1e-13
    expected = 2.0 * (1.0 - (1.0 - 2.0 * xi) / beta) * sums.Psi[0, 0, 0].real
    res = dispersion(kernel, 1.2, beta, xi, np.array([1.0]), np.array([0.0]))
    mode = res.fast if res.fast.compressible[0] else res.slow
    assert mode.compressible[0]
    assert mode.omega2[0] == pytest.approx(expected, rel=1e-12, abs=1e-13)


@pytest.mark.parametrize("kernel", ALL_KERNELS)
@pytest.mark.parametrize("beta", [0.1, 0.01, 0.001])
def test_xi_min_threshold(kernel, beta):
    """Eq 26: the k = pi/dx compressible mode is stable just above xi_min = (1 - beta)/2, unstable just below."""
    threshold = xi_min(beta)
    for xi, should_be_stable in ((threshold + 1e-3, True), (threshold - 1e-3, False)):
        res = dispersion(kernel, 1.2, beta, xi, np.array([1.0]), np.array([0.0]))
        mode = res.fast if res.fast.compressible[0] else res.slow
        assert bool(mode.stable[0]) is should_be_stable, f"{kernel} beta={beta} xi={xi}: omega2={mode.omega2[0]}"
        assert np.isnan(mode.phase_velocity[0]) is not should_be_stable


def one_dimensional_terms(kernel, h, kx, ky, axis):
    sums = lattice_sums(kernel, h, np.array([kx]), np.array([ky]))
    phi_psi = (sums.phi[0, axis] * sums.psi[0, axis]).real
    return sums.Psi[0, axis, axis].real - phi_psi, phi_psi


@pytest.mark.parametrize("kernel", PAPER_KERNELS)
@pytest.mark.parametrize("k", [0.05, 0.3, 0.7, 1.0])
@pytest.mark.parametrize("xi", [0.5, 1.0])
def test_eq33_parallel_propagation(kernel, k, xi):
    """Eq 33 (k along B0): omega^2 = {2c^2 + c_a^2 (2 xi - 1)}(Psi^xx - phi^x psi^x) + c^2 phi^x psi^x."""
    beta = 0.1
    ca2 = 2.0 / beta
    first, second = one_dimensional_terms(kernel, 1.2, k, 0.0, 0)
    expected = (2.0 + ca2 * (2 * xi - 1)) * first + second
    res = dispersion(kernel, 1.2, beta, xi, np.array([k]), np.array([0.0]))
    compressible = res.fast if res.fast.compressible[0] else res.slow
    assert compressible.omega2[0] == pytest.approx(expected, rel=1e-11, abs=1e-13)


@pytest.mark.parametrize("kernel", PAPER_KERNELS)
@pytest.mark.parametrize("k", [0.05, 0.3, 0.7, 1.0])
def test_eq32_perpendicular_propagation(kernel, k):
    """Eq 32 (k perpendicular to B0), corrected: omega^2 = (2c^2 + c_a^2)(Psi^yy - phi^y psi^y) + (c^2 + c_a^2) phi^y psi^y."""
    beta = 0.1
    ca2 = 2.0 / beta
    first, second = one_dimensional_terms(kernel, 1.2, 0.0, k, 1)
    expected = (2.0 + ca2) * first + (1.0 + ca2) * second
    res = dispersion(kernel, 1.2, beta, 1.0, np.array([0.0]), np.array([k]))
    compressible = res.fast if res.fast.compressible[0] else res.slow
    assert compressible.omega2[0] == pytest.approx(expected, rel=1e-11, abs=1e-13)


def test_extremes_give_no_nan():
    """beta down to 1e-4, every xi in [0, 1], the crossing at theta = 0, the Nyquist edge: finite omega^2,
    finite eigenvectors, booleans everywhere, NaN phase velocities only where flagged unstable (or k = 0)."""
    axis = np.linspace(-1, 1, 41)
    for kernel in ALL_KERNELS:
        for beta in (1e-4, 1e-2, 1.0):
            for xi in (0.0, 0.25, 0.5, 0.75, 1.0):
                res = dispersion(kernel, 1.2, beta, xi, axis, axis, grid=True)
                for mode in (res.fast, res.slow):
                    assert np.all(np.isfinite(mode.omega2))
                    assert np.all(np.isfinite(mode.eigenvector))
                    defined = mode.stable & (res.k > 0)
                    assert np.all(np.isfinite(mode.phase_velocity[defined]))
                    assert np.all(np.isnan(mode.phase_velocity[~mode.stable]))


def test_branch_crossing_is_resolved_without_nan():
    """At theta = 0 the two branches cross near k dx/pi ~ 0.4 (Fig 6a): on a fine k axis the compressible
    mode moves from the slow to the fast branch exactly once, and nothing is NaN. (Near k = pi/dx the
    incompressible branch has omega^2 < 0, since the lattice sum Psi^yy(pi/dx, 0) is slightly negative for
    the Gaussian at h = 1.2 dx; it is flagged unstable, and only there is the phase velocity NaN.)"""
    k = np.linspace(0.001, 1.0, 2001)
    res = dispersion("gaussian", 1.2, 0.1, 1.0, k, 0 * k)
    assert np.all(np.isfinite(res.fast.phase_velocity))
    assert np.all(np.isfinite(res.slow.phase_velocity[res.slow.stable]))
    assert np.all(~res.slow.compressible[~res.slow.stable]) and np.all(k[~res.slow.stable] > 0.9)
    assert np.all(res.slow.compressible ^ res.fast.compressible)
    switches = np.flatnonzero(np.diff(res.slow.compressible.astype(int)))
    assert switches.size == 1
    assert 0.3 < k[switches[0]] < 0.5


def test_mode_character_at_small_k():
    """Low beta: along B0 the fast mode is the incompressible Alfven-like wave, across B0 it is compressible."""
    res = dispersion("gaussian", 1.2, 0.1, 1.0, np.array([1e-3, 0.0]), np.array([0.0, 1e-3]))
    assert not res.fast.compressible[0] and res.slow.compressible[0]
    assert res.fast.compressible[1] and not res.slow.compressible[1]


def test_norm_options():
    """m0/rho0 = 1/sum W equals dx^2 where the lattice sum of W is exact (Gaussian, h = 2 dx)
    and differs where it is not (cubic, h = dx)."""
    kx, ky = np.array([0.3]), np.array([0.2])
    a = dispersion("gaussian", 2.0, 0.1, 1.0, kx, ky, norm="sph")
    b = dispersion("gaussian", 2.0, 0.1, 1.0, kx, ky, norm="dx2")
    assert a.slow.omega2[0] == pytest.approx(b.slow.omega2[0], rel=1e-12)
    c = dispersion("cubic", 1.0, 0.1, 1.0, kx, ky, norm="sph")
    d = dispersion("cubic", 1.0, 0.1, 1.0, kx, ky, norm="dx2")
    total_w = kernel_on_lattice("cubic", 1.0).W.sum()
    assert abs(total_w - 1.0) > 5e-4
    # every lattice sum scales with m0/rho0, and omega^2 is linear in the sums (A = ... sums + sums^2 terms)
    assert c.fast.omega2[0] != pytest.approx(d.fast.omega2[0], rel=1e-4)


def test_map_grid_shape_and_origin():
    axis = np.linspace(-1, 1, 11)
    res = dispersion("cubic", 1.2, 0.1, 0.5, axis, axis[:7], grid=True)
    assert res.slow.omega2.shape == (11, 7)
    centre = (5, 5)
    assert res.k[centre] == 0 and np.isnan(res.slow.phase_velocity[centre]) and res.slow.omega2[centre] == 0
