"""Walls keep particles inside (physics §9): a particle that crosses a wall in a step is mirrored back.

Mirror ghosts push gas away from a wall, but a fast or nearly pressureless particle can still
overshoot in one step; the step reflects it (position mirrored, normal velocity and acceleration reversed).
"""
import numpy as np
import pytest

from spmrepro.sim.effects import Isothermal, TanhGravity
from spmrepro.sim.engine import Engine, Physics
from spmrepro.sim.state import PERIODIC, WALL, Box, uniform_state


def test_box_reflect_mirrors_position_and_normal_components():
    box = Box((0.0, 0.0), (1.0, 1.0), (WALL, PERIODIC))
    x = np.array([[-0.1, 0.5], [1.2, 0.3], [0.5, 1.5], [0.4, -0.2]])
    v = np.array([[-1.0, 2.0], [3.0, -4.0], [5.0, 6.0], [7.0, 8.0]])
    a = v.copy() * 10
    box.reflect(x, v, a)
    np.testing.assert_allclose(x, [[0.1, 0.5], [0.8, 0.3], [0.5, 1.5], [0.4, -0.2]], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(v, [[1.0, 2.0], [-3.0, -4.0], [5.0, 6.0], [7.0, 8.0]])  # y is periodic
    np.testing.assert_array_equal(a, 10 * v)


def test_a_particle_shot_at_a_wall_is_reflected():
    """A nearly pressureless gas (c = 1e-3, no dissipation): one particle runs ballistically into the
    right wall at v = 2 and comes back on the mirrored path x = 2 x_wall - (x0 + v t)."""
    box = Box((0.0, 0.0), (1.0, 0.5), (WALL, PERIODIC))
    s = uniform_state(box, (8, 4), 1.0, 1.2)
    a = int(np.flatnonzero((s.x[:, 0] > 0.9) & (s.x[:, 1] < 0.1))[0])  # at x = 0.9375, dx/2 from the wall
    x0 = s.x[a].copy()
    s.v[a, 0] = 2.0
    eng = Engine(s, box, Physics(stress="central", magnetic=False, eos=Isothermal(1e-3)))
    dt = 0.005
    for _ in range(10):  # the wall is reached at t = 0.03125; stop at t = 0.05
        eng.step(dt)
        assert np.all((s.x[:, 0] >= 0.0) & (s.x[:, 0] <= 1.0))
    # pressure forces ~ c^2 / h ~ 1e-5 change the path by < 1e-7 over t = 0.05
    assert s.x[a, 0] == pytest.approx(2.0 - (x0[0] + 2.0 * s.t), abs=1e-6)
    assert s.v[a, 0] == pytest.approx(-2.0, abs=1e-4)
    assert s.x[a, 1] == pytest.approx(x0[1], abs=1e-6)


@pytest.mark.parametrize("flow", ["into-wall", "gravity"])
def test_no_particle_ever_leaves_a_walled_box(flow):
    """A Mach-2 flow slamming into the right wall (reflected shock), and gas falling onto the left
    wall under strong gravity (g_x = -20 tanh(x / 0.2)): every particle stays inside at every step."""
    box = Box((0.0, 0.0), (1.0, 0.125), (WALL, PERIODIC))
    s = uniform_state(box, (32, 4), 1.0, 1.2)
    s.x += 0.1 / 32 * np.random.default_rng(3).standard_normal(s.x.shape)
    box.reflect(s.x, s.v)
    box.wrap(s.x)
    if flow == "into-wall":
        s.v[:, 0] = 2.0
        physics = Physics(stress="riemann", magnetic=False, eos=Isothermal())
    else:
        physics = Physics(stress="riemann", magnetic=False, eos=Isothermal(), gravity=TanhGravity(20.0, 0.2))
    eng = Engine(s, box, physics)
    closest = np.inf
    while s.t < 0.3:
        eng.step()
        assert np.all((s.x[:, 0] >= 0.0) & (s.x[:, 0] <= 1.0)), f"a particle left the box at step {s.step}"
        closest = min(closest, s.x[:, 0].min(), 1.0 - s.x[:, 0].max())
    assert np.all(np.isfinite(s.v)) and closest < 0.5 / 32  # the flow did reach a wall


@pytest.mark.parametrize("stress", ["central", "artificial", "riemann"])
def test_walls_conserve_tangential_momentum_with_an_oblique_field(stress):
    """The mirror ghosts are the MHD state's mirror image (tangential B and psi reversed, B a pseudovector),
    so every wall pair (a, b') has its mirror (b, a') with the opposite tangential force: at xi = 0 the
    y-momentum is conserved to round-off. With B copied unchanged ([NDS]) the walls push the gas along
    themselves in proportion to B_x B_y: 1e-2 of sum m|v_y| after these 10 steps (physics §9)."""
    from spmrepro.sim.effects import Adiabatic, Cleaning

    box = Box((0.0, 0.0), (1.0, 1.0), (WALL, PERIODIC))
    rng = np.random.default_rng(4)
    s = uniform_state(box, (16, 16), 1.0, 1.2, B_hl=(1.0, 0.5), u0=1.5)
    s.x = np.clip(s.x + 0.1 / 16 * rng.standard_normal(s.x.shape), 0.01, 0.99)
    s.v += 0.1 * rng.standard_normal(s.v.shape)
    s.b += 0.1 * rng.standard_normal(s.b.shape)
    s.psi += 0.1 * rng.standard_normal(s.n)
    eng = Engine(s, box, Physics(stress=stress, xi=0.0, eos=Adiabatic(1.4), cleaning=Cleaning()))
    p0, scale = (s.m * s.v[:, 1]).sum(), (s.m * np.abs(s.v[:, 1])).sum()
    for _ in range(10):
        eng.step()
    # round-off: ~1e-16 per pair term, a few hundred terms per particle and step, partly cancelling
    assert abs((s.m * s.v[:, 1]).sum() - p0) < 1e-13 * scale
