"""The atlas table, results/accuracy_cost.csv: one row per (configuration, measure), every number measured.

Columns (empty where a column does not apply to the row's part):
  part               linear | pulse | order | tolerance
  kernel, h_over_dx, xi, beta, stress, columns (the pulse's lattice columns N), dx; stress is the treatment's
                     label: central, artificial, artificial-switch or riemann (spmrepro/atlas/treatment.py)
  mode, region       linear rows: slow | fast; long | k<=0.25 | k<=0.5 (spmrepro/atlas/linear.py)
  measure, value     phase_error (worst |c_num/c_exact - 1|), l1_relative (the pulse's E,
                     spmrepro/atlas/pulse.py) or l1_order (the least-squares order of E over the resolutions);
                     tolerance rows (the density-tolerance axis: variable h, one configuration): l1_relative of
                     its pulse run, or probe_cost (the value is the probe's seconds per particle-step)
  density_tolerance  tolerance rows: physics.density_tolerance, the |dh|/h at which the h iteration stops
  density_iterations tolerance rows: the largest number of density evaluations a particle took per step, the
                     mean over the steps (the run's history; the probe's timed steps)
  unstable           linear rows: omega^2 < 0 somewhere in the region; pulse rows: the run blew up (stopped at
                     its step cap or by a guard, e.g. the tensile-instability clumping check, max|v| above twice
                     the initial amplitude at the end, or its lattice columns broke up); the value is then empty
  lattice_neighbours neighbours per particle on the square lattice (kernel support x h/dx)
  neighbours         the engine's mean neighbour count (probe for linear rows, the run's last step for pulses)
  seconds_per_particle_step   linear rows: the probe's median (spmrepro/atlas/probe.py, stress central);
                     pulse rows: the run's step-loop seconds / (particles x steps) (summary.json)
  dt_over_dx         the engine's time step in units of dx/c (linear rows: probe)
  particles, steps, step_seconds (the run's step loop), wall_seconds and max_rss_mb (the run's snakemake
                     benchmark file: the whole process, numba cache load included)
Timings are this machine's under its load at the time (a shared 2-core machine, one numba thread per job).
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..config import atomic_path
from ..errors import InputError
from ..experiments.snapshot import Snapshot, load_snapshot
from .linear import lattice_neighbours
from .pulse import convergence_order, relative_l1
from .treatment import treatment

GROWTH_LIMIT = 2.0   # a linear wave never exceeds its initial amplitude A by this factor: max|v| > 2A is a blow-up
COLUMNS = ["part", "kernel", "h_over_dx", "xi", "beta", "stress", "columns", "dx", "mode", "region", "measure",
           "value", "unstable", "lattice_neighbours", "neighbours", "seconds_per_particle_step", "dt_over_dx",
           "particles", "steps", "step_seconds", "wall_seconds", "max_rss_mb", "density_tolerance",
           "density_iterations"]


def read_benchmark(path) -> dict:
    """Wall seconds and peak resident memory (MB) of one snakemake benchmark file."""
    with open(path) as handle:
        record = next(csv.DictReader(handle, delimiter="\t"))
    rss = record.get("max_rss", "NA")
    return {"wall_seconds": float(record["s"]), "max_rss_mb": float(rss) if rss not in ("NA", "-", "") else None}


def linear_table(linear_rows, probes) -> list[dict]:
    """Linear rows joined with the probe's cost of the same kernel and h (stress central)."""
    cost = {(p["kernel"], p["h_over_dx"]): p for p in probes if p["stress"] == "central"}
    rows = []
    for r in linear_rows:
        p = cost.get((r["kernel"], r["h_over_dx"]), {})
        rows.append({"part": "linear", "kernel": r["kernel"], "h_over_dx": r["h_over_dx"], "xi": r["xi"],
                     "beta": r["beta"], "stress": "central", "mode": r["mode"], "region": r["region"],
                     "measure": "phase_error", "value": None if r["unstable"] else r["error"],
                     "unstable": r["unstable"], "lattice_neighbours": r["lattice_neighbours"],
                     "neighbours": p.get("neighbours"), "seconds_per_particle_step": p.get("seconds_per_particle_step"),
                     "dt_over_dx": p.get("dt_over_dx")})
    return rows


def tolerance_probe_table(probes) -> list[dict]:
    """The density-tolerance probe's rows (spmrepro/atlas/probe.py, `tolerance_probe_rows`)."""
    return [{"part": "tolerance", "kernel": p["kernel"], "h_over_dx": p["h_over_dx"], "stress": p["stress"],
             "measure": "probe_cost", "value": p["seconds_per_particle_step"], "unstable": False,
             "lattice_neighbours": lattice_neighbours(p["kernel"], p["h_over_dx"]), "neighbours": p["neighbours"],
             "seconds_per_particle_step": p["seconds_per_particle_step"], "dt_over_dx": p["dt_over_dx"],
             "particles": p["particles"], "steps": p["steps"] * p["repeats"],
             "density_tolerance": p["density_tolerance"], "density_iterations": p["density_iterations"]}
            for p in probes]


