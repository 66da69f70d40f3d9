"""§5.1, Fig 8: an isolated velocity pulse on a lattice against the exact d'Alembert split (physics §11.1).

Initial state: uniform rho, isothermal sound speed c, dv_x = A f(x), f(x) = exp(-((x - x0)/w)^2), no
density perturbation. The linear solution is two half-amplitude pulses running at +-c:
    dv_x(x, t) = (A/2) [f(x - c t) + f(x + c t)].
The lattice is uniform in y, so the particles of one lattice column share one profile value: the
analysis averages v_x over each column and compares the right-moving half (x > x0) with the exact one.

Measures per run (units of the scene: lengths in box units, speeds in c):
  peak_x, peak_v   the right-moving pulse's maximum (parabola through the three highest columns);
                   exact: x0 + c t and A/2
  l1_error         (1/N_col) sum over columns with x > x0 of |dv_x - exact|   (physics §11.7)
  fwhm             the right-moving pulse's full width at half its maximum (linear interpolation between the
                   columns where dv_x crosses peak_v/2 on either side of the peak); exact: 2 w sqrt(ln 2)
  reach_ahead      how far the numerical disturbance runs ahead of the exact pulse: the last column
                   where |dv_x| exceeds 5 % of A/2, minus the same point of the exact profile
                   (0 for a shape-keeping pulse; the xi = 1 wave train of [I15] Fig 8a makes it > 0)
and the same peak_x, peak_v and reach_ahead (suffix _linear) of the run's linear prediction: the lattice modes of
the initial pulse, each evolved with omega(k) of the run's own scheme (kernel, h0/dx, beta, xi, h mode, xi_form;
spmrepro.linear.pulse), stored per run as vx_linear at x_linear.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

REACH_LEVEL = 0.05


def exact_velocity(x, t, amplitude, width, centre=0.0, sound_speed=1.0):
    """(A/2)[f(x - ct) + f(x + ct)] with f(x) = exp(-((x - x0)/w)^2)."""
    x = np.asarray(x, dtype=float)
    right = np.exp(-(((x - centre) - sound_speed * t) / width) ** 2)
    left = np.exp(-(((x - centre) + sound_speed * t) / width) ** 2)
    return 0.5 * amplitude * (right + left)


def pulse_parameters(snap) -> dict:
    """Amplitude, width, centre and sound speed of the scene's pulse (width_h in units of h0 = h_fact dx), and the
    lattice's columns of distinct x (`columns` of them, `spacing` apart; spmrepro.linear.pulse.row_columns), from
    the resolved scene. dx: the column spacing on the square lattice, sqrt(area per particle) on the hexagonal."""
    from ..linear.pulse import row_columns

    pulse = snap.setting("initial.pulse")
    if not isinstance(pulse, dict):
        raise InputError(f"snapshot: {snap.path} has no initial.pulse (not an isolated-wave run)")
    lo, hi = np.array(snap.setting("box.lo")), np.array(snap.setting("box.hi"))
    nx, ny = snap.setting("particles.lattice")
    lattice = str(snap.setting("particles.lattice_kind", "square"))
    cell = float(np.prod(hi - lo)) / (nx * ny)
    if lattice == "square":
        dx = spacing = (hi[0] - lo[0]) / nx
        columns = int(nx)
    else:
        dx = math.sqrt(cell)
        per_row = row_columns(lattice)[1]
        spacing = (hi[0] - lo[0]) / (nx * per_row)
        columns = int(nx * per_row)
    h0 = float(snap.setting("h_fact")) * math.sqrt(cell)
    width = float(pulse["width"]) if "width" in pulse else float(pulse["width_h"]) * h0
    return {"amplitude": float(pulse["amplitude"]), "width": width, "centre": float(pulse["centre"]),
            "sound_speed": float(snap.setting("physics.eos.sound_speed")), "dx": dx, "h0": h0,
            "lo_x": float(lo[0]), "columns": columns, "spacing": spacing, "row": int(nx), "lattice": lattice}


def column_profile(snap, p) -> tuple[np.ndarray, np.ndarray]:
    """Mean x and mean v_x of every lattice column (particles move far less than half a column spacing here)."""
    column = np.clip(np.rint((snap["x"][:, 0] - p["lo_x"]) / p["spacing"] - 0.5).astype(np.int64), 0,
                     p["columns"] - 1)
    count = np.bincount(column, minlength=p["columns"])
    if (count == 0).any():
        raise InputError(f"snapshot: {snap.path}: lattice columns are no longer intact; not an isolated-wave state")
    x = np.bincount(column, weights=snap["x"][:, 0], minlength=p["columns"]) / count
    vx = np.bincount(column, weights=snap["v"][:, 0], minlength=p["columns"]) / count
    return x, vx


def _peak(x, v):
    i = int(np.argmax(v))
    if 0 < i < len(v) - 1:
        a, b, c = v[i - 1], v[i], v[i + 1]
        denom = a - 2 * b + c
        if denom < 0:
            s = 0.5 * (a - c) / denom
            return float(x[i] + s * (x[i + 1] - x[i - 1]) / 2), float(b - 0.25 * (a - c) * s)
    return float(x[i]), float(v[i])


def _reach(x, v, level):
    above = np.flatnonzero(np.abs(v) > level)
    return float(x[above[-1]]) if above.size else float("nan")


def _fwhm(x, v, height):
    """Width of the hump around the largest v at the level height/2 (nan if it does not fall to it on both sides)."""
    i, half = int(np.argmax(v)), 0.5 * height
    below = np.flatnonzero(v[:i] <= half)
    above = i + np.flatnonzero(v[i:] <= half)
    if not below.size or not above.size:
        return float("nan")
    a, b = below[-1], above[0]
    left = x[a] + (half - v[a]) * (x[a + 1] - x[a]) / (v[a + 1] - v[a])
    right = x[b - 1] + (half - v[b - 1]) * (x[b] - x[b - 1]) / (v[b] - v[b - 1])
    return float(right - left)


def linear_prediction(snap, p) -> tuple[np.ndarray, np.ndarray]:
    """(x, dv_x) at the snapshot's time of the linear pulse on the run's lattice (spmrepro.linear.pulse), x at the
    lattice spacing from the pulse's centre (the periodic lattice's modes do not depend on where it starts); NaN
    for a run without a magnetic field."""
    from ..linear.pulse import pulse

    if snap.beta is None:  # the solver's units need a field (c_a^2 = 2/beta): no prediction, NaN
        x = p["centre"] + (np.arange(p["columns"]) + 0.5 - p["columns"] / 2) * p["spacing"]
        return x, np.full(p["columns"], np.nan)
    x, v = pulse(snap.kernel, p["h0"] / p["dx"], snap.beta, snap.xi, p["row"], p["dx"], p["amplitude"], p["width"],
                 snap.t, h_mode="variable" if snap.setting("variable_h") else "constant",
                 xi_form=str(snap.setting("physics.xi_form")), sound_speed=p["sound_speed"], lattice=p["lattice"])
    return x + p["centre"], v


def run_measures(snap) -> tuple[dict, np.ndarray, np.ndarray]:
    """Measures of one run and its column profile (x, dv_x)."""
    p = pulse_parameters(snap)
    x, vx = column_profile(snap, p)
    exact = exact_velocity(x, snap.t, p["amplitude"], p["width"], p["centre"], p["sound_speed"])
    right = x > p["centre"]
    peak_x, peak_v = _peak(x[right], vx[right])
    level = REACH_LEVEL * 0.5 * p["amplitude"]
    measures = {
        "peak_x": peak_x, "peak_v": peak_v,
        "peak_x_exact": p["centre"] + p["sound_speed"] * snap.t, "peak_v_exact": 0.5 * p["amplitude"],
        "l1_error": float(np.mean(np.abs(vx[right] - exact[right]))),
        "fwhm": _fwhm(x[right], vx[right], peak_v), "fwhm_exact": 2.0 * p["width"] * math.sqrt(math.log(2.0)),
        "reach_ahead": _reach(x[right], vx[right], level) - _reach(x[right], exact[right], level),
        "width": p["width"], "dx": p["dx"], "amplitude": p["amplitude"], "t": snap.t,
    }
    return measures, x, vx


def linear_measures(snap) -> tuple[dict, np.ndarray, np.ndarray]:
    """The peak and reach_ahead (suffix _linear) of the run's linear prediction, and the prediction (x, dv_x)."""
    p = pulse_parameters(snap)
    x, v = linear_prediction(snap, p)
    if not np.isfinite(v).any():
        return {"peak_x_linear": math.nan, "peak_v_linear": math.nan, "reach_ahead_linear": math.nan}, x, v
    ahead = x > p["centre"]
    exact = exact_velocity(x, snap.t, p["amplitude"], p["width"], p["centre"], p["sound_speed"])
    level = REACH_LEVEL * 0.5 * p["amplitude"]
    peak_x, peak_v = _peak(x[ahead], v[ahead])
    return {"peak_x_linear": peak_x, "peak_v_linear": peak_v,
            "reach_ahead_linear": _reach(x[ahead], v[ahead], level) - _reach(x[ahead], exact[ahead], level)}, x, v


