"""The bridge between the two halves: lattice waves in the engine travel at the solver's speed.

The engine's side of the linear cross-check, physics §11.0.
"""
import numpy as np
import pytest

from spmrepro.linear import dispersion
from spmrepro.sim.linear_waves import phase_speed, standing_wave

BETA = 0.1


def predicted_slow_speed(k_over_pi, xi):
    res = dispersion(kernel="truncated-gaussian", h_over_dx=1.2, beta=BETA, xi=xi, kx=np.array([k_over_pi]),
                     ky=np.array([0.0]), formulation="standard", norm="sph")
    assert res.slow.compressible[0] and res.slow.stable[0]  # below the mode crossing the slow branch is compressive
    return float(res.slow.phase_velocity[0])


@pytest.mark.parametrize("xi", [1.0, 0.5])
@pytest.mark.parametrize("k_over_pi", [0.2, 0.4])
def test_slow_wave_travels_at_the_predicted_phase_speed(k_over_pi, xi):
    measured = phase_speed(standing_wave(k_over_pi, xi, beta=BETA))
    predicted = predicted_slow_speed(k_over_pi, xi)
    # within 2 % (this test's four cases agree to 0.01-0.3 %, limited by the zero-crossing fit over ~2 periods)
    assert measured == pytest.approx(predicted, rel=0.02)
    if xi == 1.0:
        assert measured > 1.5  # far above the sound speed c = 1: the paper's point


def test_shortest_wave_grows_below_xi_min_and_not_above():
    """At beta = 0.1, xi_min = (1 - beta)/2 = 0.45 (eq 26): k = pi/dx grows for xi = 0.4 only."""
    amplitude = 1e-4
    unstable = standing_wave(1.0, 0.4, beta=BETA, amplitude=amplitude, t_end=10.0, steps_per_period=100)
    stable = standing_wave(1.0, 0.5, beta=BETA, amplitude=amplitude, t_end=10.0, steps_per_period=100)
    # linear growth rate sqrt(1.13) = 1.06 at xi = 0.4: e^10.6 ~ 4e4 in t = 10 (saturating nonlinearly)
    assert np.abs(unstable.amplitude).max() > 100 * amplitude
    # xi = 0.5 oscillates with omega^2 = +1.13: the amplitude never exceeds its initial value (to 1%)
    assert np.abs(stable.amplitude).max() < 1.01 * amplitude