def pulse_run(summary: dict) -> tuple[dict, Snapshot]:
    """The run's choices (kernel, h_over_dx, xi, stress, columns), and its summary's scene config as a Snapshot
    to read further settings from."""
    scene = Snapshot()
    scene.scene = summary["scene"]
    run = {"kernel": scene.kernel, "h_over_dx": float(scene.setting("h_fact")), "xi": scene.xi,
           "stress": treatment(scene), "columns": int(scene.setting("particles.lattice")[0])}
    return run, scene


def pulse_row(run_dir, benchmark) -> dict:
    """One pulse run: its relative L1 error and its measured costs (none but the steps for a stopped run)."""
    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    run, scene = pulse_run(summary)
    config = summary["scene"]
    particles, steps = summary["particles"], summary["steps"]
    loop = summary.get("step_seconds_this_process")
    dx = (config["box"]["hi"][0] - config["box"]["lo"][0]) / run["columns"]
    value, iterations = None, None
    last = summary["last"]
    grown = last["v_max"] > GROWTH_LIMIT * float(config["initial"]["pulse"]["amplitude"])
    if summary["finished"] and not grown:   # else capped at run.max_steps, stopped by a guard, or grown: it blew up
        try:
            snap = load_snapshot(run_dir / "snapshot.npz")
            value = relative_l1(snap)
            iterations = float(np.mean(snap.history["density_iterations"][1:]))
        except InputError:                  # the lattice columns broke up: unstable too
            value = None
    tolerance = {}
    if scene.setting("variable_h"):         # a run of the density-tolerance axis
        tolerance = {"part": "tolerance", "density_tolerance": float(scene.setting("physics.density_tolerance")),
                     "density_iterations": iterations}
    return {"part": "pulse", **run, "beta": scene.beta, "dx": dx, "measure": "l1_relative",
            "value": value, "unstable": value is None,
            "lattice_neighbours": lattice_neighbours(run["kernel"], run["h_over_dx"]),
            "neighbours": last["neighbours"],
            "seconds_per_particle_step": loop / (particles * steps) if loop is not None and steps else None,
            "dt_over_dx": last["dt"] / dx, "particles": particles, "steps": steps, "step_seconds": loop,
            **read_benchmark(benchmark), **tolerance}


def order_rows(pulse_rows) -> list[dict]:
    """The convergence order of E for every configuration run at two or more resolutions."""
    groups = {}
    for r in pulse_rows:
        if r["part"] != "pulse":
            continue
        groups.setdefault((r["kernel"], r["h_over_dx"], r["xi"], r["stress"], r["beta"]), []).append(r)
    rows = []
    for (kernel, h, xi, stress, beta), runs in groups.items():
        if len(runs) < 2:
            continue
        runs = [r for r in runs if r["value"] is not None]
        if len(runs) < 2:
            continue
        order = convergence_order([r["dx"] for r in runs], [r["value"] for r in runs])
        rows.append({"part": "order", "kernel": kernel, "h_over_dx": h, "xi": xi, "beta": beta, "stress": stress,
                     "measure": "l1_order", "value": None if math.isnan(order) else order,
                     "columns": "/".join(str(r["columns"]) for r in sorted(runs, key=lambda r: r["columns"]))})
    return rows


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def write_table(path, rows) -> None:
    with atomic_path(Path(path)) as tmp, open(tmp, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(COLUMNS)
        for row in rows:
            writer.writerow([_cell(row.get(c)) for c in COLUMNS])


def read_table(path) -> list[dict]:
    """The CSV back as dicts of floats (numbers), bools (unstable) and strings; empty cells are None."""
    numeric = {"h_over_dx", "xi", "beta", "dx", "value", "lattice_neighbours", "neighbours",
               "seconds_per_particle_step", "dt_over_dx", "particles", "steps", "step_seconds", "wall_seconds",
               "max_rss_mb", "density_tolerance", "density_iterations"}
    rows = []
    with open(path, newline="") as handle:
        for rec in csv.DictReader(handle):
            row = {}
            for key, text in rec.items():
                if text == "":
                    row[key] = None
                elif key in numeric:
                    row[key] = float(text)
                elif key == "columns":
                    row[key] = int(text) if text.isdigit() else text
                elif key == "unstable":
                    row[key] = text == "true"
                else:
                    row[key] = text
            rows.append(row)
    return rows
