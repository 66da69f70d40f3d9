"""Engine throughput: particle-updates per second of a full step, per benchmark scene.

Scenes (bench/scenes/, fixed; not development scenes):
  gspm-blast     the full GSPM step: TP12 blast in a periodic box, adiabatic gamma = 1.4, B_HL = 10,
                 riemann stress, second order, cleaning, xi = 1, variable h, ~44 neighbours
  hydro-central  the cheapest effect set: isothermal hydrodynamics, central stress, a sound wave
updates/s = particles x steps / wall seconds of the step loop (engine set-up and numba compilation
excluded); the median of REPEATS runs per (scene, resolution, threads). Compile time is measured per
scene in a fresh process with an empty numba cache and an empty pair-loop directory: the pair loop of
its effect set alone (sim/pairloop.py), and everything (the first Engine and step at 16^2).

Usage: python bench/engine.py [--scenes gspm-blast hydro-central] [--sizes 64 128 256] [--threads 1 2]
                              [--repeats 3] [--updates 1e6]
Prints a table (with the load average, the machine is shared) and writes bench/results/engine.json.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "bench" / "scenes"
RESULTS = ROOT / "bench" / "results" / "engine.json"


def build(scene: str, n: int):
    from spmrepro.sim.engine import Engine
    from spmrepro.sim.scene import build_scene

    cfg = yaml.safe_load((SCENES / f"{scene}.yaml").read_text())
    cfg["particles"]["lattice"] = [n, n]
    s = build_scene(cfg)
    return Engine(s.state, s.box, s.physics)


def throughput(scene: str, n: int, threads: int, updates: float) -> tuple[float, int]:
    numba.set_num_threads(threads)
    engine = build(scene, n)
    engine.step()  # first step outside the timing (allocations, page faults)
    steps = max(3, int(round(updates / (n * n))))
    t0 = time.perf_counter()
    for _ in range(steps):
        engine.step()
    wall = time.perf_counter() - t0
    return n * n * steps / wall, steps


COMPILE = """
import sys, time
sys.path.insert(0, {root!r})
t0 = time.perf_counter()
import yaml
from spmrepro.sim.pairloop import pair_loop
from spmrepro.sim.scene import build_scene
cfg = yaml.safe_load(open({scene!r}).read())
cfg["particles"]["lattice"] = [16, 16]
s = build_scene(cfg)
t1 = time.perf_counter()
pair_loop(s.physics.effects)
t2 = time.perf_counter()
from spmrepro.sim.engine import Engine
Engine(s.state, s.box, s.physics).step()
print(t2 - t1, time.perf_counter() - t0)
"""


def compile_seconds(scene: str) -> tuple[float, float]:
    """(pair loop of the scene's effect set, everything) in a fresh process with empty caches."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(cache) / "numba"),
                   SPMREPRO_PAIRLOOP_DIR=str(Path(cache) / "pairloops"))
        code = COMPILE.format(root=str(ROOT), scene=str(SCENES / f"{scene}.yaml"))
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    loop, total = map(float, out.stdout.split())
    return loop, total


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+", default=["gspm-blast", "hydro-central"])
    parser.add_argument("--sizes", type=int, nargs="+", default=[64, 128, 256])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--updates", type=float, default=1e6, help="particle-updates per timed run")
    parser.add_argument("--no-compile", action="store_true", help="skip the cold-compile measurement")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args(argv)

    compile_s = {} if args.no_compile else {scene: compile_seconds(scene) for scene in args.scenes}
    rows = []
    for scene in args.scenes:
        build(scene, 16).step()  # warm this process (loads the caches)
        for n in args.sizes:
            for threads in args.threads:
                load0 = os.getloadavg()[0]
                runs = [throughput(scene, n, threads, args.updates) for _ in range(args.repeats)]
                rates = [r for r, _ in runs]
                rows.append({"scene": scene, "n": n, "particles": n * n, "threads": threads, "steps": runs[0][1],
                             "updates_per_s_median": statistics.median(rates), "updates_per_s_runs": rates,
                             "load_average": [load0, os.getloadavg()[0]]})
    for scene, (loop, total) in compile_s.items():
        print(f"{scene}: cold compile of its pair loop {loop:.1f} s, of everything (first Engine + step) {total:.1f} s")
    print(f"{'scene':>14} {'particles':>10} {'threads':>7} {'steps':>6} {'updates/s (median)':>19} {'load':>10}")
    for r in rows:
        print(f"{r['scene']:>14} {r['particles']:>10} {r['threads']:>7} {r['steps']:>6} "
              f"{r['updates_per_s_median']:>19.3e} {r['load_average'][0]:>4.1f}-{r['load_average'][1]:<4.1f}")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({
        "benchmark": "engine step per benchmark scene (bench/scenes)",
        "compile_seconds_cold_cache": {s: {"pair_loop": c[0], "everything": c[1]} for s, c in compile_s.items()},
        "repeats": args.repeats,
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine()},
        "numba": numba.__version__,
        "rows": rows,
    }, indent=2) + "\n")


if __name__ == "__main__":
    main()
