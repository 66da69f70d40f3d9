"""Engine throughput: particle-updates per second for the full GSPM step (issue 4 benchmark).

Periodic 2D MHD box (the TP12 blast set-up of config/scenes/periodic-box.yaml: adiabatic gamma = 1.4,
B_HL = 10 along x, P = 100 inside r < 0.125), truncated Gaussian with h = 1.2 dx (~44 neighbours),
`riemann` stress with second-order reconstruction, cleaning, variable h, xi = 1.
updates/s = particles x steps / wall seconds of the step loop (engine set-up and numba compilation
excluded); the median of REPEATS runs per (resolution, threads). Compile time is measured separately in
a fresh process with an empty numba cache (NUMBA_CACHE_DIR pointed at a temporary directory).

Usage: python bench/engine.py [--sizes 64 128 256] [--threads 1 2] [--repeats 3] [--updates 1e6]
Prints a table and writes bench/results/engine.json.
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
SCENE = ROOT / "config" / "scenes" / "periodic-box.yaml"
RESULTS = ROOT / "bench" / "results" / "engine.json"


def build(n: int):
    from spmrepro.sim.engine import Engine
    from spmrepro.sim.scene import build_scene

    cfg = yaml.safe_load(SCENE.read_text())
    cfg["particles"]["lattice"] = [n, n]
    scene = build_scene(cfg)
    return Engine(scene.state, scene.box, scene.physics)


def throughput(n: int, threads: int, updates: float) -> tuple[float, int]:
    numba.set_num_threads(threads)
    engine = build(n)
    engine.step()  # first step outside the timing (allocations, page faults)
    steps = max(3, int(round(updates / (n * n))))
    t0 = time.perf_counter()
    for _ in range(steps):
        engine.step()
    wall = time.perf_counter() - t0
    return n * n * steps / wall, steps


def compile_seconds() -> float:
    """Wall time of the first Engine + step at 16^2 in a fresh process with an empty numba cache."""
    code = ("import time; t=time.perf_counter(); import sys; sys.path.insert(0, %r); "
            "from bench.engine import build; e=build(16); e.step(); print(time.perf_counter()-t)") % str(ROOT)
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[64, 128, 256])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--updates", type=float, default=1e6, help="particle-updates per timed run")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args(argv)

    compile_s = compile_seconds()
    build(16).step()  # warm this process (loads the cache)
    rows = []
    for n in args.sizes:
        for threads in args.threads:
            runs = [throughput(n, threads, args.updates) for _ in range(args.repeats)]
            rates = [r for r, _ in runs]
            rows.append({"n": n, "particles": n * n, "threads": threads, "steps": runs[0][1],
                         "updates_per_s_median": statistics.median(rates), "updates_per_s_runs": rates})
    load = os.getloadavg()
    print(f"compile (cold cache, first Engine + step): {compile_s:.1f} s; load average at end {load[0]:.2f}")
    print(f"{'particles':>10} {'threads':>7} {'steps':>6} {'updates/s (median)':>19} {'per thread':>11}")
    for r in rows:
        print(f"{r['particles']:>10} {r['threads']:>7} {r['steps']:>6} {r['updates_per_s_median']:>19.3e} "
              f"{r['updates_per_s_median'] / r['threads']:>11.3e}")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps({
        "benchmark": "engine full GSPM step (riemann, second order, cleaning, adiabatic, variable h)",
        "scene": str(SCENE.relative_to(ROOT)),
        "kernel": "truncated-gaussian", "h_fact": 1.2,
        "compile_seconds_cold_cache": compile_s,
        "repeats": args.repeats,
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine(),
                    "load_average_at_end": load},
        "numba": numba.__version__,
        "rows": rows,
    }, indent=2) + "\n")


if __name__ == "__main__":
    main()
