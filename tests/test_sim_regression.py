"""No change in results: small scenes stepped by the current engine against arrays stored from a reference
engine whose pair loop is written by hand, not assembled from effects (tests/data/make_engine_reference.py
says how and at which commits they were made): scenes that cover every effect set, and the four experiment
scenes at small size.

Tolerance: 1e-12 of each array's largest magnitude. Reordered sums (the fixed half-pair blocks, terms
grouped per effect) change results at round-off, ~1e-16 per operation; over 8 steps of a 256-particle
scene with shocks that stays many orders below 1e-12, while any changed term (a sign, a factor, a
missing pair) moves results at 1e-3 or more.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from spmrepro.sim.engine import Engine
from spmrepro.sim.scene import build_scene
from spmrepro.sim.state import State

DATA = Path(__file__).parent / "data"
REFERENCES = (DATA / "engine_reference.npz", DATA / "experiment_reference.npz")
STEPS = 8
RTOL = 1e-12


def _names(path):
    with np.load(path) as data:
        return sorted({k.split("/")[0] for k in data.files})


CASES = [(path, name) for path in REFERENCES for name in _names(path)]


@pytest.fixture(scope="module")
def reference():
    out = {}
    for path in REFERENCES:
        with np.load(path) as data:
            out[path] = {k: data[k] for k in data.files}
    return out


def close(new, old):
    """Largest difference relative to the array's scale; an array the effect set does not have (None)
    must be zero in the reference."""
    if new is None:
        return float(np.abs(old).max())
    scale = max(float(np.abs(old).max()), 1e-300)
    return float(np.abs(np.asarray(new) - old).max()) / scale


@pytest.mark.parametrize("path, name", CASES, ids=[name for _, name in CASES])
def test_engine_reproduces_the_reference_results(reference, path, name):
    ref = {k.split("/", 1)[1]: v for k, v in reference[path].items() if k.startswith(name + "/")}
    cfg = json.loads(str(ref["scene"]))
    cfg["physics"]["stress"] = cfg["physics"].pop("dissipation")  # the stored scenes use the reference engine's key name
    cfg["physics"].setdefault("density_tolerance", 1e-4)  # the reference engine's fixed h-iteration tolerance
    scene = build_scene(cfg)
    initial = {k[len("initial_"):]: v.copy() for k, v in ref.items() if k.startswith("initial_")}
    engine = Engine(State(**initial), scene.box, scene.physics)
    dts = [engine.step() for _ in range(STEPS)]
    assert close(dts, ref["dt"]) < RTOL
    errors = {k: close(getattr(engine.state, k), ref[f"final_{k}"]) for k in initial}
    errors.update({k: close(getattr(engine.rates, k), ref[f"rates_{k}"])
                   for k in ("dv", "db", "du", "dpsi", "div_B", "div_v", "vsig")})
    assert max(errors.values()) < RTOL, errors
