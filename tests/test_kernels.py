"""Kernel normalisation, continuity, and derivatives against finite differences (paper eqs 10-12)."""
import math

import numba
import numpy as np
import pytest
from scipy.integrate import quad

from spmrepro.errors import InputError
from spmrepro.tabulated_exp import exp
from spmrepro.kernels import KERNELS, get_kernel, shape_d1, shape_d1_row, shape_slope_dh, shape_slope_dh_row

BREAKS = {"cubic": (1.0, 2.0), "quintic": (1.0, 2.0, 3.0), "wendland-c2": (2.0,), "wendland-c4": (2.0,)}
# Truncated Gaussian loses the weight beyond s = 3.1 and is not renormalised: 1 - integral = tail.
TAIL = {
    1: math.erfc(3.1),
    2: math.exp(-3.1 ** 2),
    3: math.erfc(3.1) + 2 * 3.1 / math.sqrt(math.pi) * math.exp(-3.1 ** 2),
}


def integral(kernel, dim):
    pts = [1.0, 2.0, 3.0]
    measure = {1: lambda r: 2.0, 2: lambda r: 2 * math.pi * r, 3: lambda r: 4 * math.pi * r * r}[dim]
    return quad(lambda r: measure(r) * kernel.W(r, 1.0, dim), 0, kernel.support, points=pts, limit=200)[0]


@pytest.mark.parametrize("name", KERNELS)
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_normalisation(name, dim):
    kernel = get_kernel(name)
    expected = 1.0 - TAIL[dim] if name == "truncated-gaussian" else 1.0
    got = integral(kernel, dim)
    assert got == pytest.approx(expected, abs=1e-9), f"{name} dim={dim}: {got} vs {expected}"


def test_truncated_gaussian_tail_is_the_documented_weight():
    assert 1.0 - integral(get_kernel("truncated-gaussian"), 2) == pytest.approx(6.7e-5, rel=0.01)


def test_gaussian_summation_radius_is_converged():
    """Beyond the summation radius 6h the Gaussian weight (2D) is e^-36 ~ 2e-16: below double precision."""
    kernel = get_kernel("gaussian")
    r = kernel.support
    assert math.exp(-r * r) < 3e-16
    assert integral(kernel, 2) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("name", [n for n in KERNELS if n in BREAKS])
def test_continuity_at_break_points(name):
    kernel = get_kernel(name)
    eps = 1e-9
    for s in BREAKS[name]:
        for f in (kernel.W, kernel.dW):
            left, right = f(s - eps), f(s + eps)
            assert abs(left - right) < 1e-7, f"{name}: {f.__name__} jumps at s={s}: {left} vs {right}"


def test_quintic_is_continuous_only_with_corrected_coefficient():
    """Erratum: with the printed -120 s^2 in the middle branch, W6 jumps at s=1 (66-... vs 26)."""
    s = 1.0
    inner = -10 * s ** 5 + 30 * s ** 4 - 60 * s ** 2 + 66
    printed = 5 * s ** 5 - 45 * s ** 4 + 150 * s ** 3 - 120 * s ** 2 + 75 * s + 51
    corrected = 5 * s ** 5 - 45 * s ** 4 + 150 * s ** 3 - 210 * s ** 2 + 75 * s + 51
    assert inner == corrected == 26
    assert printed != inner
    c2 = 7 / (478 * math.pi)
    assert get_kernel("quintic").W(s) == pytest.approx(c2 * 26)


@pytest.mark.parametrize("name", KERNELS)
def test_derivatives_match_finite_differences(name):
    kernel = get_kernel(name)
    s = np.linspace(0.013, kernel.support - 0.013, 997)
    s = s[np.all(np.abs(s[:, None] - np.array(BREAKS.get(name, (99.0,)))[None, :]) > 1e-4, axis=1)]
    eps = 1e-5
    fd1 = (kernel.W(s + eps) - kernel.W(s - eps)) / (2 * eps)
    fd2 = (kernel.dW(s + eps) - kernel.dW(s - eps)) / (2 * eps)
    assert np.max(np.abs(fd1 - kernel.dW(s))) < 1e-8
    assert np.max(np.abs(fd2 - kernel.d2W(s))) < 1e-8


