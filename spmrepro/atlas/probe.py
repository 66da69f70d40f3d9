"""The engine's own cost of one configuration: neighbours per particle and seconds per particle-step.

A probe builds the scene (by default the isolated-wave scene) on an n x n lattice in a periodic box
with the configuration's kernel, h/dx and stress treatment (spmrepro/atlas/treatment.py), takes one step
outside the timing (numba compilation or cache load, first allocations), then times `steps` steps `repeats`
times:

    seconds per particle-step = wall seconds of the step loop / (particles x steps)     (median of repeats)

It also records the engine's time step in units of dx (dt c / dx at c = 1): at fixed dx a larger h takes
longer steps, so the cost of reaching a given time is (seconds per particle-step) / (dt / dx).
Timings are this machine's, under whatever load it carries: the load average is stored beside them.

The density-tolerance probe (`tolerance_probe_rows`) times one configuration with variable h at each
physics.density_tolerance of config accuracy_cost.density_tolerance; the scene's pulse moves the particles, so
h changes and the iteration runs. It also records the largest number of density evaluations a particle took
in each timed step, averaged over the steps (the `density_iterations` of a run's history).
"""
from __future__ import annotations

import os
import statistics
import time

import numba

from ..sim.engine import Engine
from ..sim.scene import apply_overrides, build_scene, read_scene_yaml
from .treatment import overrides


def probe_scene(scene_file, kernel, h_over_dx, stress, n, sets=()):
    """The scene config of one probe: `scene_file` on an n x n lattice of unit spacing 1/n, with the further
    `--set` assignments `sets`."""
    cfg = read_scene_yaml(scene_file)
    return apply_overrides(cfg, [f"kernel={kernel}", f"h_fact={h_over_dx}", *overrides(stress),
                                 "box.lo=[-0.5, -0.5]", "box.hi=[0.5, 0.5]", "box.boundary=[periodic, periodic]",
                                 f"particles.lattice=[{n}, {n}]", *sets])


def probe(scene_file, kernel, h_over_dx, stress, n=32, steps=10, repeats=3, sets=()) -> dict:
    """Measured cost of one (kernel, h/dx, stress) on the engine (see module doc)."""
    scene = build_scene(probe_scene(scene_file, kernel, h_over_dx, stress, n, sets))
    engine = Engine(scene.state, scene.box, scene.physics)
    engine.step()
    runs, evaluations = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            engine.step()
            evaluations.append(engine.rates.density_iterations)
        runs.append((time.perf_counter() - t0) / (scene.state.n * steps))
    return {"kernel": kernel, "h_over_dx": float(h_over_dx), "stress": stress, "particles": int(scene.state.n),
            "steps": steps, "repeats": repeats, "neighbours": float(engine.rates.neighbours),
            "seconds_per_particle_step": statistics.median(runs), "runs": runs,
            "density_iterations": statistics.mean(evaluations),
            "dt_over_dx": float(engine.dt * n), "threads": numba.get_num_threads(),
            "load_average": list(os.getloadavg())}


def probe_rows(spec: dict, stress: str) -> list[dict]:
    """Every (kernel, h/dx) of the config section `accuracy_cost.probe` for one stress treatment."""
    return [probe(spec["scene"], kernel, h, stress, spec["lattice"], spec["steps"], spec["repeats"])
            for kernel in spec["kernels"] for h in spec["h_over_dx"]]


def tolerance_probe_rows(atlas: dict) -> list[dict]:
    """The probe of accuracy_cost.density_tolerance's (kernel, h/dx, stress) with variable h at each tolerance,
    on accuracy_cost.probe's scene, lattice, steps and repeats."""
    spec, section = atlas["density_tolerance"], atlas["probe"]
    return [{**probe(section["scene"], spec["kernel"], spec["h_over_dx"], spec["stress"], section["lattice"],
                     section["steps"], section["repeats"],
                     ["variable_h=true", f"physics.density_tolerance={float(tolerance)!r}"]),
             "density_tolerance": float(tolerance)}
            for tolerance in spec["tolerances"]]
