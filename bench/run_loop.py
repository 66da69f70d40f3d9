"""What a pipeline run pays per step beyond the engine's step: the run loop's rate against the step's.

`spmrepro simulate` runs `run.run_scene`, whose loop adds to every `Engine.step` the history's diagnostics
row, the guards, the clumping check every CLUMP_EVERY steps and the checkpoints. This benchmark times, on
the benchmark scene (bench/scenes/gspm-blast.yaml, 256^2), the step loop alone (as bench/engine.py) and the
run loop (summary["step_seconds_this_session"] of run_scene), alternately, STEPS steps each, and prints the
medians and their ratio. --root runs another checkout's spmrepro (e.g. a `git archive` of an older commit)
with this script, for a before/after comparison.

Usage: python bench/run_loop.py [--root DIR] [--threads 1 2] [--repeats 3] [--steps 40] [--output FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCENE = HERE / "scenes" / "gspm-blast.yaml"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=HERE.parent, help="the checkout whose spmrepro runs")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--n", type=int, default=256)
    parser.add_argument("--output", type=Path, default=None, help="also write the results here (JSON)")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(args.root.resolve()))
    import numba
    import yaml

    from spmrepro.sim.engine import Engine
    from spmrepro.sim.run import run_scene
    from spmrepro.sim.scene import build_scene

    cfg = yaml.safe_load(SCENE.read_text())
    cfg["particles"]["lattice"] = [args.n, args.n]
    cfg["run"]["max_steps"] = args.steps
    particles = args.n * args.n

    def step_rate():
        s = build_scene(cfg)
        engine = Engine(s.state, s.box, s.physics)
        engine.step()
        t0 = time.perf_counter()
        for _ in range(args.steps):
            engine.step()
        return particles * args.steps / (time.perf_counter() - t0)

    def run_rate():
        with tempfile.TemporaryDirectory() as out:
            summary = run_scene(build_scene(cfg), Path(out), progress=False)
        return particles * summary["steps"] / summary["step_seconds_this_session"]

    rows = []
    for threads in args.threads:
        numba.set_num_threads(threads)
        step_rate(), run_rate()  # warm: caches loaded, pages touched
        steps, runs = [], []
        for _ in range(args.repeats):
            steps.append(step_rate())
            runs.append(run_rate())
        rows.append({"threads": threads, "step_loop_updates_per_s": steps, "run_loop_updates_per_s": runs,
                     "step_median": statistics.median(steps), "run_median": statistics.median(runs),
                     "load_average": os.getloadavg()[0]})
    print(f"root {args.root}: {args.n}^2 bench scene, {args.steps} steps, median of {args.repeats}")
    print(f"{'threads':>7} {'step loop /s':>13} {'run loop /s':>12} {'run/step':>9} {'load':>5}")
    for r in rows:
        print(f"{r['threads']:>7} {r['step_median']:>13.3e} {r['run_median']:>12.3e} "
              f"{r['run_median'] / r['step_median']:>9.3f} {r['load_average']:>5.1f}")
    if args.output is not None:
        args.output.write_text(json.dumps({"root": str(args.root), "n": args.n, "steps": args.steps,
                                           "repeats": args.repeats, "rows": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
