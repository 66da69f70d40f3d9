"""Stored reference numbers: values at chosen points of every figure's data, recomputed by `spmrepro check`.

`update` reads the data files the pipeline made (results/data/*.npz), picks points (a few angles of
every Fig 1-3 panel and kernel, fixed nodes, the best node and the refined slow-mode peak of every map,
a few |k| and the refined mode exchange of Fig 6, a few beta of Fig 7, every xi_min) and stores each
value with the parameters that produce it and a tolerance.
`check` recomputes every value straight from the solver (no data files needed) and lists each miss.
Values are omega^2 (finite even where a mode is unstable) or derived speeds/thresholds.

What is checked, and how closely, comes from the code and the config, not from the file:
`expected_entries(config)` runs the same pickers on the axes the config's jobs imply, so every id and its
parameters are known before the file is read; TOLERANCES holds each kind's tolerance. `validate` refuses
(InputError, naming the file and the entry) a file that lacks an expected entry, holds one the config does
not imply, changes its parameters or tolerance, or stores a value that is not a number.
"""
from __future__ import annotations

import contextlib
import json
import math
import sys
import warnings
from pathlib import Path

import click
import numpy as np

from ..config import atomic_path
from ..errors import InputError

REFERENCE_PATH = Path("results/reference/linear.json")
RTOL, ATOL = 1e-8, 1e-13          # point values: linear algebra on the same sums, round-off only
DERIVED_RTOL = 1e-8               # maxima over the same grids, brentq roots at xtol 1e-13
PEAK_RTOL = 1e-9                  # Nelder-Mead / bounded-Brent optima at xatol 1e-12 (values flat near a maximum)
EXCHANGE_RTOL = 1e-7              # |k| of a closest approach: bounded Brent stops at ~1e-8 |k| (sqrt(eps) |k|)


def _point(rid, figure, kernel, h, beta, xi, kx, ky, mode, formulation="standard", norm="sph", value=None):
    return {"id": rid, "figure": figure, "quantity": f"{mode}_omega2",
            "params": {"kind": "point", "kernel": kernel, "h_over_dx": float(h), "beta": float(beta), "xi": float(xi),
                       "kx": float(kx), "ky": float(ky), "mode": mode, "formulation": formulation, "norm": norm},
            "value": float(value), "rtol": RTOL, "atol": ATOL}


