"""Peak memory of the engine per particle, for a benchmark scene.

In a fresh process: import, run a 16^2 engine step (loads the compiled code), read the resident set
(VmRSS: the interpreter's and numba's baseline); then build the scene at N = n^2, take STEPS steps and
read the peak resident set (VmHWM). bytes/particle = (peak - baseline) / N: everything the run holds and
allocates per particle (state, ghosts, neighbour rows and kernel slopes, the pair table, rates, the
half-pair accumulator, numpy temporaries).

At 2 steps the particles still sit on the lattice and every neighbour row is as long as the mean; as
the blast runs, the rows beside the shock grow to ~2.5x the mean (h jumps there, and the gather-and-scatter
criterion takes the larger h), so the default also measures after 300 steps, where a real run's peak is.

Usage: python bench/memory.py [--scene gspm-blast] [--n 512] [--threads 2] [--steps 2 300]
Prints one line per step count and writes bench/results/memory.json (a list, one entry per step count).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results" / "memory.json"

CHILD = """
import sys
sys.path.insert(0, {root!r})
import numba
numba.set_num_threads({threads})
from bench.engine import build

def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key + ":"):
            return int(line.split()[1]) * 1024

build({scene!r}, 16).step()
baseline = status("VmRSS")
engine = build({scene!r}, {n})
for _ in range({steps}):
    engine.step()
print(baseline, status("VmHWM"), engine.state.n, engine.rates.neighbours)
"""


def measure(scene: str, n: int, threads: int, steps: int) -> dict:
    code = CHILD.format(root=str(ROOT), scene=scene, n=n, threads=threads, steps=steps)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=dict(os.environ, NUMBA_NUM_THREADS=str(max(threads, 1))))
    baseline, peak, particles, neighbours = out.stdout.split()
    baseline, peak, particles = int(baseline), int(peak), int(particles)
    return {"scene": scene, "n": n, "particles": particles, "threads": threads, "steps": steps,
            "mean_neighbours": float(neighbours), "baseline_bytes": baseline, "peak_bytes": peak,
            "bytes_per_particle": (peak - baseline) / particles}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="gspm-blast")
    parser.add_argument("--n", type=int, default=512)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--steps", type=int, nargs="+", default=[2, 300])
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    rows = []
    for steps in args.steps:
        r = measure(args.scene, args.n, args.threads, steps)
        print(f"{r['scene']} {r['particles']} particles, {r['threads']} threads, {steps} steps: peak "
              f"{r['peak_bytes'] / 2**20:.0f} MiB, baseline {r['baseline_bytes'] / 2**20:.0f} MiB, "
              f"{r['bytes_per_particle']:.0f} bytes/particle above it", flush=True)
        rows.append(r)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
