"""The physics a scene can name, each a small object the engine composes.

Equation of state (physics §2): `Isothermal` (P = c^2 rho) or `Adiabatic` (P = (gamma-1) rho u, with the
energy equation). Optional terms: `Cleaning` (Dedner hyperbolic/parabolic cleaning, physics §7),
`TanhGravity` (g_x = -g0 tanh(x / scale), physics §11.3) and `Drag` (v <- (1 - f) v after each step,
physics §8). A term that is not named is None and is never called.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from numba import prange

from ..errors import InputError


@dataclass(frozen=True)
class Isothermal:
    """P = c^2 rho; no energy equation."""

    sound_speed: float = 1.0
    adiabatic = False

    def __post_init__(self):
        if not self.sound_speed > 0:
            raise InputError(f"physics.eos.sound_speed: must be positive, got {self.sound_speed!r}")

    @property
    def gamma(self) -> float:
        """Index in c_s^2 = gamma P / rho (1 for isothermal gas)."""
        return 1.0

    def pressure(self, rho, u):
        return self.sound_speed ** 2 * rho

    def sound_speed2(self, rho, P):
        return np.full_like(rho, self.sound_speed ** 2)


@dataclass(frozen=True)
class Adiabatic:
    """P = (gamma - 1) rho u; du/dt from the pair loop (physics §5.3, §6.8)."""

    gamma: float = 5.0 / 3.0
    adiabatic = True

    def __post_init__(self):
        if not self.gamma > 1:
            raise InputError(f"physics.eos.gamma: must exceed 1, got {self.gamma!r}")

    def pressure(self, rho, u):
        return (self.gamma - 1.0) * rho * u

    def sound_speed2(self, rho, P):
        return self.gamma * P / rho


@dataclass(frozen=True)
class Cleaning:
    """Dedner cleaning: d psi/dt = -c_h^2 div B - psi / tau - psi div v / 2, tau = h / (sigma c_h) (physics §7).

    c_h is the global maximum fast speed each step and sigma = 0.3 (our choices, physics §7).
    """

    sigma: float = 0.3

    def __post_init__(self):
        if not self.sigma >= 0:
            raise InputError(f"physics.cleaning.sigma: must be non-negative, got {self.sigma!r}")

    def dpsi_dt(self, psi, c_h, h, div_B, div_v):
        return _dpsi_dt(psi, c_h, self.sigma, h, div_B, div_v)


@numba.njit(parallel=True, cache=True, error_model="numpy")
def _dpsi_dt(psi, c_h, sigma, h, div_B, div_v):
    """-c_h^2 div B - psi sigma c_h / h - psi div v / 2, in numpy's order of operations (one pass)."""
    out = np.empty_like(psi)
    wave = -c_h * c_h
    for i in prange(psi.size):
        out[i] = wave * div_B[i] - psi[i] * sigma * c_h / h[i] - 0.5 * psi[i] * div_v[i]
    return out


@dataclass(frozen=True)
class TanhGravity:
    """External gravity g_x = -g0 tanh(x / scale) ([I15] Sec. 5.3: g0 = 2, scale = 1)."""

    g0: float = 2.0
    scale: float = 1.0

    def acceleration(self, x, t):
        g = np.zeros_like(x)
        g[:, 0] = -self.g0 * np.tanh(x[:, 0] / self.scale)
        return g


@dataclass(frozen=True)
class Drag:
    """v <- (1 - fraction) v after each full step (how we apply [I15]'s -0.005 v / dt; physics §8)."""

    fraction: float = 0.005

    def __post_init__(self):
        if not 0 <= self.fraction < 1:
            raise InputError(f"physics.drag: must be in [0, 1), got {self.fraction!r}")

    def apply(self, v):
        v *= 1.0 - self.fraction
