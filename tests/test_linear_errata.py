"""Each erratum in spmrepro.linear.errata, shown by computation."""
import math

import numpy as np
import pytest

from spmrepro.kernels import get_kernel
from spmrepro.linear import dispersion, exact_phase_velocities, lattice_sums
from spmrepro.linear.errata import ERRATA


def test_every_erratum_names_an_existing_test():
    import pathlib
    root = pathlib.Path(__file__).resolve().parent.parent
    for erratum in ERRATA:
        path, name = erratum["test"].split("::")
        assert f"def {name}(" in (root / path).read_text(), erratum["id"]


def test_induction_needs_minus_sign():
    """Eq 8: for v = (s x, 0) on a lattice, sum_b m (v_a - v_b)^x d_x W_ab = -rho0 s, so
    d(B/rho)/dt = +(B/rho . grad) v = +s B_x/rho needs the minus sign in front of the sum."""
    kern = get_kernel("truncated-gaussian")
    h, shear = 1.2, 0.7
    n = int(kern.support * h) + 1
    offsets = np.arange(-n, n + 1, dtype=float)
    rx, ry = np.meshgrid(offsets, offsets, indexing="ij")
    r = np.hypot(rx, ry)
    safe = np.where(r == 0, 1.0, r)
    grad_x = np.where(r == 0, 0.0, kern.dW(r, h) * rx / safe)
    rho0 = kern.W(r, h).sum()
    v_a_minus_v_b = shear * rx
    total = np.sum(v_a_minus_v_b * grad_x)
    assert total == pytest.approx(-rho0 * shear, rel=2e-3)
    b_over_rho = 1.0 / rho0
    printed = +b_over_rho / rho0 * total
    corrected = -b_over_rho / rho0 * total
    assert corrected == pytest.approx(shear * b_over_rho, rel=2e-3)
    assert printed < 0


def test_eq31_needs_factor_half():
    """As printed, eq 31 gives c_f(pi/2) = sqrt(2 (c^2 + c_a^2)); the text (and the lattice solve) give sqrt(c^2 + c_a^2)."""
    beta = 0.1
    ca2 = 2 / beta
    printed_fast2 = (1 + ca2) + math.sqrt((1 + ca2) ** 2)
    res = dispersion("gaussian", 2.0, beta, 1.0, np.array([0.0]), np.array([1e-5]))
    assert res.fast.phase_velocity[0] == pytest.approx(math.sqrt(1 + ca2), rel=1e-6)
    assert res.fast.phase_velocity[0] != pytest.approx(math.sqrt(printed_fast2), rel=0.1)
    assert exact_phase_velocities(beta, math.pi / 2)[0] == pytest.approx(math.sqrt(1 + ca2))


@pytest.mark.parametrize("k", [0.1, 0.5, 0.9])
def test_eq32_coefficient(k):
    """The full solve at k_x = 0 matches (2c^2 + c_a^2)(Psi - phi psi) + (c^2 + c_a^2) phi psi, not (c^2 + 2 c_a^2)(...)."""
    beta = 0.1
    ca2 = 2 / beta
    sums = lattice_sums("cubic", 1.0, np.array([0.0]), np.array([k]))
    phi_psi = (sums.phi[0, 1] * sums.psi[0, 1]).real
    first = sums.Psi[0, 1, 1].real - phi_psi
    corrected = (2 + ca2) * first + (1 + ca2) * phi_psi
    printed = (1 + 2 * ca2) * first + (1 + ca2) * phi_psi
    res = dispersion("cubic", 1.0, beta, 1.0, np.array([0.0]), np.array([k]))
    got = res.fast.omega2[0]
    assert got == pytest.approx(corrected, rel=1e-12)
    assert abs(got - printed) > 1e-3 * abs(got)
