"""The same answer whether numba compiled the engine in this process or loaded it from its disk cache.

A first process steps a scene with an empty numba cache and an empty pair-loop directory (it compiles
everything and fills both); a second steps the same scene with both filled (it compiles nothing). Their
arrays must agree bit for bit. numba compiles a prange body twice, alone and again inside its caller;
the compiling process runs the first, the cache keeps the second, and with fastmath LLVM may fuse
different multiply-adds in the two, so the two processes would differ at 1e-16
(docs/explanation/determinism.md). The density solve is therefore compiled without fastmath. The pair
loops keep fastmath, and a set missing from the cache is compiled in a child process and every process
loads it (sim/pairloop.py), which the test checks too: a loop whose two copies round differently
cannot split the processes.

The scene has the cheapest effect set (central stress, hydrodynamics, isothermal: little to compile) with
variable h, colliding streams and particles displaced off the lattice, so distances are generic (the GSPM
benchmark scene on its exact 32^2 lattice can give the same bits both ways even when the copies differ).
"""
import os
import subprocess
import sys

import numpy as np
import pytest

SCENE = {
    "name": "cache",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]},
    "particles": {"lattice": [24, 12]},
    "physics": {"stress": "central"},
    "initial": {"density": 1.0, "left": {"velocity": [1.0, 0.0]}, "right": {"velocity": [-1.0, 0.0]}},
    "run": {"t_end": 1.0},
}
STEPS = 10

RUN = f"""
import sys
import numpy as np
from spmrepro.sim.engine import Engine
from spmrepro.sim.scene import build_scene

scene = build_scene({SCENE!r})
s = scene.state
s.x += np.random.default_rng(1).uniform(-0.01, 0.01, s.x.shape)  # 0.25 of the spacing
engine = Engine(s, scene.box, scene.physics)
for _ in range({STEPS}):
    engine.step()
rates = {{"rate_" + k: getattr(engine.rates, k) for k in ("dv", "div_v", "vsig")}}
functions = [getattr(engine._loop, name) for name in engine._loop.SIGNATURES]
loaded = all(sum(f.stats.cache_hits.values()) == 1 and not f.stats.cache_misses for f in functions)
np.savez(sys.argv[1], **s.arrays(), **rates, t=s.t, pair_loop_loaded_from_cache=loaded)
"""


def step(tmp_path, name):
    """The scene's arrays after STEPS steps, from a fresh process whose numba cache and pair-loop
    directory are tmp_path's own."""
    out = tmp_path / f"{name}.npz"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba-cache"),
               SPMREPRO_PAIRLOOP_DIR=str(tmp_path / "pairloops"))
    done = subprocess.run([sys.executable, "-c", RUN, str(out)], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.slow  # ~50 s: the first process compiles the engine
def test_compiling_and_cache_loading_processes_give_identical_arrays(tmp_path):
    compiled = step(tmp_path, "compiled")
    assert any((tmp_path / "numba-cache").rglob("*.nbc")), "the first process left no numba cache to load"
    # the pair loop was compiled in a child process: the first process too runs the cache's copy
    assert compiled["pair_loop_loaded_from_cache"], "the compiling process runs a pair loop it compiled itself"
    loaded = step(tmp_path, "loaded")
    assert compiled.keys() == loaded.keys()
    different = [k for k in compiled if compiled[k].tobytes() != loaded[k].tobytes()]
    assert not different, f"{different} differ between the compiling and the cache-loading process"
