"""Pairwise Riemann solver and method of characteristics (physics §6.4, §6.5)."""
import math

import numpy as np
import pytest

from spmrepro.sim import riemann
from spmrepro.sim.riemann import alfven_star, star_velocity, total_pressure_star


def hydro_star(rho_l, v_l, p_l, rho_r, v_r, p_r, gamma):
    """The solver with B_perp = 0: C = sqrt(gamma P rho), Gamma = gamma; returns (P*, v*)."""
    args = (p_l, v_l, math.sqrt(gamma * p_l * rho_l), gamma, p_r, v_r, math.sqrt(gamma * p_r * rho_r), gamma)
    p = total_pressure_star(*args)
    return p, star_velocity(p, *args)


def test_sod_star_pressure():
    p, v = hydro_star(1.0, 0.0, 1.0, 0.125, 0.0, 0.1, 1.4)
    # textbook (Toro) Sod star state P* = 0.30313, u* = 0.92745; 5 iterations reach 1e-5 of it
    assert p == pytest.approx(0.30313, abs=1e-5)
    assert v == pytest.approx(0.92745, abs=1e-5)


def test_inutsuka_tube_star_pressure():
    p, _ = hydro_star(1.0, 0.0, 1.0, 0.5, 0.0, 0.2, 1.4)
    assert p == pytest.approx(0.5099, abs=1e-4)  # [I02] quotes 0.5099


def test_isothermal_mach4_collision():
    # isothermal (Gamma = 1), c = 1, rho = 1, v = +-3.75: exact two-shock P* = 16, v* = 0 (physics §11.2)
    args = (1.0, 3.75, 1.0, 1.0, 1.0, -3.75, 1.0, 1.0)
    p = total_pressure_star(*args)
    v = star_velocity(p, *args)
    assert p == pytest.approx(16.0, rel=1e-9)
    assert v == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("left,right", [
    ((1.0, 0.3, 1.0), (0.125, -0.2, 0.1)),
    ((0.5, -1.0, 2.0), (2.0, 0.7, 0.3)),
    ((1.0, 2.0, 1.0), (1.0, -2.0, 1.0)),
])
def test_left_right_symmetry(left, right):
    """Swapping L and R and reversing the axis (v -> -v) gives the same P* and -v*."""
    p1, v1 = hydro_star(*left, *right, 1.4)
    rl, vl, pl = left
    rr, vr, pr = right
    p2, v2 = hydro_star(rr, -vr, pr, rl, -vl, pl, 1.4)
    assert p2 == pytest.approx(p1, rel=1e-12)
    assert v2 == pytest.approx(-v1, rel=1e-12, abs=1e-14)


def test_uniform_state_is_fixed_point():
    args = (2.5, 0.1, 1.3, 1.4, 2.5, 0.1, 1.3, 1.4)
    p = total_pressure_star(*args)
    v = star_velocity(p, *args)
    assert p == pytest.approx(2.5, rel=1e-14)
    assert v == pytest.approx(0.1, rel=1e-14)


@pytest.mark.parametrize("sign_b", [1.0, -1.0])
def test_moc_returns_upwind_state_of_simple_alfven_wave(sign_b):
    """A wave moving in +e has v_perp = -s_B B_perp / sqrt(rho) (HL); the star state is the L state."""
    rho = 1.7
    b_l, b_r = 0.4, -0.9
    v_l = -sign_b * b_l / math.sqrt(rho)
    v_r = -sign_b * b_r / math.sqrt(rho)
    vs, bs = alfven_star(rho, v_l, b_l, rho, v_r, b_r, sign_b)
    assert bs == pytest.approx(b_l, rel=1e-14)
    assert vs == pytest.approx(v_l, rel=1e-14)


@pytest.mark.parametrize("gamma", [1.0, 1.4, 5.0 / 3.0])
@pytest.mark.parametrize("ratio", [0.6, 1.5])
def test_near_equal_states_match_the_exact_branches(gamma, ratio):
    """The Taylor form used for |P*/P - 1| < 1e-3 agrees with the pow/log branches of weak waves (here the
    jump, 1e-4, is below START_LIMIT: the second-order start is the answer)."""
    c = math.sqrt(gamma)
    # a weak jump solved with the series, against the same problem scaled up (series never used)
    weak = total_pressure_star(1.0, 0.0, c, gamma, 1.0 + 1e-4 * (ratio - 1), 0.0, c, gamma)
    assert weak == pytest.approx(1.0 + 0.5e-4 * (ratio - 1), rel=1e-8)  # P* = mean to O(jump^2)
    strong = total_pressure_star(1.0, 0.0, c, gamma, ratio, 0.0, c * math.sqrt(ratio), gamma)
    assert 1.0 < strong < ratio or ratio < strong < 1.0