def _angle_points(scan, figure):
    out, theta = [], scan["theta"]
    picks = sorted({0, len(theta) // 2, len(theta) - 1})
    for p, panel in enumerate(scan.spec["panels"]):
        for q, kernel in enumerate(scan.spec["kernels"]):
            for t in picks:
                kx, ky = scan.spec["k"] * np.cos(theta[t]), scan.spec["k"] * np.sin(theta[t])
                if t == len(theta) - 1:
                    kx, ky = 0.0, scan.spec["k"]
                for mode in ("fast", "slow"):
                    out.append(_point(f"{scan.name}/b{panel['beta']:g}/h{panel['h_over_dx']:g}/{kernel}/theta{theta[t]:.4f}/{mode}",
                                      figure, kernel, panel["h_over_dx"], panel["beta"], scan.spec["xi"], kx, ky, mode,
                                      scan.spec.get("formulation", "standard"), scan.spec.get("norm", "sph"),
                                      scan[f"{mode}_omega2"][p, q, t]))
    return out


def _map_points(scan, figure):
    out, spec, n = [], scan.spec, len(scan["kx"])
    cells = [(n // 2 + 1, n // 2), (3 * n // 4, n // 2), (n - 1, n // 2), (n // 2, n - 1), (n - 1, n - 1), (3 * n // 4, 3 * n // 4)]
    for i, xi in enumerate(scan["xi"]):
        for mode in ("fast", "slow"):
            for a, b in cells:
                out.append(_point(f"{scan.name}/xi{xi:g}/cell{a},{b}/{mode}", figure, spec["kernel"], spec["h_over_dx"],
                                  spec["beta"], xi, scan["kx"][a], scan["ky"][b], mode, spec.get("formulation", "standard"),
                                  spec.get("norm", "sph"), scan[f"{mode}_omega2"][i, a, b]))
            ratio = np.where(scan[f"{mode}_stable"][i], scan[f"{mode}_ratio"][i], np.nan)
            out.append({"id": f"{scan.name}/xi{xi:g}/{mode}_peak_ratio", "figure": figure, "quantity": f"max {mode} c_num/c over the map",
                        "params": {**{k: v for k, v in spec.items() if k != "xi"}, "kind": "map_peak", "mode": mode, "xi": float(xi)},
                        "value": float(np.nanmax(ratio)), "rtol": DERIVED_RTOL, "atol": ATOL})
        if np.isfinite(scan["slow_peak_ratio"][i]):
            out.append({"id": f"{scan.name}/xi{xi:g}/slow_peak_refined", "figure": figure,
                        "quantity": "refined maximum of slow c_num/c (Nelder-Mead from the best node)",
                        "params": {**{k: v for k, v in spec.items() if k != "xi"}, "kind": "slow_peak", "xi": float(xi)},
                        "value": float(scan["slow_peak_ratio"][i]), "rtol": PEAK_RTOL, "atol": ATOL})
    return out


def _line_points(scan, figure):
    out, spec, k = [], scan.spec, scan["k"]
    picks = sorted({0, len(k) // 5, 2 * len(k) // 5, len(k) - 1})
    for i, xi in enumerate(scan["xi"]):
        for j, theta in enumerate(scan["theta"]):
            for t in picks:
                for mode in ("fast", "slow"):
                    out.append(_point(f"{scan.name}/xi{xi:g}/theta{theta:g}/k{k[t]:.4f}/{mode}", figure, spec["kernel"],
                                      spec["h_over_dx"], spec["beta"], xi, k[t] * np.cos(theta), k[t] * np.sin(theta), mode,
                                      spec.get("formulation", "standard"), spec.get("norm", "sph"), scan[f"{mode}_omega2"][i, j, t]))
            params = {**{name: v for name, v in spec.items() if name not in ("xi", "theta")}, "kind": "exchange",
                      "xi": float(xi), "theta": float(theta)}
            out.append({"id": f"{scan.name}/xi{xi:g}/theta{theta:g}/exchange_k", "figure": figure,
                        "quantity": "|k| of closest approach of the two branches", "params": params,
                        "value": float(scan["exchange_k"][i, j]), "rtol": EXCHANGE_RTOL, "atol": ATOL})
    return out


def _beta_points(scan, figure):
    out, spec = [], scan.spec
    for m in sorted({0, len(scan["beta"]) // 4, len(scan["beta"]) // 2, len(scan["beta"]) - 1}):
        beta = float(scan["beta"][m])
        params = {**spec, "kind": "beta_max", "beta_min": beta, "beta_max": beta, "n_beta": 1}
        out.append({"id": f"{scan.name}/beta{beta:.4g}/max_compressible_phase_velocity", "figure": figure,
                    "quantity": "max over |k| of the compressible mode's phase velocity", "params": params,
                    "value": float(scan["max_compressible_phase_velocity"][m]), "rtol": DERIVED_RTOL, "atol": ATOL})
    return out


def _stability_points(scan, figure):
    out, spec = [], scan.spec
    for i, kernel in enumerate(spec["kernels"]):
        for j, h in enumerate(spec["h_over_dx"]):
            for m, beta in enumerate(spec["beta"]):
                params = {"kind": "xi_min", "kernel": kernel, "h_over_dx": h, "beta": beta, "norm": spec.get("norm", "sph")}
                out.append({"id": f"{scan.name}/{kernel}/h{h:g}/b{beta:g}/xi_min", "figure": figure,
                            "quantity": "xi_min at k = (pi/dx, 0)", "params": params,
                            "value": float(scan["xi_min"][i, j, m]), "rtol": DERIVED_RTOL, "atol": 1e-11})
    return out


TOLERANCES = {  # kind -> (rtol, atol): the only tolerances `check` uses
    "point": (RTOL, ATOL), "map_peak": (DERIVED_RTOL, ATOL), "slow_peak": (PEAK_RTOL, ATOL),
    "exchange": (EXCHANGE_RTOL, ATOL), "beta_max": (DERIVED_RTOL, ATOL), "xi_min": (DERIVED_RTOL, 1e-11),
}

PICKERS = {
    "angle_xi1": (_angle_points, "Figs 1, 2"), "angle_xi_half": (_angle_points, "Fig 3"),
    "map_standard": (_map_points, "Figs 4, 5"), "map_morris": (_map_points, "Fig 12"),
    "lines": (_line_points, "Fig 6"), "beta_scan": (_beta_points, "Fig 7"), "stability": (_stability_points, "eq 26"),
}


def build_reference(data_dir) -> dict:
    """Reference entries from the data files in `data_dir` (one per job of PICKERS)."""
    from ..linear.scans import load_scan

    paths = {job: Path(data_dir) / f"{job}.npz" for job in PICKERS}
    missing = [str(path) for path in paths.values() if not path.is_file()]
    if missing:
        # name the files as targets: a plain `snakemake` skips data whose figures are up to date
        raise InputError(f"data: {', '.join(missing)} not found; build them first: snakemake --cores 2 {' '.join(missing)}")
    entries, sources = [], {}
    for job, (picker, figure) in PICKERS.items():
        scan = load_scan(paths[job])
        entries += picker(scan, figure)
        sources[job] = scan.spec
    return {"about": "Reference numbers of spmrepro's linear analysis; written by `spmrepro reference update`, "
                     "checked by `spmrepro check`. Do not edit by hand.", "sources": sources, "entries": entries}


class _Axes:
    """A stand-in for a job's data file holding only its axes (from the spec, as the scans make them) and
    NaN for every value: the pickers run on it give every id and parameter set, but no refined slow peak."""

    def __init__(self, name: str, spec: dict):
        from ..linear.scans import grid_axis

        self.name, self.spec = name, spec
        kind = spec["kind"]
        self.axes = {}
        if kind == "angle":
            self.axes["theta"] = np.linspace(0.0, np.pi / 2, spec["n_theta"])
        elif kind == "map":
            self.axes.update(kx=grid_axis(spec["n_grid"]), ky=grid_axis(spec["n_grid"]), xi=np.array(spec["xi"], float))
        elif kind == "line":
            self.axes.update(k=np.linspace(spec["k_min"], 1.0, spec["n_k"]), xi=np.array(spec["xi"], float),
                             theta=np.array(spec["theta"], float))
        elif kind == "beta":
            self.axes["beta"] = np.geomspace(spec["beta_min"], spec["beta_max"], spec["n_beta"])

    def __getitem__(self, key):
        return self.axes[key] if key in self.axes else _NaN()


class _NaN:
    def __getitem__(self, index):
        return self

    def __float__(self):
        return math.nan

    def __array__(self, dtype=None, copy=None):
        return np.array(np.nan)


def expected_entries(config: dict) -> list[dict]:
    """Every entry (id, figure, params, tolerance; no value) the config's linear jobs imply, except the refined slow
    peaks, which exist where the map has a finite one (see `validate`)."""
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for job, (picker, figure) in PICKERS.items():
            if job not in config.get("linear", {}):
                raise InputError(f"config: linear.{job}: missing (the reference numbers need every job of {', '.join(PICKERS)})")
            for entry in picker(_Axes(job, config["linear"][job]), figure):
                if entry["params"]["kind"] == "slow_peak":
                    continue
                rtol, atol = TOLERANCES[entry["params"]["kind"]]
                out.append({**entry, "rtol": rtol, "atol": atol})
    return out


def _optional_slow_peaks(config: dict) -> set[str]:
    return {f"{job}/xi{xi:g}/slow_peak_refined" for job, (picker, _) in PICKERS.items() if picker is _map_points
            for xi in config["linear"][job]["xi"]}


def validate(reference: dict, config: dict, path="reference", only=()) -> list[dict]:
    """The file's entries, checked against what the code and config imply; returns those to recompute
    (`only`: the expected ids containing one of these strings; the file must hold each of those)."""
    expected = {e["id"]: e for e in expected_entries(config)}
    optional = _optional_slow_peaks(config)
    entries = reference["entries"]
    if not isinstance(entries, list) or not all(isinstance(e, dict) and "id" in e for e in entries):
        raise InputError(f"reference: {path}: entries must be a list of entries with ids")
    stored = {e["id"]: e for e in entries}
    if only:
        wanted = [i for i in expected if any(o in i for o in only)] + [i for i in optional if any(o in i for o in only)]
        if not wanted:
            raise InputError(f"--only: {', '.join(only)} selects no reference number the config implies")
        expected = {i: e for i, e in expected.items() if i in wanted}
        optional = {i for i in optional if i in wanted}
        stored = {i: e for i, e in stored.items() if i in wanted}
    missing = [i for i in expected if i not in stored]
    if missing:
        raise InputError(f"reference: {path}: {len(missing)} of the {len(expected)} entries the config implies are missing, "
                         f"first {missing[0]} (rebuild with `spmrepro reference update`)")
    extra = [i for i in stored if i not in expected and i not in optional]
    if extra:
        raise InputError(f"reference: {path}: entry {extra[0]} is not one the config implies")
    for rid, e in stored.items():
        value = e.get("value")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"reference: {path}: entry {rid}: value {value!r} is not a number")
        kind = e.get("params", {}).get("kind") if isinstance(e.get("params"), dict) else None
        if rid in expected and e.get("params") != expected[rid]["params"]:
            raise InputError(f"reference: {path}: entry {rid}: params differ from those the config implies")
        if kind not in TOLERANCES:
            raise InputError(f"reference: {path}: entry {rid}: unknown kind {kind!r}")
        if (e.get("rtol"), e.get("atol")) != TOLERANCES[kind]:
            raise InputError(f"reference: {path}: entry {rid}: tolerance rtol {e.get('rtol')!r}, atol {e.get('atol')!r} "
                             f"differs from the code's {TOLERANCES[kind]} (spmrepro/checks/reference.py)")
    absent_peaks = sorted(optional - set(stored))
    return [stored[i] for i in stored] + [{"id": i, "params": _slow_peak_params(config, i), "value": math.nan,
                                           "rtol": PEAK_RTOL, "atol": ATOL, "absent": True} for i in absent_peaks]


def _slow_peak_params(config: dict, rid: str) -> dict:
    """Parameters of a refined slow peak the file does not store: `check` then requires the map to have none."""
    job, xi_text = rid.split("/")[:2]
    spec = config["linear"][job]
    xi = next(x for x in spec["xi"] if f"xi{x:g}" == xi_text)
    return {**{k: v for k, v in spec.items() if k != "xi"}, "kind": "slow_peak", "xi": float(xi)}


def evaluate(params: dict) -> float:
    """Recompute one reference value from its parameters, straight from the solver."""
    from ..linear import dispersion
    from ..linear.scans import beta_scan, k_lines, k_map, stability_scan

    kind = params["kind"]
    if kind == "point":
        res = dispersion(params["kernel"], params["h_over_dx"], params["beta"], params["xi"],
                         np.array([params["kx"]]), np.array([params["ky"]]),
                         formulation=params["formulation"], norm=params["norm"])
        return float(getattr(res, params["mode"]).omega2[0])
    if kind == "map_peak":
        arrays = k_map({**params, "kind": "map", "xi": [params["xi"]]})
        ratio = np.where(arrays[f"{params['mode']}_stable"][0], arrays[f"{params['mode']}_ratio"][0], np.nan)
        return float(np.nanmax(ratio))
    if kind == "slow_peak":
        return float(k_map({**params, "kind": "map", "xi": [params["xi"]]})["slow_peak_ratio"][0])
    if kind == "exchange":
        spec = {**params, "kind": "line", "xi": [params["xi"]], "theta": [params["theta"]]}
        return float(k_lines(spec)["exchange_k"][0, 0])
    if kind == "beta_max":
        return float(beta_scan({**params, "kind": "beta"})["max_compressible_phase_velocity"][0])
    if kind == "xi_min":
        spec = {"kind": "stability", "kernels": [params["kernel"]], "h_over_dx": [params["h_over_dx"]],
                "beta": [params["beta"]], "dxi": 0.01, "n_grid": 2, "norm": params["norm"]}
        return float(stability_scan(spec)["xi_min"][0, 0, 0])
    raise InputError(f"reference: unknown entry kind {kind!r}")


def read_reference(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"reference: file not found: {path} (write it with `spmrepro reference update`)")
    try:
        ref = json.loads(path.read_text())
        ref["entries"]
    except (json.JSONDecodeError, KeyError, TypeError) as err:
        raise InputError(f"reference: {path} is not a reference file ({err})") from None
    return ref


def is_miss(stored: float, now: float, rtol: float, atol: float) -> bool:
    if np.isnan(stored) or np.isnan(now):
        return not (np.isnan(stored) and np.isnan(now))
    return abs(now - stored) > atol + rtol * abs(stored)


def check(entries: list[dict], progress: bool = True) -> tuple[list[dict], int]:
    """Recompute every entry (from `validate`); return (misses, number checked). A miss has id, stored, now,
    tolerance; the tolerance is the code's for the entry's kind."""
    misses = []
    show = progress and sys.stderr.isatty()
    with (click.progressbar(entries, label="checking reference numbers", file=sys.stderr) if show
          else contextlib.nullcontext(entries)) as bar:
        for entry in bar:
            now = evaluate(entry["params"])
            rtol, atol = TOLERANCES[entry["params"]["kind"]]
            if is_miss(float(entry["value"]), now, rtol, atol):
                stored = "absent (so none expected)" if entry.get("absent") else entry["value"]
                misses.append({"id": entry["id"], "stored": stored, "now": now,
                               "tolerance": f"atol {atol:g} + rtol {rtol:g}"})
    return misses, len(entries)


def write_json(path, payload):
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(payload, indent=1) + "\n")
