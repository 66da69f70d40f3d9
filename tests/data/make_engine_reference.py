"""Write tests/data/engine_reference.npz: small scenes stepped by a fixed reference engine, on one thread.

Made by running this script at main commit 4ffa97f ("scene: one missing-key/default rule for numbers and
vectors"), whose pair loop is one hand-written loop rather than assembled from effects, on one thread:

    git worktree add /tmp/ref 4ffa97f && cd /tmp/ref && NUMBA_NUM_THREADS=1 python tests/data/make_engine_reference.py

tests/data/experiment_reference.npz holds the four experiment scenes of config/scenes (isolated wave,
colliding flows, hydrostatic, blast wave) at 16-32 particles a side, on lattices (that commit has no
settled particles), made the same way at main commit 18ec754 ("scene: piecewise left/right states, a
Gaussian pulse, ..."), which has the hand-written pair loop and a scene parser that reads their keys:

    git worktree add /tmp/ref2 18ec754 && cd /tmp/ref2 && cp .../tests/data/make_engine_reference.py tests/data/ \
        && NUMBA_NUM_THREADS=1 python tests/data/make_engine_reference.py --experiments

The scenes with walls and a magnetic field (riemann-first-order-walls, artificial-blast-walls and the
hydrostatic experiment) are stepped again from their stored initial states with mirror ghosts that carry
the MHD state's mirror parity (tangential B and psi reversed, physics §9), by the code of the commit that
introduced it, on one thread:

    NUMBA_NUM_THREADS=1 python tests/data/make_engine_reference.py --restep riemann-first-order-walls \
        artificial-blast-walls hydrostatic

The scenes with the riemann stress (gspm-blast, riemann-isothermal-xi-paper, riemann-first-order-walls,
riemann-hydro-adiabatic, riemann-mhd-zero-field and the blast-wave, colliding-flows and hydrostatic
experiments) are stepped again the same way by the code of the commit that gave the Riemann solver its
second-order start and its two-rarefaction start (physics §6.4). Against the hand-written engine's arrays
they differ by at most 8e-7 of an array's largest magnitude (the start taken as the answer within 1e-2 of
both pressures, error below 1.4e-7 of P*), except colliding-flows at 1.7e-2: there the receding flows at the
periodic boundary are a strong rarefaction whose P* the hand-written engine left unconverged after 5 updates
from the floored acoustic start; the stepped arrays equal those of 60 updates bit for bit.

tests/test_sim_regression.py builds each stored scene with the current code, starts it from the stored initial
state, takes the same number of steps and compares every array. Each scene is 16^2 particles and
STEPS steps, so that shocks, walls, the second-order limiter and the density iteration are all exercised.
"""
from __future__ import annotations

import copy
import json
import sys
from pathlib import Path

import numpy as np

from spmrepro.sim.engine import Engine
from spmrepro.sim.scene import build_scene

STEPS = 8
BASE = {
    "kernel": "truncated-gaussian",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["periodic", "periodic"]},
    "particles": {"lattice": [16, 16]},
    "run": {"t_end": 1.0},
}


def scene(name, physics, initial, **top):
    cfg = copy.deepcopy(BASE)
    cfg.update(name=name, physics=physics, initial=initial, **top)
    return cfg


