"""The Sod shock tube (Sod 1978) for the particle engine, and its exact solution (Toro 2009, ch. 4).

Left state rho = 1, P = 1, right state rho = 1/8, P = 1/10, at rest, gamma = 1.4, interface at x = 0 (or `interface`). The
particles sit on one square lattice of spacing dx = 1/columns across [-1/2, 1/2] x [0, rows dx] (walls
along x, periodic along y); the density jump is in the masses (m_R = m_L / 8), so the lattice needs no
seam. The measure is the L1 density error against the exact solution over |x| < 0.4 (away from the
walls), E = mean over particles of |rho_a - rho_exact(x_a, t)|, which converges like dx^(1/2..1) for a
scheme that captures the shock and the contact.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..sim.effects import Adiabatic
from ..sim.engine import Engine, Physics
from ..sim.state import PERIODIC, WALL, Box, State, lattice_positions

GAMMA = 1.4
LEFT = (1.0, 0.0, 1.0)      # (rho, v, P)
RIGHT = (0.125, 0.0, 0.1)
MEASURED = 0.4               # |x| < MEASURED enters the L1 error


@dataclass(frozen=True)
class ShockTube:
    """The tube's resolution and physics (the `artificial` stress unless `physics` says otherwise)."""

    columns: int = 200
    rows: int = 8
    t_end: float = 0.2
    interface: float = 0.0  # where the states meet; shifting it within a lattice cell samples the lattice's phase

    def setup(self, physics: Physics) -> Engine:
        """An engine on the initial state (the density from the masses, solved by the engine's first evaluation)."""
        dx = 1.0 / self.columns
        box = Box((-0.5, 0.0), (0.5, self.rows * dx), (WALL, PERIODIC))
        x = lattice_positions(box, (self.columns, self.rows))
        n = x.shape[0]
        left = x[:, 0] < self.interface
        rho = np.where(left, LEFT[0], RIGHT[0])
        P = np.where(left, LEFT[2], RIGHT[2])
        state = State(x=x, v=np.zeros((n, 2)), m=rho * dx * dx, h=np.full(n, physics.h_fact * dx),
                      b=np.zeros((n, 2)), u=P / ((GAMMA - 1.0) * rho), psi=np.zeros(n), rho=rho.copy(),
                      omega=np.ones(n))
        if physics.viscosity_switch is not None:
            state.alpha = physics.viscosity_switch.initial(n)
        return Engine(state, box, physics)

    def run(self, physics: Physics) -> Engine:
        engine = self.setup(physics)
        s = engine.state
        while s.t < self.t_end * (1.0 - 1e-12):
            engine.step(min(engine.dt, self.t_end - s.t))
        return engine


def hydro_physics(**changes) -> Physics:
    """The tube's physics: adiabatic gamma = 1.4 hydrodynamics, variable h; `changes` on top."""
    return Physics(**{"eos": Adiabatic(GAMMA), "magnetic": False, "xi": 0.0, "stress": "artificial",
                      "second_order": False, **changes})


def density_error(engine: Engine, interface: float = 0.0) -> float:
    """E of the module docstring at the engine's time."""
    s = engine.state
    inside = np.abs(s.x[:, 0]) < MEASURED
    exact = exact_solution(s.x[inside, 0] - interface, s.t)[0]
    return float(np.mean(np.abs(s.rho[inside] - exact)))


def phase_runs(physics: Physics, columns: int = 200, phases=(0.0, 0.25, 0.5, 0.75)) -> list[tuple[float, Engine]]:
    """(E, the engine at t_end) at each interface offset (in lattice spacings) within a cell: where the interface
    falls relative to the lattice moves E by about a third, so a comparison between schemes averages over these."""
    runs = []
    for phase in phases:
        tube = ShockTube(columns=columns, interface=phase / columns)
        engine = tube.run(physics)
        runs.append((density_error(engine, tube.interface), engine))
    return runs


def _pressure_function(p, rho, P, c):
    """Toro's f_K(p*) and the star-region's velocity jump across wave K."""
    if p > P:
        A, B = 2.0 / ((GAMMA + 1.0) * rho), (GAMMA - 1.0) / (GAMMA + 1.0) * P
        return (p - P) * math.sqrt(A / (p + B))
    return 2.0 * c / (GAMMA - 1.0) * ((p / P) ** ((GAMMA - 1.0) / (2.0 * GAMMA)) - 1.0)


def star_state(left=LEFT, right=RIGHT) -> tuple[float, float]:
    """(p*, v*) of the Riemann problem (Toro eq 4.5, 4.9), p* by bracketing root search."""
    (rl, vl, pl), (rr, vr, pr) = left, right
    cl, cr = math.sqrt(GAMMA * pl / rl), math.sqrt(GAMMA * pr / rr)

    def f(p):
        return _pressure_function(p, rl, pl, cl) + _pressure_function(p, rr, pr, cr) + vr - vl

    p = brentq(f, 1e-12, 10.0 * max(pl, pr), xtol=1e-14, rtol=1e-14)
    v = 0.5 * (vl + vr) + 0.5 * (_pressure_function(p, rr, pr, cr) - _pressure_function(p, rl, pl, cl))
    return p, v


def exact_solution(x, t: float, left=LEFT, right=RIGHT):
    """(rho, v, P) at positions x and time t > 0 for a left rarefaction and a right shock (Sod's case)."""
    (rl, vl, pl), (rr, vr, pr) = left, right
    p, v = star_state(left, right)
    cl = math.sqrt(GAMMA * pl / rl)
    g = GAMMA
    rho_star_l = rl * (p / pl) ** (1.0 / g)
    c_star_l = cl * (p / pl) ** ((g - 1.0) / (2.0 * g))
    shock = vr + math.sqrt(GAMMA * pr / rr) * math.sqrt((g + 1.0) / (2.0 * g) * p / pr + (g - 1.0) / (2.0 * g))
    rho_star_r = rr * (p / pr + (g - 1.0) / (g + 1.0)) / ((g - 1.0) / (g + 1.0) * p / pr + 1.0)
    s = np.asarray(x, dtype=float) / t
    head, tail = vl - cl, v - c_star_l
    fan_v = 2.0 / (g + 1.0) * (cl + (g - 1.0) / 2.0 * vl + s)
    fan_c = 2.0 / (g + 1.0) * (cl + (g - 1.0) / 2.0 * (vl - s))
    fan_rho = rl * (np.maximum(fan_c, 0.0) / cl) ** (2.0 / (g - 1.0))
    fan_p = pl * (np.maximum(fan_c, 0.0) / cl) ** (2.0 * g / (g - 1.0))
    rho = np.select([s < head, s < tail, s < v, s < shock], [rl, fan_rho, rho_star_l, rho_star_r], rr)
    vel = np.select([s < head, s < tail, s < shock], [vl, fan_v, v], vr)
    P = np.select([s < head, s < tail, s < shock], [pl, fan_p, p], pr)
    return rho, vel, P
