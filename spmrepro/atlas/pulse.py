"""The fixed-width pulse: a velocity pulse of physical width w (not tied to h, unlike Fig 8's
width_h = 3) on a lattice, so its error converges as the lattice is refined.

Scene: the isolated-wave scene (config/scenes/isolated-wave.yaml, paper §5.1) on the periodic strip
[-L, L] x [-R dx/2, R dx/2] with N columns (dx = 2L/N) and R rows; dv_x = A exp(-(x/w)^2), B0 along x
at the run's beta, so the pulse is the slow (sound) mode along B0 at theta = 0. Its linear exact
solution is the d'Alembert split (spmrepro/experiments/isolated_wave.py):
    dv_x(x, t) = (A/2) [f(x - c t) + f(x + c t)].
Measure: the relative L1 error of the right-moving half at t_end,
    E = (1/N_right) sum_{columns with x > 0} |dv_x - exact| / (A/2),
i.e. (1/L) int_0^L |error| dx / (A/2) on the column mean profile, which converges like dx^p for a
scheme of order p. The order p is the least-squares slope of log E against log dx (`convergence_order`).
A run that blows up (an unstable configuration: omega^2 < 0, eq 26) shrinks its time step without end, so
every run is capped at `step_cap` times the steps a stable run takes, t_end c_f / (C h) with the Courant
number C = 0.3 and the fast speed along B0, c_f = sqrt(c^2 + v_A^2), v_A^2 = 2 c^2 / beta; a capped run
(summary.json: end = max_steps) is recorded as unstable, never as an error number.

The density-tolerance axis (`tolerance_axis_runs`, config accuracy_cost.density_tolerance): one configuration at one
resolution with variable h (variable_h: true, the h of eq 6 solved per particle) at each h-iteration tolerance
physics.density_tolerance, the |dh|/h at which a particle's iteration stops.
"""
from __future__ import annotations

import itertools
import json
import math

import numpy as np

from ..experiments.isolated_wave import run_measures
from .treatment import overrides

CHOICES = ("kernel", "h_over_dx", "xi", "stress", "beta")
COURANT = 0.3      # the scenes' run.courant default (spmrepro/sim/scene.py)


def run_id(run: dict) -> str:
    tolerance = f"_variable-h_tol{run['density_tolerance']:g}" if "density_tolerance" in run else ""
    return (f"{run['kernel']}_h{run['h_over_dx']:g}_xi{run['xi']:g}_{run['stress']}_beta{run['beta']:g}"
            f"_n{run['columns']}{tolerance}")


def pulse_runs(spec: dict) -> dict[str, dict]:
    """{run id: run} for the union over `spec["configurations"]` (each a product of lists of the CHOICES)
    times every resolution in `spec["columns"]`."""
    runs = {}
    for product in spec["configurations"]:
        for values in itertools.product(*(product[c] for c in CHOICES)):
            for columns in spec["columns"]:
                run = {**dict(zip(CHOICES, values)), "columns": int(columns)}
                runs[run_id(run)] = run
    return runs


def tolerance_axis_runs(atlas: dict) -> dict[str, dict]:
    """{run id: run} of the density-tolerance axis: `atlas["density_tolerance"]`'s configuration and columns
    once per tolerance ({} without that section)."""
    spec = atlas.get("density_tolerance")
    if not spec:
        return {}
    runs = {}
    for tolerance in spec["tolerances"]:
        run = {**{c: spec[c] for c in CHOICES}, "columns": int(spec["columns"]), "density_tolerance": float(tolerance)}
        runs[run_id(run)] = run
    return runs


def step_cap(spec: dict, run: dict) -> int:
    """run.max_steps of one run: spec["step_cap"] x the Courant estimate of a stable run's steps."""
    dx = 2.0 * float(spec["half_length"]) / int(run["columns"])
    c_fast = math.sqrt(1.0 + 2.0 / float(run["beta"]))
    return math.ceil(spec["step_cap"] * spec["t_end"] * c_fast / (COURANT * run["h_over_dx"] * dx))


def run_overrides(spec: dict, run: dict) -> list[str]:
    """The scene's `--set` assignments of one run (see module doc; its stress label: spmrepro/atlas/treatment.py)."""
    half, rows, n = float(spec["half_length"]), int(spec["rows"]), int(run["columns"])
    dx = 2.0 * half / n
    pulse = {"amplitude": spec["amplitude"], "width": spec["width"], "centre": 0.0}
    variable_h = (["variable_h=true", f"physics.density_tolerance={run['density_tolerance']!r}"]
                  if "density_tolerance" in run else [])
    return [f"kernel={run['kernel']}", f"h_fact={run['h_over_dx']}", f"physics.xi={run['xi']}",
            *overrides(run["stress"]), f"initial.magnetic_field.beta={run['beta']}",
            f"box.lo=[{-half!r}, {-0.5 * rows * dx!r}]", f"box.hi=[{half!r}, {0.5 * rows * dx!r}]",
            f"particles.lattice=[{n}, {rows}]", f"initial.pulse={json.dumps(pulse)}", f"run.t_end={spec['t_end']}",
            f"run.max_steps={step_cap(spec, run)}", *variable_h]


def relative_l1(snap) -> float:
    """E of the module doc for one snapshot."""
    m, _, _ = run_measures(snap)
    return m["l1_error"] / (0.5 * m["amplitude"])


def convergence_order(dx, error) -> float:
    """Least-squares slope p of log(error) = p log(dx) + const (NaN with fewer than two finite points)."""
    dx, error = np.asarray(dx, dtype=float), np.asarray(error, dtype=float)
    ok = np.isfinite(error) & (error > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(dx[ok]), np.log(error[ok]), 1)[0])
