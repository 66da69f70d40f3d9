"""Class 13 (conftest.CLASSES), linear half: the vectorised dispersion solver over beta x xi x kernel x h x |k|, on and off the field
axis. No NaN or inf anywhere; the stability flag at k = pi/dx along B flips exactly at xi_min = (1 - beta)/2
(paper eq 26); each branch's omega^2 is continuous in |k| across the branch crossing."""
import itertools

import numpy as np
import pytest

from spmrepro.kernels import KERNELS
from spmrepro.linear.dispersion import dispersion, xi_min

from .conftest import Outcome

BETAS = (1.0, 0.1, 0.01, 1e-3, 1e-4)
H_OVER_DX = (1.0, 1.2, 1.5)
THETAS = (0.0, np.pi / 7, np.pi / 4, np.pi / 2)   # 0: along B; the others off the axis
K = np.logspace(-6, 0, 61)                         # |k| dx / pi


def xis(beta):
    """0, xi_min -+ 1e-3, 1/2, 1 (those inside [0, 1])."""
    x0 = float(xi_min(beta))
    return [x for x in (0.0, x0 - 1e-3, x0 + 1e-3, 0.5, 1.0) if 0.0 <= x <= 1.0]


CASES = [(beta, xi, kernel, h) for beta in BETAS for xi in xis(beta) for kernel in KERNELS for h in H_OVER_DX]


def _solve(kernel, h, beta, xi, k, thetas=THETAS):
    kk, tt = np.meshgrid(k, thetas, indexing="ij")
    return dispersion(kernel, h, beta, xi, kk * np.cos(tt), kk * np.sin(tt))


@pytest.mark.stress_quick
@pytest.mark.parametrize("beta", BETAS)
def test_sweep_is_finite_and_flips_at_xi_min(beta, record):
    """Every kernel, h, xi and |k| (on and off the axis) at one beta: all omega^2 finite, and the Nyquist mode along B
    compressible mode along B unstable exactly when xi < xi_min."""
    bad, flips, n = [], [], 0
    for b, xi, kernel, h in (c for c in CASES if c[0] == beta):
        res = _solve(kernel, h, b, xi, K)
        n += 2 * res.k.size
        for mode in (res.fast, res.slow):
            if not np.all(np.isfinite(mode.omega2)):
                bad.append((kernel, h, xi))
        nyquist = dispersion(kernel, h, b, xi, np.array([1.0]), np.array([0.0]))
        # eq 25-26 concern the compressible mode; the transverse one does not depend on xi (spmrepro.linear.scans)
        compressible = nyquist.fast if nyquist.fast.compressible[0] else nyquist.slow
        stable = bool(compressible.stable[0])
        if abs(xi - float(xi_min(b))) < 1e-12:
            continue   # exactly marginal (beta = 1, xi = 0): omega^2 = 0 up to round-off, either flag is right
        if stable != (xi > float(xi_min(b))):
            flips.append((kernel, h, xi, stable))
    record(13, Outcome(0, ""), f"linear sweep, beta = {beta:g}: 6 kernels x 3 h x {len(xis(beta))} xi x "
           f"{len(K)} |k| x {len(THETAS)} angles",
           f"{n} omega^2 values, {len(bad)} not finite; Nyquist stability flag wrong in {len(flips)} of "
           f"{len(KERNELS) * len(H_OVER_DX) * len(xis(beta))} cases")
    assert not bad, bad[:5]
    assert not flips, flips[:5]


@pytest.mark.stress_quick
@pytest.mark.parametrize("beta", BETAS)
def test_omega2_continuous_across_the_branch_crossing(beta, record):
    """Along |k| (linear grid up to pi/dx), halving the step halves the largest jump of each branch's omega^2:
    a Lipschitz-continuous branch (a discontinuity, e.g. a mislabelled crossing, keeps its jump)."""
    worst = 0.0
    for kernel, h in itertools.product(KERNELS, H_OVER_DX):
        xi = 1.0
        jumps = []
        for n in (401, 801):
            res = _solve(kernel, h, beta, xi, np.linspace(1e-6, 1.0, n))
            jumps.append(np.array([np.abs(np.diff(mode.omega2, axis=0)).max(axis=0) for mode in (res.fast, res.slow)]))
        ratio = float((jumps[1] / jumps[0]).max())
        worst = max(worst, ratio)
    record(13, Outcome(0, ""), f"omega^2 continuity along |k|, beta = {beta:g}, xi = 1, every kernel and h, 4 angles",
           f"largest jump ratio (step halved) {worst:.3f} (continuous: ~0.5)")
    assert worst < 0.6