def reduce(snapshots):
    """Figure-data for Fig 8 from the runs (any kernels, xi, h modes): column profiles, their linear predictions, the
    exact curve, measures."""
    runs, profiles, xs, linear, xs_linear = [], [], [], [], []
    for snap in snapshots:
        m, x, vx = run_measures(snap)
        m_lin, x_lin, v_lin = linear_measures(snap)
        runs.append({**snap.describe(), **m, **m_lin})
        profiles.append(vx)
        xs.append(x)
        linear.append(v_lin)
        xs_linear.append(x_lin)
    if len({len(x) for x in xs}) != 1:
        raise InputError("snapshot: isolated-wave runs of different lattices cannot share one figure")
    first = snapshots[0]
    p = pulse_parameters(first)
    x_fine = np.linspace(p["centre"], float(first.setting("box.hi")[0]), 1200)
    arrays = {"x": np.array(xs), "vx": np.array(profiles), "x_linear": np.array(xs_linear), "vx_linear": np.array(linear),
              "x_exact": x_fine,
              "vx_exact": exact_velocity(x_fine, first.t, p["amplitude"], p["width"], p["centre"], p["sound_speed"])}
    spec = {"kind": "isolated_wave", "t": first.t, "pulse": {k: p[k] for k in ("amplitude", "width", "centre")}}
    return spec, arrays, {"runs": runs}
