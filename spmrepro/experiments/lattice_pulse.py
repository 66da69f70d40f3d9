"""The isolated wave of Fig 8 on a periodic strip of a square or hexagonal lattice, run by the engine and compared
with the lattice's linear pulse (spmrepro.linear.pulse).

The scene is the isolated wave's (config/scenes/isolated-wave.yaml: truncated Gaussian, constant h = 1.2 dx,
isothermal c = 1, central stress, beta = 0.1, a pulse of width 3h, t = 0.6) on `rows` rows of `columns` particles
spaced `row_spacing` along x, in a periodic box: the pulse is uniform in y, so two rows hold its modes exactly
(k_y = 0, the periodic images rebuild the infinite lattice). The masses are m0 = rho0 / sum_b W(x_b), so the
summation density is rho0 exactly, as in the linear analysis (norm "sph"): with the scene's m = rho0 dx^2 the
engine's background density is rho0 dx^2 sum_b W, its field B = rho b, and the run follows the prediction at
beta rho0 / rho_sum rather than beta, which at xi = 1 on the hexagonal lattice (rho_sum = 0.99983 rho0) moves the
pulse by 4.8e-4 of its amplitude. The engine steps at a fixed dt = t_end / round(t_end / dt).

    python -c "from spmrepro.experiments.lattice_pulse import *; \
               print(run_strip(strip_scene('hexagonal', 160, 2, 0.5, 1e-5), 3.5e-4).error)"

prints the largest |v_x(measured) - v_x(predicted)| over the columns, in units of the amplitude.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .isolated_wave import column_profile, linear_prediction, pulse_parameters
from .snapshot import Snapshot

T_END = 0.6


def strip_scene(lattice: str, columns: int, rows: int, xi: float, amplitude: float, row_spacing: float = 0.01,
                t_end: float = T_END, h_fact: float = 1.2) -> dict:
    """The isolated wave's scene on a periodic strip of `rows` x `columns` particles of `lattice`, centred on 0."""
    height = rows * row_spacing * (math.sqrt(3.0) / 2.0 if lattice == "hexagonal" else 1.0)
    return {"name": f"pulse-{lattice}", "kernel": "truncated-gaussian", "h_fact": h_fact, "variable_h": False,
            "box": {"lo": [-columns * row_spacing / 2, -height / 2], "hi": [columns * row_spacing / 2, height / 2]},
            "particles": {"lattice": [columns, rows], "lattice_kind": lattice},
            "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}, "stress": "central", "xi": xi},
            "initial": {"density": 1.0, "magnetic_field": {"beta": 0.1},
                        "pulse": {"amplitude": amplitude, "width_h": 3}},
            "run": {"t_end": t_end}}


@dataclass(frozen=True)
class PulseCheck:
    """Column centres x, the engine's column means of v_x and the linear prediction at time t, and the
    analysis' pulse parameters (`isolated_wave.pulse_parameters`)."""

    x: np.ndarray
    measured: np.ndarray
    predicted: np.ndarray
    t: float
    parameters: dict

    @property
    def error(self) -> float:
        """max |measured - predicted| over the columns, in units of the amplitude."""
        return float(np.abs(self.measured - self.predicted).max() / self.parameters["amplitude"])


def run_strip(cfg: dict, dt: float) -> PulseCheck:
    """Run the strip scene `cfg` to its t_end at the fixed step t_end / round(t_end / dt), with m0 = rho0 / sum W,
    and compare its column profile with the linear pulse of its lattice."""
    from ..sim.engine import Engine
    from ..sim.scene import build_scene

    scene = build_scene(cfg)
    state = scene.state
    state.m /= Engine(state.copy(), scene.box, scene.physics).state.rho
    engine = Engine(state, scene.box, scene.physics)
    steps = int(round(scene.run.t_end / dt))
    for _ in range(steps):
        engine.step(scene.run.t_end / steps)
    s = engine.state
    snap = Snapshot(x=s.x, v=s.v, B=s.B, rho=s.rho, P=s.rho, u=s.u, psi=s.psi, h=s.h, m=s.m,
                    div_B_error=np.zeros(s.n))
    snap.t, snap.steps, snap.scene, snap.path = s.t, steps, scene.resolved, scene.name
    p = pulse_parameters(snap)
    x, measured = column_profile(snap, p)
    predicted = linear_prediction(snap, p)[1]
    return PulseCheck(x=x, measured=measured, predicted=predicted, t=s.t, parameters=p)

