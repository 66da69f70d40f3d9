"""Small-amplitude waves on a lattice, measured with the engine: the bridge to the linear analysis (physics §11.0).

Set-up as in the linear analysis ([I15] Sec. 3): square lattice with Delta x = 1, rho0 = 1, c = 1
(isothermal), B0 along x with beta = 8 pi P0 / B0^2 (HL: B0 = sqrt(2 / beta)), constant h, and
m0 = rho0 / sum_b W(x_b) so the summation density is exactly rho0 (the solver's norm="sph").
A standing wave dv_x = A sin(k x) with k along B0 evolves as A sin(k x) cos(omega t); the zero
crossings of its Fourier amplitude give omega, and omega/k is the phase speed. A thin periodic
strip (one wavelength by a couple of rows) is exact for k_y = 0 because the ghost images rebuild the
infinite lattice.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kernels import get_kernel
from .effects import Isothermal
from .engine import Engine, Physics
from .state import Box, uniform_state


@dataclass
class WaveHistory:
    t: np.ndarray
    amplitude: np.ndarray
    k: float


def standing_wave(k_over_pi: float, xi: float, beta: float = 0.1, h_over_dx: float = 1.2,
                  kernel: str = "truncated-gaussian", amplitude: float = 1e-4, periods: float = 2.0,
                  t_end: float | None = None, rows: int = 2, steps_per_period: int = 200,
                  stress: str = "central") -> WaveHistory:
    """Run the standing slow wave (k along B0, k in units of pi/Delta x) and record its amplitude.

    The wavelength 2/k_over_pi must be a whole number of lattice spacings. Without t_end the run
    lasts `periods` periods of the sound wave (omega = c k), a lower bound on the slow-wave period
    for the xi >= 1/2 cases of interest (their phase speeds are ~c or faster).
    """
    cells = 2.0 / k_over_pi
    nx = int(round(cells))
    if abs(nx - cells) > 1e-9:
        raise ValueError(f"k_over_pi = {k_over_pi}: wavelength must be a whole number of spacings")
    k = math.pi * k_over_pi
    box = Box((0.0, 0.0), (float(nx), float(rows)))
    b0 = math.sqrt(2.0 / beta)
    state = uniform_state(box, (nx, rows), 1.0, h_over_dx, B_hl=(b0, 0.0))
    physics = Physics(kernel=get_kernel(kernel), eos=Isothermal(1.0), stress=stress, xi=xi,
                      variable_h=False, h_fact=h_over_dx, cleaning=None)
    probe = Engine(state.copy(), box, physics)
    state.m /= probe.state.rho  # m0 = rho0 / sum_b W(x_b): the linear analysis' normalisation
    x0 = state.x[:, 0].copy()
    mode = np.sin(k * x0)
    state.v[:, 0] = amplitude * mode
    engine = Engine(state, box, physics)
    period = 2.0 * math.pi / k
    duration = t_end if t_end is not None else periods * period
    dt = min(engine.dt, period / steps_per_period)
    n_steps = int(math.ceil(duration / dt))
    t = np.empty(n_steps + 1)
    a = np.empty(n_steps + 1)
    norm = 1.0 / (mode * mode).sum()
    t[0], a[0] = 0.0, (state.v[:, 0] * mode).sum() * norm
    for i in range(1, n_steps + 1):
        engine.step(dt)
        t[i] = state.t
        a[i] = (state.v[:, 0] * mode).sum() * norm
    return WaveHistory(t, a, k)


def phase_speed(history: WaveHistory) -> float:
    """omega / k from the zero crossings of A cos(omega t), which sit at t_n = (n + 1/2) pi / omega."""
    a, t = history.amplitude, history.t
    idx = np.flatnonzero(np.sign(a[:-1]) * np.sign(a[1:]) < 0)
    if idx.size < 2:
        raise ValueError("fewer than two zero crossings: run longer")
    crossings = t[idx] - a[idx] * (t[idx + 1] - t[idx]) / (a[idx + 1] - a[idx])
    n = np.arange(idx.size)
    slope = np.polyfit(n, crossings, 1)[0]  # pi / omega per crossing
    return math.pi / slope / history.k
