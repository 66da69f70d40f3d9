"""The same answer on any number of threads: `spmrepro simulate --threads 1` and
`--threads 2` write bit-identical arrays.

Each run is a fresh process with NUMBA_NUM_THREADS=2, so two threads exist even on a one-core machine.
The scene has everything that sums over pairs: shocks (second-order limiter), cleaning, the energy
equation, the xi term, walls and periodic images.
"""
import json
import os
import subprocess
import sys

import numpy as np
import yaml

SCENE = {
    "name": "threads",
    "box": {"lo": [-0.5, -0.5], "hi": [0.5, 0.5], "boundary": ["wall", "periodic"]},
    "particles": {"lattice": [24, 20]},
    "physics": {"eos": {"kind": "adiabatic", "gamma": 1.4}, "stress": "riemann", "xi": 0.5,
                "cleaning": {"sigma": 0.3}},
    "initial": {"density": 1.0, "pressure": 1.0, "magnetic_field": {"B": [3.0, 1.0]},
                "pressure_disc": {"radius": 0.2, "pressure": 20.0}},
    "run": {"t_end": 1.0, "max_steps": 10, "checkpoint_every": 5},
}


def run(tmp_path, threads):
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(SCENE))
    out = tmp_path / f"threads-{threads}"
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    subprocess.run([sys.executable, "-c", "from spmrepro.cli import main; main()", "simulate", str(scene), "-o", str(out),
                    "--threads", str(threads), "--no-progress"], env=env, check=True, capture_output=True)
    return out


def arrays(path):
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def test_one_and_two_threads_write_identical_files(tmp_path):
    one, two = run(tmp_path, 1), run(tmp_path, 2)
    for name in ("snapshot.npz", "checkpoint.npz"):
        a, b = arrays(one / name), arrays(two / name)
        assert a.keys() == b.keys()
        different = [k for k in a if a[k].dtype != b[k].dtype or a[k].tobytes() != b[k].tobytes()]
        assert not different, f"{name}: {different} differ between 1 and 2 threads"
    s1, s2 = (json.loads((d / "summary.json").read_text()) for d in (one, two))
    for s in (s1, s2):
        s.pop("wall_seconds_this_process")
        s.pop("cpu_seconds_this_process")      # measured costs, not results
        s.pop("step_seconds_this_process")
    assert s1 == s2
