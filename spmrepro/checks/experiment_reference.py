"""Stored reference numbers of the particle experiments (results/reference/experiments.json).

Which numbers are checked, and how closely, is decided here in code (MEASURES); the stored file holds only
the values, keyed by experiment, run and configuration. So a check fails if an expected value is missing
from the file, and editing a tolerance in the file changes nothing.

Each run is identified by the digest of its scene config (every key but `run`, overrides included) and its
configured end time run.t_end, so numbers of a CI-sized run are only ever compared with numbers of the same
CI-sized configuration. Not the time it actually ended: a run that stops when it has relaxed (v_max_below)
ends at a time that round-off moves, and a key with that time left a stale entry at every re-store (the time
it ended is a checked measure where it matters, the hydrostatic runs').

Tolerance: the engine gives the same bits on any number of threads (tests/test_sim_threads.py), so on one
kind of machine every value is reproduced exactly. What remains is the CPU and compiler: numba may fuse
a*b + c (fastmath `contract`) differently elsewhere, a round-off change of ~1e-16 per operation, which a run
amplifies. Measured for the isolated pulse (quick size, 385 steps): moving the pulse amplitude by one ulp
changed the measures by at most 2.0e-11 relative. RTOL_ROUNDOFF is 50 times that. The shock, settling and
blast runs are chaotic at round-off level and were not measured this way: on another kind of CPU they may
miss, which means "rebuild and `spmrepro reference update-experiments`", not a physics change.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..config import atomic_path
from ..errors import InputError
from ..experiments.snapshot import read_measures

MEASURES = {
    "isolated_wave": ("peak_x", "peak_v", "l1_error", "reach_ahead"),
    "colliding_flows": ("plateau_mean", "plateau_std", "disturbance_x"),
    "hydrostatic": ("median_abs_residual_bulk", "median_residual_centre", "median_residual_tails", "t"),
    "blast_wave": ("div_B_mean", "div_B_max", "nn_spread", "rho_map_max"),
}
RTOL_ROUNDOFF = 1e-9
ATOL = 1e-12


def _t_end(run: dict) -> str:
    return "none" if run["t_end"] is None else f"{run['t_end']:.12g}"


def _run_key(run: dict) -> str:
    """The run's scene digest (every key but `run`) and its configured end time: a CI-sized run capped earlier
    (run.t_end) has the same digest as the full one but other numbers."""
    return f"{run['digest']}/t_end={_t_end(run)}"


def expected_entries(scans: dict) -> list[dict]:
    """(id, value) of every reference number the experiments' figure data implies (code decides which)."""
    out = []
    for name, measures in MEASURES.items():
        if name not in scans:
            continue
        for run in read_measures(scans[name])["runs"]:
            if "digest" not in run or "t_end" not in run:
                raise InputError(f"data: {name} was made by an older analyse (no run digest or t_end); rebuild it")
            label = "/".join([f"{k}={run[k]}" for k in ("xi", "beta", "kernel") if run.get(k) is not None]
                             + ["variable-h"] * bool(run.get("variable_h")))
            for measure in measures:
                out.append({"id": f"{name}/{label}/{run['particles']}p/t_end={_t_end(run)}/{measure}", "experiment": name,
                            "digest": _run_key(run), "measure": measure, "value": float(run[measure])})
    return out


def build(scans: dict) -> dict:
    entries = expected_entries(scans)
    if not entries:
        raise InputError("data: no experiment figure data given (data/<experiment>.npz)")
    return {"about": "Reference numbers of spmrepro's particle experiments; written by "
                     "`spmrepro reference update`, checked by `spmrepro check`. Values only: which numbers "
                     "are checked and their tolerances live in spmrepro/checks/experiment_reference.py.",
            "values": {f"{e['digest']}/{e['measure']}": e["value"] for e in entries},
            "ids": {f"{e['digest']}/{e['measure']}": e["id"] for e in entries}}


def merge(old: dict | None, new: dict) -> dict:
    """Add/replace the new configuration's values, keep other configurations' (quick and full share a file)."""
    if old is None:
        return new
    return {**new, "values": {**old.get("values", {}), **new["values"]}, "ids": {**old.get("ids", {}), **new["ids"]}}


def read(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"reference: file not found: {path} (write it with `spmrepro reference update`)")
    try:
        ref = json.loads(path.read_text())
        values = ref["values"]
        if not isinstance(values, dict):
            raise TypeError("values is not a mapping")
    except (json.JSONDecodeError, KeyError, TypeError) as err:
        raise InputError(f"reference: {path} is not an experiments reference file ({err})") from None
    return ref


def check(reference: dict, scans: dict) -> tuple[list[dict], int]:
    """Compare every expected number with the stored one; a missing or non-numeric stored value is a miss."""
    misses, entries = [], expected_entries(scans)
    for e in entries:
        stored = reference["values"].get(f"{e['digest']}/{e['measure']}")
        if isinstance(stored, bool) or not isinstance(stored, (int, float)):
            misses.append({"id": e["id"], "stored": stored, "now": e["value"], "tolerance": "value missing from the file"})
            continue
        if not np.isclose(e["value"], stored, rtol=RTOL_ROUNDOFF, atol=ATOL, equal_nan=True):
            misses.append({"id": e["id"], "stored": stored, "now": e["value"],
                           "tolerance": f"rtol {RTOL_ROUNDOFF:g} + atol {ATOL:g}"})
    return misses, len(entries)


def write(path, payload):
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(payload, indent=1, sort_keys=True) + "\n")
