"""Particle engine: lattice equilibrium, conservation, induction sign, guards.

Physics §4 (density, smoothing length), §5 (standard SPMHD), §8 (the leapfrog).
"""
import math

import numpy as np
import pytest

from spmrepro.errors import InputError
from spmrepro.kernels import get_kernel
from spmrepro.sim.effects import Adiabatic, Cleaning, Isothermal
from spmrepro.sim.engine import Engine, GuardError, Physics
from spmrepro.sim.state import WALL, Box, uniform_state
from spmrepro.sim.terms import STRESS_KINDS

BOX = Box((0.0, 0.0), (1.0, 1.0))


def disturbed_state(seed=1, n=16, eos_energy=1.5):
    """A lattice with random displacements (0.1 dx), velocities, fields and energies: a generic state."""
    rng = np.random.default_rng(seed)
    s = uniform_state(BOX, (n, n), 1.0, 1.2, B_hl=(1.0, 0.5), u0=eos_energy)
    dx = 1.0 / n
    s.x += 0.1 * dx * rng.standard_normal(s.x.shape)
    s.v += 0.1 * rng.standard_normal(s.v.shape)
    s.b += 0.1 * rng.standard_normal(s.b.shape)
    s.u *= 1.0 + 0.1 * rng.random(s.n)
    return s


@pytest.mark.parametrize("stress", STRESS_KINDS)
@pytest.mark.parametrize("xi", [0.0, 0.5, 1.0])
def test_uniform_lattice_reproduces_rho0_and_stays_at_rest(stress, xi):
    s = uniform_state(BOX, (16, 16), 1.0, 1.2, B_hl=(3.0, 1.0), u0=1.5)
    eng = Engine(s, BOX, Physics(stress=stress, xi=xi, eos=Adiabatic(1.4), cleaning=Cleaning()))
    # truncated Gaussian, h = 1.2 dx: summation density 1 - O(tail e^-9.61 = 6.7e-5) (physics §4)
    assert np.abs(s.rho - 1.0).max() < 1e-4
    assert np.abs(s.omega - 1.0).max() < 1e-3
    assert np.ptp(s.rho) < 1e-13  # every lattice particle identical to round-off
    for _ in range(10):
        eng.step()
    # forces vanish by lattice symmetry; round-off only
    assert np.abs(s.v).max() < 1e-12
    assert np.abs(s.B - s.B[0]).max() < 1e-12
    assert np.abs(s.u - 1.5).max() < 1e-12


def test_density_newton_raphson_on_disturbed_lattice():
    s = disturbed_state()
    s.h *= 1.3  # a poor first guess
    eng = Engine(s, BOX, Physics(stress="central"))
    # h = h_fact (m/rho)^(1/2) to the Newton tolerance 1e-4 (physics §4)
    assert np.abs(s.h / (1.2 * np.sqrt(s.m / s.rho)) - 1.0).max() < 2e-4
    eng.step()
    # from the predicted h of the previous step Newton converges in a few iterations (physics §4)
    assert eng.rates.density_iterations <= 5


@pytest.mark.parametrize("stress", STRESS_KINDS)
def test_momentum_conserved_to_round_off_for_xi_zero(stress):
    s = disturbed_state()
    eng = Engine(s, BOX, Physics(stress=stress, xi=0.0, eos=Adiabatic(1.4), cleaning=Cleaning()))
    mass0 = s.m.sum()
    p0 = (s.m[:, None] * s.v).sum(axis=0)
    scale = (s.m * np.abs(s.v).sum(axis=1)).sum()
    for _ in range(20):
        eng.step()
    p1 = (s.m[:, None] * s.v).sum(axis=0)
    # round-off: per-pair forces differ between the a-b and b-a evaluations by ~1e-16 relative
    assert np.abs(p1 - p0).max() < 1e-13 * scale
    assert s.m.sum() == mass0


def test_xi_term_breaks_momentum_conservation_measurably():
    """Diagnostic, not a requirement: with xi = 1 the Borve term is not a pair force."""
    s = disturbed_state()
    eng = Engine(s, BOX, Physics(stress="central", xi=1.0))
    p0 = (s.m[:, None] * s.v).sum(axis=0)
    for _ in range(5):
        eng.step()
    p1 = (s.m[:, None] * s.v).sum(axis=0)
    assert np.abs(p1 - p0).max() > 1e-10


