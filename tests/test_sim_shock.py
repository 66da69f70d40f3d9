"""Shock capturing: the isothermal Mach-4 colliding flow (physics §11.2) on a thin perturbed-lattice strip.

Exact plateau rho = 16 between shocks at x = +-0.25 t ([I15] Sec. 5.2). A box |x| < 1,
periodic, and t = 0.1: the rarefactions from the periodic seam reach |x| = 0.525, far from
the plateau |x| < 0.015 that is measured.
"""
import numpy as np
import pytest

from spmrepro.sim.effects import Cleaning, Isothermal
from spmrepro.sim.engine import Engine, Physics
from spmrepro.sim.state import Box, uniform_state
from spmrepro.sim.terms import STRESS_KINDS


def colliding_flow_plateau(beta, xi, xi_form="symmetric", stress="riemann", dx=0.01, t_end=0.1):
    rows = 10
    box = Box((-1.0, -0.5 * rows * dx), (1.0, 0.5 * rows * dx))
    b0 = np.sqrt(2.0 / beta) if beta else 0.0  # HL: beta = 2 P / B^2
    s = uniform_state(box, (int(round(2.0 / dx)), rows), 1.0, 1.2, B_hl=(b0, 0.0))
    s.x += 0.15 * dx * np.random.default_rng(0).standard_normal(s.x.shape)  # lets particles rearrange in 2D
    s.v[:, 0] = np.where(s.x[:, 0] < 0, 3.75, -3.75)
    physics = Physics(stress=stress, xi=xi, xi_form=xi_form, eos=Isothermal(1.0),
                      cleaning=Cleaning() if beta else None)
    eng = Engine(s, box, physics)
    while s.t < t_end:
        eng.step(min(eng.dt, t_end - s.t))
    return s.rho[np.abs(s.x[:, 0]) < 0.015].mean()


@pytest.mark.slow
@pytest.mark.parametrize("beta,xi", [(None, 0.0), (0.1, 0.5), (0.1, 1.0)])
def test_plateau_density(beta, xi):
    # measured at dx = 0.01: hydro 15.7, beta 0.1: 15.75 (xi = 1/2), 15.4 (xi = 1); [I15] Fig 9a: both match
    assert colliding_flow_plateau(beta, xi) == pytest.approx(16.0, rel=0.05)


@pytest.mark.slow
def test_artificial_dissipation_plateau():
    # alpha = 1 viscosity spreads the jump more: measured 15.1 for hydro at t = 0.1
    assert colliding_flow_plateau(None, 0.0, stress="artificial") == pytest.approx(16.0, rel=0.08)


@pytest.mark.slow
def test_paper_xi_form_fails_across_the_shock():
    """With grad W(h_a) in the xi term's B_b part ([I15] eq 7 as printed) the jump is far too small."""
    assert colliding_flow_plateau(0.1, 0.5, xi_form="paper") < 14.0  # measured 12.4
