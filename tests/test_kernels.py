"""Kernel normalisation, continuity, and derivatives against finite differences (paper eqs 10-12)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from spmrepro.errors import InputError
from spmrepro.kernels import KERNELS, get_kernel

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