def energy_drift(stress, dt, t_end):
    rng = np.random.default_rng(3)
    s = uniform_state(BOX, (16, 16), 1.0, 1.2, B_hl=(1.0, 0.3), u0=1.5)
    s.v[:, 0] = 0.2 * np.sin(2 * np.pi * s.x[:, 1]) + 0.02 * rng.standard_normal(s.n)
    s.v[:, 1] = 0.2 * np.cos(2 * np.pi * s.x[:, 0])
    # The quintic: the truncated Gaussian jumps by e^-9.61 at r = 3.1h, and every crossing of that edge
    # changes the energy by a dt-independent amount (about 3e-6 of E here), hiding the dt^2 law.
    # A tight Newton tolerance removes the O(tol) energy error of an unconverged grad-h solve.
    physics = Physics(stress=stress, xi=0.0, eos=Adiabatic(1.4), kernel=get_kernel("quintic"),
                      density_tolerance=1e-8)
    eng = Engine(s, BOX, physics)
    e0 = eng.diagnostics()["e_total"]
    for _ in range(int(round(t_end / dt))):
        eng.step(dt)
    return abs(eng.diagnostics()["e_total"] - e0) / e0


@pytest.mark.parametrize("stress", STRESS_KINDS)
def test_adiabatic_energy_drift_is_second_order_in_dt(stress):
    t_end = 0.04
    d1 = energy_drift(stress, 0.002, t_end)
    d2 = energy_drift(stress, 0.001, t_end)
    # leapfrog: error ~ dt^2, so halving dt divides the drift by ~4; allow 3 to 5.5
    assert 3.0 < d1 / d2 < 5.5, (d1, d2)
    assert d1 < 1e-7  # and the drift itself is small (measured 5.5e-9 to 2.9e-8)


def test_induction_sign_linear_shear():
    """v_x = k y acting on B = B_y y-hat grows B_x as k B_y t (the induction equation's sign, physics §5.2)."""
    box = Box((0.0, -0.5), (1.0, 0.5))
    k, by, t_end = 1.0, 1.0, 0.01
    s = uniform_state(box, (32, 32), 1.0, 1.2, B_hl=(0.0, by))
    s.v[:, 0] = k * s.x[:, 1]  # kinks at y = +-0.5 (periodic seam), far from the particles checked
    eng = Engine(s, box, Physics(stress="central", xi=0.0, eos=Isothermal(1.0)))
    while s.t < t_end - 1e-12:
        eng.step(min(eng.dt, t_end - s.t))
    inner = np.abs(s.x[:, 1]) < 0.25
    expected = k * by * t_end
    # kernel sums reproduce a linear field on a lattice to the truncated-Gaussian tail (measured
    # ratio 0.99997); the Lorentz force changes v only at O(t^2)
    assert s.B[inner, 0] == pytest.approx(np.full(inner.sum(), expected), rel=1e-4)


def test_walls_keep_a_uniform_state_at_rest():
    box = Box((0.0, 0.0), (1.0, 0.5), (WALL, 0))
    s = uniform_state(box, (16, 8), 1.0, 1.2, B_hl=(2.0, 0.0))
    eng = Engine(s, box, Physics(stress="riemann", xi=0.5))
    for _ in range(5):
        eng.step()
    # mirror ghosts complete every wall particle's neighbourhood exactly on a lattice
    assert np.abs(s.v).max() < 1e-12
    assert np.abs(s.rho - s.rho[0]).max() < 1e-12


def test_guard_names_step_time_and_particle():
    s = uniform_state(BOX, (8, 8), 1.0, 1.2, u0=1.0)
    eng = Engine(s, BOX, Physics(stress="central", eos=Adiabatic(1.4)))
    s.u[17] = -1.0
    # the step's sound speed of u < 0 is NaN before the guard sees u: numpy's warning is expected
    with pytest.raises(GuardError, match=r"step 1, t = .*: particle 17: internal energy is not positive"), \
            np.errstate(invalid="ignore"):
        eng.step()


def test_guard_checks_the_initial_state():
    """A state that is bad from the start is named at step 0, before a time step is taken from it."""
    s = uniform_state(BOX, (8, 8), 1.0, 1.2)
    s.v[9, 0] = math.nan
    with pytest.raises(GuardError, match=r"step 0, t = 0: particle 9: v is not finite"):
        Engine(s, BOX, Physics(stress="central"))


def test_guard_catches_nan():
    s = uniform_state(BOX, (8, 8), 1.0, 1.2)
    eng = Engine(s, BOX, Physics(stress="central"))
    eng.rates.db[5, 1] = math.nan
    with pytest.raises(GuardError, match=r"particle 5: B/rho is not finite"):
        eng.step()


@pytest.mark.parametrize("field, value, problem", [
    ("rho", 0.0, "density is not positive"), ("h", -1.0, "smoothing length is not positive"),
    ("u", 0.0, "internal energy is not positive"), ("b", math.inf, "B/rho is not finite"),
    ("psi", math.nan, "psi is not finite"), ("x", math.nan, "x is not finite"), ("v", -math.inf, "v is not finite")])
