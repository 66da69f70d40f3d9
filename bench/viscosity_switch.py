"""What the artificial stress's viscosity switch buys and costs: constant alpha = 1 against the switch.

Sod tube (spmrepro/experiments/shock_tube.py): the density L1 error averaged over four interface positions
within a lattice cell, at each resolution, and the velocity overshoot behind the shock; also with the
switch's ceiling alpha_max = 1 in place of its default 2. Fixed-width pulse
(the accuracy-cost atlas's, spmrepro/atlas/pulse.py: truncated Gaussian, h = 1.2 dx, xi = 1/2, beta = 0.1):
the relative L1 error at each resolution. For every run its steps and wall seconds (the switch changes the
time step through the signal speed; its per-particle cost is one more table column and one ODE).

Usage: python bench/viscosity_switch.py [--sod 100 200 400] [--pulse 80 160 320]
Writes bench/results/viscosity_switch.json.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from spmrepro.atlas.pulse import relative_l1, run_overrides  # noqa: E402
from spmrepro.config import read_yaml  # noqa: E402
from spmrepro.experiments.shock_tube import ShockTube, exact_solution, hydro_physics, phase_runs  # noqa: E402
from spmrepro.experiments.snapshot import load_snapshot  # noqa: E402
from spmrepro.sim.run import run_scene  # noqa: E402
from spmrepro.sim.scene import apply_overrides, build_scene, read_scene_yaml  # noqa: E402
from spmrepro.sim.terms.viscosity_switch import ViscositySwitch  # noqa: E402

RESULTS = ROOT / "bench" / "results" / "viscosity_switch.json"
SCHEMES = {"constant": {}, "switch": {"viscosity_switch": ViscositySwitch()},
           "switch, alpha_max = 1": {"viscosity_switch": ViscositySwitch(alpha_max=1.0)}}
SOD_ONLY = ("switch, alpha_max = 1",)  # why the switch's ceiling is 2 (terms/viscosity_switch.py): Sod only


def sod(columns: int, scheme: str) -> dict:
    physics = hydro_physics(**SCHEMES[scheme])
    t0 = time.perf_counter()
    runs = phase_runs(physics, columns)
    seconds = time.perf_counter() - t0
    errors = [error for error, _ in runs]
    s = runs[0][1].state  # the interface at a cell boundary
    v_star = exact_solution(np.array([0.1]), s.t)[1][0]
    return {"test": "sod", "columns": columns, "scheme": scheme, "l1_density": float(np.mean(errors)),
            "l1_density_by_phase": errors, "v_max_over_star": float(s.v[:, 0].max() / v_star),
            "alpha_max": None if s.alpha is None else float(s.alpha.max()), "steps": int(s.step),
            "seconds_four_phases": seconds}


def pulse(columns: int, scheme: str) -> dict:
    spec = read_yaml(ROOT / "config" / "config.yaml")["accuracy_cost"]["pulse"]
    run = {"kernel": "truncated-gaussian", "h_over_dx": 1.2, "xi": 0.5, "stress": "artificial", "beta": 0.1,
           "columns": columns}
    run["stress"] = {"constant": "artificial", "switch": "artificial-switch"}[scheme]  # the atlas's treatments
    cfg = apply_overrides(read_scene_yaml(ROOT / spec["scene"]), run_overrides(spec, run))
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        summary = run_scene(build_scene(cfg), Path(out), progress=False)
        seconds = time.perf_counter() - t0
        snap = load_snapshot(Path(out) / "snapshot.npz")
    return {"test": "pulse", "columns": columns, "scheme": scheme, "relative_l1": relative_l1(snap),
            "steps": int(summary["steps"]), "seconds": seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sod", type=int, nargs="+", default=[100, 200, 400])
    parser.add_argument("--pulse", type=int, nargs="+", default=[80, 160, 320])
    args = parser.parse_args()
    for scheme in SCHEMES:  # compile both loops outside the timings
        ShockTube(columns=20, t_end=0.01).run(hydro_physics(**SCHEMES[scheme]))
    rows = []
    for test, columns in [("sod", c) for c in args.sod] + [("pulse", c) for c in args.pulse]:
        for scheme in SCHEMES:
            if test == "pulse" and scheme in SOD_ONLY:
                continue
            rows.append(sod(columns, scheme) if test == "sod" else pulse(columns, scheme))
            print(json.dumps({k: v for k, v in rows[-1].items() if k != "l1_density_by_phase"}), flush=True)
    RESULTS.write_text(json.dumps({"rows": rows, "load": os.getloadavg()}, indent=1) + "\n")
    print(f"-> {RESULTS.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
