"""What a pipeline run pays per step beyond the engine's step: the run loop's extras, timed one by one.

`spmrepro simulate` runs `run.run_scene`, whose loop adds to every `Engine.step` the history's diagnostics
row (`Engine.diagnostics`) and, every CLUMP_EVERY steps, the tensile-instability check
(`guards.check_clumping`). On the benchmark scene (bench/scenes/gspm-blast.yaml, 256^2), after WARM steps,
this benchmark times the step, the diagnostics and the clumping check on the same state, REPEATS times
each in turn, and prints their medians and the extras' share of a step:
    extras per step = diagnostics + clumping check / CLUMP_EVERY.
Timing the parts on one state resolves what the difference of two end-to-end rates cannot on a machine
whose speed swings by 10-20 % from one minute to the next.

--root runs another checkout's spmrepro (e.g. a `git archive` of an older commit) with this script, to
compare two revisions; where that checkout's clumping check has the signature
check_clumping(state, box, h_fact), that one is called.

Usage: python bench/run_loop.py [--root DIR] [--threads 1 2] [--repeats 11] [--n 256] [--output FILE]
"""
from __future__ import annotations

import argparse
import inspect
import json
import os
import statistics
import sys
import time
from pathlib import Path

from against import positive

HERE = Path(__file__).resolve().parent
SCENE = HERE / "scenes" / "gspm-blast.yaml"
WARM = 5


def seconds(call) -> float:
    t0 = time.perf_counter()
    call()
    return time.perf_counter() - t0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=HERE.parent, help="the checkout whose spmrepro runs")
    parser.add_argument("--threads", type=positive, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=positive, default=11)
    parser.add_argument("--n", type=positive, default=256)
    parser.add_argument("--output", type=Path, default=None, help="also write the results here (JSON)")
    args = parser.parse_args(argv)
    if not (args.root / "spmrepro" / "sim" / "engine.py").is_file():
        parser.error(f"--root: {args.root} holds no spmrepro checkout (no spmrepro/sim/engine.py)")
    sys.path.insert(0, str(args.root.resolve()))
    import numba
    import yaml

    if max(args.threads) > numba.config.NUMBA_NUM_THREADS:
        parser.error(f"--threads: at most {numba.config.NUMBA_NUM_THREADS} on this machine, got {max(args.threads)}")

    from spmrepro.sim import guards
    from spmrepro.sim.engine import Engine
    from spmrepro.sim.run import CLUMP_EVERY
    from spmrepro.sim.scene import build_scene

    cfg = yaml.safe_load(SCENE.read_text())
    cfg["particles"]["lattice"] = [args.n, args.n]
    scene = build_scene(cfg)
    engine = Engine(scene.state, scene.box, scene.physics)
    if "separation" in inspect.signature(guards.check_clumping).parameters:
        def clumping():
            guards.check_clumping(engine.state, engine.near_pair_separation())
    else:
        def clumping():
            guards.check_clumping(engine.state, scene.box, scene.physics.h_fact)

    rows = []
    for threads in args.threads:
        numba.set_num_threads(threads)
        for _ in range(WARM):
            engine.step()
        engine.diagnostics(), clumping()
        times = {"step": [], "diagnostics": [], "clumping_check": []}
        for _ in range(args.repeats):
            times["step"].append(seconds(engine.step))
            times["diagnostics"].append(seconds(engine.diagnostics))
            times["clumping_check"].append(seconds(clumping))
        ms = {k: 1e3 * statistics.median(v) for k, v in times.items()}
        extras = ms["diagnostics"] + ms["clumping_check"] / CLUMP_EVERY
        rows.append({"threads": threads, "seconds": times, "median_ms": ms, "extras_ms_per_step": extras,
                     "extras_share_of_step": extras / ms["step"], "load_average": os.getloadavg()[0]})
    print(f"root {args.root}: {args.n}^2 bench scene, median of {args.repeats}, ms "
          f"(extras per step = diagnostics + clumping check / {CLUMP_EVERY})")
    print(f"{'threads':>7} {'step':>8} {'diagnostics':>12} {'clumping':>9} {'extras/step':>12} {'share':>6} {'load':>5}")
    for r in rows:
        m = r["median_ms"]
        print(f"{r['threads']:>7} {m['step']:>8.1f} {m['diagnostics']:>12.2f} {m['clumping_check']:>9.2f} "
              f"{r['extras_ms_per_step']:>12.2f} {100 * r['extras_share_of_step']:>5.1f}% {r['load_average']:>5.1f}")
    if args.output is not None:
        args.output.write_text(json.dumps({"root": str(args.root), "n": args.n, "repeats": args.repeats,
                                           "clump_every": CLUMP_EVERY, "rows": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()