def test_guards_fast_pass_agrees_with_the_ordered_scan(field, value, problem):
    from spmrepro.sim.guards import all_sound, first_bad

    s = disturbed_state(n=8)
    assert all_sound(s, True) and first_bad(s, True) is None
    getattr(s, field).reshape(s.n, -1)[37, -1] = value
    assert not all_sound(s, True)
    i, guard = first_bad(s, True)
    assert (i, guard.field, guard.problem) == (37, field, problem)


def test_guards_check_u_only_when_it_is_evolved():
    from spmrepro.sim.guards import all_sound, first_bad

    s = disturbed_state(n=8)
    s.u[:] = 0.0
    assert all_sound(s, False) and first_bad(s, False) is None
    assert not all_sound(s, True) and first_bad(s, True)[1].field == "u"


def test_periodic_wrap_is_numpys_floored_remainder():
    from spmrepro.sim.leapfrog import wrap_axis

    rng = np.random.default_rng(3)
    x = rng.uniform(-0.5, 0.5, (4000, 2))
    x[::7, 0] += rng.uniform(-3.0, 3.0, x[::7].shape[0])  # outside the box, on either side, by several lengths
    x[:6, 0] = [-0.5, 0.5, np.nextafter(0.5, 0.0), np.nextafter(-0.5, -1.0), -0.0, 1.5]
    want = -0.5 + np.mod(x[:, 0] + 0.5, 1.0)
    wrap_axis(x, 0, -0.5, 1.0)
    assert np.array_equal(x[:, 0].view(np.uint64), want.view(np.uint64))


@pytest.mark.parametrize("skin", [1.0, 0.9])
def test_search_skin_must_exceed_one(skin):
    """With hs = h the density solve's request for a wider search (Engine._density) could never be met."""
    with pytest.raises(InputError, match=rf"^search_skin: must exceed 1, got {skin}$"):
        Physics(search_skin=skin)


def kd_tree_separation(state, box, h_fact):
    """The nearest-neighbour distance over h / h_fact by a k-d tree over the real particles (minimum image
    across periodic axes, none across walls): an independent measure of what the clumping check asks."""
    from scipy.spatial import cKDTree

    periodic = np.array([kind == 0 for kind in box.boundary])
    length = np.asarray(box.length, dtype=float)
    x = state.x - np.asarray(box.lo, dtype=float)
    x = np.where(periodic, np.mod(x, length), x + length)   # a wall axis sits inside a box 4x as wide
    distance, _ = cKDTree(x, boxsize=np.where(periodic, length, 4.0 * length)).query(x, k=2)
    return distance[:, 1] / (state.h / h_fact)


@pytest.mark.parametrize("box, shape", [(BOX, (16, 16)), (Box((0.0, 0.0), (1.0, 0.5), (WALL, 0)), (16, 8)),
                                        (Box((0.0, 0.0), (1.0, 1.0), (WALL, WALL)), (12, 12)),
                                        (Box((0.0, 0.0), (1.0, 0.03), (0, 0)), (20, 1))])
def test_near_pair_separation_from_the_rows_is_the_nearest_neighbour(box, shape):
    """Engine.near_pair_separation (the clumping check's measure, from the last evaluation's rows) equals
    the k-d tree's nearest neighbour, with one pair pushed to 0.02 mean spacings: with walls, where a
    particle 0.01 dx from the wall has its own mirror image 0.02 dx away (not a neighbour), and on a strip
    one particle wide, where a particle's own periodic image (0.03 away, nearer than the next particle's
    0.05) is in its row and does not count. Tolerance: the periodic images' positions are x +- L, rounded,
    so a distance may differ by a few ulp of the box length."""
    rng = np.random.default_rng(7)
    s = uniform_state(box, shape, 1.0, 1.2)
    dx = box.length[0] / shape[0]
    s.x += 0.1 * min(dx, box.length[1] / shape[1]) * rng.standard_normal(s.x.shape)
    s.x[1] = s.x[0] + (0.02 * dx, 0.0)
    if box.boundary[0] == WALL:
        s.x[5, 0] = box.lo[0] + 0.01 * dx
    eng = Engine(s, box, Physics(stress="central", h_fact=1.2))
    q = eng.near_pair_separation()
    reference = kd_tree_separation(eng.state, box, 1.2)
    tolerance = 8 * np.finfo(float).eps * max(box.length) / (s.h / 1.2)
    assert np.all(np.abs(q - reference) <= tolerance)
    assert np.argmin(q) in (0, 1) and q.min() < 0.1