@pytest.mark.parametrize("name", KERNELS)
def test_scaling_with_h(name):
    kernel = get_kernel(name)
    r = np.linspace(0, 2.0, 11)
    for dim in (1, 2, 3):
        assert np.allclose(kernel.W(r, 1.7, dim), kernel.W(r / 1.7, 1.0, dim) / 1.7 ** dim)
        assert np.allclose(kernel.dW(r, 1.7, dim), kernel.dW(r / 1.7, 1.0, dim) / 1.7 ** (dim + 1))


def test_unknown_kernel_names_the_value():
    with pytest.raises(InputError, match="kernel.*'spline'"):
        get_kernel("spline")


# -- the tabulated exp the Gaussians use (spmrepro/tabulated_exp.py) ------------------------------------
@numba.njit
def _exp_loop(xs, out):
    for i in range(xs.size):
        out[i] = exp(xs[i])


def _exp_array(xs):
    out = np.empty_like(xs)
    _exp_loop(xs, out)
    return out


def _glibc_fma_exp() -> bool:
    """math.exp is glibc >= 2.28's exp in its FMA build (what tabulated_exp reproduces)."""
    import platform

    libc, version = platform.libc_ver()
    try:
        flags = open("/proc/cpuinfo").read()
    except OSError:
        return False
    return (libc == "glibc" and tuple(int(v) for v in version.split(".")[:2]) >= (2, 28)
            and platform.machine() == "x86_64" and " fma " in flags)


@pytest.mark.skipif(not _glibc_fma_exp(), reason="math.exp is not glibc's FMA exp on this machine")
def test_tabulated_exp_is_glibc_exp_bit_for_bit():
    # the kernels' range (-s^2, s < 6 for the full Gaussian), densely, and glibc's whole table path |x| < 512
    rng = np.random.default_rng(7)
    xs = np.concatenate([-np.linspace(0.0, 40.0, 1_000_001), rng.uniform(-511.9, 511.9, 500_000),
                         rng.uniform(-1e-3, 1e-3, 100_000), [0.0, -0.0, 5e-324, -1e-300]])
    want = np.array([math.exp(x) for x in xs])
    got = _exp_array(xs)
    bad = np.flatnonzero(got.view(np.uint64) != want.view(np.uint64))
    assert bad.size == 0, f"{bad.size} differ, first at x = {xs[bad[0]]!r}"


def test_tabulated_exp_error_is_within_its_bound():
    """The algorithm's bound (optimized-routines exp.c): 0.5 + 1.11/N ulp + polynomial error < 0.51 ulp."""
    from decimal import Decimal, localcontext

    rng = np.random.default_rng(8)
    xs = np.concatenate([-rng.uniform(0.0, 40.0, 3000), rng.uniform(-511.0, 511.0, 1000)])
    got = _exp_array(xs)
    with localcontext() as ctx:
        ctx.prec = 40
        worst = max(abs(float((Decimal(g) - Decimal(x).exp()) / Decimal(math.ulp(g)))) for x, g in zip(xs, got))
    assert worst < 0.51


@numba.njit
def _row_and_scalar(kid, r, inv_h):
    n = r.size
    f, d1, dh, slope = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    shape_slope_dh_row(kid, r, inv_h, n, 2, f, d1, dh)
    shape_d1_row(kid, r, inv_h, n, slope)
    g = np.empty((n, 4))
    for k in range(n):
        g[k, 0], g[k, 1], g[k, 2] = shape_slope_dh(kid, r[k] * inv_h, 2)
        g[k, 3] = shape_d1(kid, r[k] * inv_h)
    return f, d1, dh, slope, g


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_slope_rows_are_the_scalar_functions(name):
    """The row functions the density solve (shape_slope_dh_row) and the pair loops (shape_d1_row) run
    give the scalar functions' bits, inside the support, at its edge and beyond it."""
    k = get_kernel(name)
    r = np.linspace(0.0, 1.3 * k.support, 997)
    f, d1, dh, slope, g = _row_and_scalar(k.kid, r, 1.0 / 1.1)
    assert np.array_equal(slope, g[:, 3]) and np.array_equal(slope, g[:, 1])
    assert np.array_equal(f, g[:, 0]) and np.array_equal(d1, g[:, 1]) and np.array_equal(dh, g[:, 2])