def toro_two_rarefaction(rho_l, u_l, p_l, rho_r, u_r, p_r, gamma):
    """Toro's two-rarefaction P* (Toro 2009, eq 4.46), exact where both waves are rarefactions."""
    z = (gamma - 1.0) / (2.0 * gamma)
    a_l, a_r = math.sqrt(gamma * p_l / rho_l), math.sqrt(gamma * p_r / rho_r)
    return ((a_l + a_r - 0.5 * (gamma - 1.0) * (u_r - u_l)) / (a_l / p_l ** z + a_r / p_r ** z)) ** (1.0 / z)


def test_toro_123_problem_star_pressure():
    p, v = hydro_star(1.0, -2.0, 0.4, 1.0, 2.0, 0.4, 1.4)
    assert p == pytest.approx(0.00189, abs=1e-5)  # Toro's Test 2 quotes P* = 0.00189, u* = 0
    assert v == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("speed", [1.0, 2.0, 3.0, 4.0])
@pytest.mark.parametrize("gamma", [1.4, 5.0 / 3.0])
def test_strong_rarefactions_converge(speed, gamma):
    """Receding states whose acoustic P* is negative: the iteration starts from the two-rarefaction P*, and
    meets its stopping rule (1e-6 of P*) against Toro's exact formula down to P* ~ 1e-4 P."""
    p, _ = hydro_star(1.0, -speed, 1.0, 0.5, speed, 0.6, gamma)
    assert p == pytest.approx(toro_two_rarefaction(1.0, -speed, 1.0, 0.5, speed, 0.6, gamma),
                              rel=riemann.RELATIVE_TOLERANCE)


@pytest.mark.parametrize("speed", [1.0, 3.0, 6.0])
def test_isothermal_rarefactions_are_exact(speed):
    """Isothermal (Gamma = 1, c = 1): v*_L = v_L - ln(P*/P_L), so receding flows at +-speed give
    P* = P exp(-speed)."""
    p = total_pressure_star(1.0, -speed, 1.0, 1.0, 1.0, speed, 1.0, 1.0)
    assert p == pytest.approx(math.exp(-speed), rel=1e-12)


def _start_errors(jump, gamma_l, gamma_r):
    """|P*_start - P*| / P* of the second-order start, and whether it asks to be iterated, for 300 random
    compressive problems whose pressures and acoustic P* lie within `jump` (relative) of each other (the
    same problems for every jump, scaled), P* iterated to convergence from the start."""
    rng = np.random.default_rng(1)
    errors, iterated = [], []
    for u_r, u_star, cl, cr in zip(*(rng.uniform(lo, hi, 300) for lo, hi in ((-1, 1), (-1, 1), (0.5, 2), (0.5, 2)))):
        pl, pr, p0 = 1.0, 1.0 + jump * u_r, 1.0 + jump * u_star
        dv = (p0 - pl) / cl + (p0 - pr) / cr  # v_L - v_R of that acoustic balance
        args = (pl, 0.5 * dv, cl, gamma_l, pr, -0.5 * dv, cr, gamma_r)
        p, iterate = riemann.pressure_start(*args)
        exact = p
        for _ in range(50):
            exact, _ = riemann.pressure_update(exact, *args)
        errors.append(abs(p - exact) / exact)
        iterated.append(iterate)
    return np.array(errors), np.array(iterated)


@pytest.mark.parametrize("gammas", [(1.4, 1.4), (1.0, 1.0), (1.2, 1.9)])
def test_second_order_start_is_within_the_iteration_tolerance_below_its_limit(gammas):
    """Where the start is taken as the answer (jumps below START_LIMIT) it is as close to the converged P* as
    the iteration's own stopping rule (RELATIVE_TOLERANCE), and its error falls as the jump cubed."""
    errors, iterated = _start_errors(riemann.START_LIMIT, *gammas)
    assert (~iterated).sum() > 100
    assert errors[~iterated].max() < riemann.RELATIVE_TOLERANCE
    half, _ = _start_errors(0.5 * riemann.START_LIMIT, *gammas)
    ratio = np.median(errors / half)
    assert 8.0 / 1.1 < ratio < 8.0 * 1.1  # third order: halving the jump divides the error by 8