BLAST = {"density": 1.0, "pressure": 1.0, "pressure_disc": {"radius": 0.2, "pressure": 10.0}}
WAVE = {"density": 1.0, "plane_wave": {"amplitude": 0.05, "wavevector": [1, 2]}}
ADIABATIC = {"kind": "adiabatic", "gamma": 1.4}
SCENES = [
    # the full GSPM step (the benchmark's physics) with an oblique field
    scene("gspm-blast", {"eos": ADIABATIC, "dissipation": "riemann", "xi": 1.0, "cleaning": {"sigma": 0.3}},
          dict(BLAST, magnetic_field={"B": [3.0, 1.5]})),
    scene("riemann-isothermal-xi-paper", {"dissipation": "riemann", "xi": 0.5, "xi_form": "paper"},
          dict(WAVE, magnetic_field={"beta": 0.1})),
    scene("riemann-first-order-walls", {"eos": ADIABATIC, "dissipation": "riemann", "second_order": False,
                                         "xi": 0.5, "cleaning": {"sigma": 0.3}},
          dict(BLAST, magnetic_field={"B": [0.0, 2.0]}),
          box={"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]}),
    scene("artificial-blast-walls", {"eos": ADIABATIC, "dissipation": "artificial", "xi": 0.0,
                                      "alpha": [1.0, 0.5, 0.7]},
          dict(BLAST, magnetic_field={"B": [2.0, 1.0]}),
          box={"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "wall"]}),
    scene("artificial-isothermal-fixed-h", {"dissipation": "artificial", "xi": 1.0},
          dict(WAVE, magnetic_field={"B": [1.0, 0.0]}), variable_h=False),
    scene("central-adiabatic-cleaning", {"eos": ADIABATIC, "dissipation": "central", "xi": 0.0,
                                          "cleaning": {"sigma": 0.5}},
          dict(BLAST, magnetic_field={"B": [1.0, 1.0]})),
    scene("central-hydro-gravity-drag", {"dissipation": "central", "gravity": {"g0": 2.0, "scale": 0.3},
                                          "drag": 0.01},
          dict(WAVE), box={"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]}),
    scene("riemann-hydro-adiabatic", {"eos": ADIABATIC, "dissipation": "riemann"}, dict(BLAST)),
    scene("central-hydro-isothermal", {"dissipation": "central"}, dict(WAVE), kernel="quintic"),
    scene("riemann-mhd-zero-field", {"eos": ADIABATIC, "dissipation": "riemann", "cleaning": {"sigma": 0.3}},
          dict(BLAST, magnetic_field={"B": [0.0, 0.0]})),
]
# the experiment scenes as configured (config/scenes/*.yaml), small: particles on a lattice, beta at P = 1
EXPERIMENTS = [
    {"name": "isolated-wave", "kernel": "truncated-gaussian", "h_fact": 1.2, "variable_h": False,
     "box": {"lo": [-0.16, -0.04], "hi": [0.16, 0.04], "boundary": ["periodic", "periodic"]},
     "particles": {"lattice": [32, 8]},
     "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}, "dissipation": "central", "xi": 1.0},
     "initial": {"density": 1.0, "magnetic_field": {"beta": 0.1}, "pulse": {"amplitude": 0.01, "width_h": 3}},
     "run": {"t_end": 0.6}},
    {"name": "colliding-flows", "kernel": "truncated-gaussian", "h_fact": 1.2,
     "box": {"lo": [-0.16, -0.04], "hi": [0.16, 0.04], "boundary": ["periodic", "periodic"]},
     "particles": {"lattice": [32, 8]},
     "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}, "dissipation": "riemann", "xi": 1.0,
                 "cleaning": {"sigma": 0.3}},
     "initial": {"density": 1.0, "magnetic_field": {"beta": 0.1}, "left": {"velocity": [3.75, 0.0]},
                 "right": {"velocity": [-3.75, 0.0]}},
     "run": {"t_end": 0.2}},
    {"name": "hydrostatic", "kernel": "truncated-gaussian", "h_fact": 1.2,
     "box": {"lo": [-2.0, -0.25], "hi": [2.0, 0.25], "boundary": ["wall", "periodic"]},
     "particles": {"lattice": [32, 4]},
     "physics": {"eos": {"kind": "isothermal", "sound_speed": 1.0}, "dissipation": "riemann", "xi": 1.0,
                 "cleaning": {"sigma": 0.3}, "gravity": {"g0": 2.0, "scale": 1.0}, "drag": 0.005},
     "initial": {"density": 0.48201379003790845, "magnetic_field": {"beta": 0.1}},
     "run": {"t_end": 100.0}},
    {"name": "blast-wave", "kernel": "truncated-gaussian", "h_fact": 1.2,
     "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["periodic", "periodic"]},
     "particles": {"lattice": [24, 24]},
     "physics": {"eos": {"kind": "adiabatic", "gamma": 1.4}, "dissipation": "riemann", "xi": 1.0,
                 "cleaning": {"sigma": 0.3}},
     "initial": {"density": 1.0, "pressure": 1.0, "magnetic_field": {"beta": 0.02},
                 "pressure_disc": {"radius": 0.125, "pressure": 100.0}},
     "run": {"t_end": 0.03}},
]
STATE = ("x", "v", "b", "u", "psi", "rho", "h", "omega", "m")
RATES = ("dv", "db", "du", "dpsi", "div_B", "div_v", "vsig")


def restep(names):
    """Step the named stored scenes again from their stored initial states with this code (as
    tests/test_sim_regression.py does) and replace their final states, rates and time steps."""
    from spmrepro.sim.state import State

    paths = (Path(__file__).with_name("engine_reference.npz"), Path(__file__).with_name("experiment_reference.npz"))
    stored = set()
    for path in paths:
        with np.load(path) as data:
            stored |= {k.split("/")[0] for k in data.files}
    unknown = [name for name in names if name not in stored]
    if unknown or not names:
        sys.exit(f"make_engine_reference: --restep: no stored scene named {', '.join(unknown) or '(none given)'}; "
                 f"stored: {', '.join(sorted(stored))}")
    for path in paths:
        with np.load(path) as data:
            arrays = {k: data[k] for k in data.files}
        for name in names:
            if f"{name}/scene" not in arrays:
                continue
            cfg = json.loads(str(arrays[f"{name}/scene"]))
            cfg["physics"]["stress"] = cfg["physics"].pop("dissipation")
            scene = build_scene(cfg)
            initial = {k: arrays[f"{name}/initial_{k}"].copy() for k in STATE}
            eng = Engine(State(**initial), scene.box, scene.physics)
            arrays[f"{name}/dt"] = np.array([eng.step() for _ in range(STEPS)])
            for k in STATE:
                arrays[f"{name}/final_{k}"] = getattr(eng.state, k)
            for k in RATES:
                if getattr(eng.rates, k) is not None:  # an array the effect set does not have stays the stored zeros
                    arrays[f"{name}/rates_{k}"] = getattr(eng.rates, k)
        np.savez_compressed(path, **arrays)


def main():
    if "--restep" in sys.argv:
        restep(sys.argv[sys.argv.index("--restep") + 1:])
        return
    experiments = "--experiments" in sys.argv
    arrays = {}
    for cfg in EXPERIMENTS if experiments else SCENES:
        s = build_scene(copy.deepcopy(cfg))
        # a disturbed start: the lattice is an equilibrium, so displace it (fixed seed) to make every term act
        rng = np.random.default_rng(len(arrays))
        dx = min(np.subtract(cfg["box"]["hi"], cfg["box"]["lo"]) / cfg["particles"]["lattice"])
        s.state.x += 0.05 * dx * rng.standard_normal(s.state.x.shape)
        s.box.wrap(s.state.x)
        s.state.v += 0.02 * rng.standard_normal(s.state.v.shape)
        name = cfg["name"]
        arrays[f"{name}/scene"] = np.array(json.dumps(cfg))
        for k in STATE:
            arrays[f"{name}/initial_{k}"] = getattr(s.state, k).copy()
        eng = Engine(s.state, s.box, s.physics)
        dts = [eng.step() for _ in range(STEPS)]
        arrays[f"{name}/dt"] = np.array(dts)
        for k in STATE:
            arrays[f"{name}/final_{k}"] = getattr(eng.state, k)
        for k in RATES:
            arrays[f"{name}/rates_{k}"] = getattr(eng.rates, k)
    name = "experiment_reference.npz" if experiments else "engine_reference.npz"
    np.savez_compressed(Path(__file__).with_name(name), **arrays)


if __name__ == "__main__":
    main()
