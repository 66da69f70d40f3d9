"""Checkpoint cost against run length: seconds to write and to read back a run's checkpoint.npz.

A checkpoint holds one history row per step from t = 0 (spmrepro.sim.run: history_<name>), so its size grows
with the run: the hydrostatic test at mean spacing 0.02 reaches 2-4 x 10^5 steps. A resume reads it all
(run.load_checkpoint) before the first step, and a running job writes it every run.checkpoint_every steps
(run.save_checkpoint), so both should take time linear in the rows, and little of it.

The state is the hydro-central benchmark scene's at 16^2 after one step; the history is that step's
diagnostics row repeated (the arrays' layout and dtypes are a real run's). For each length, the median of
REPEATS writes and reads.

Usage: python bench/checkpoint.py [--rows 1e4 1e5 4e5] [--repeats 5]
Prints a table and writes bench/results/checkpoint.json.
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

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
RESULTS = ROOT / "bench" / "results" / "checkpoint.json"


def engine():
    from spmrepro.sim.engine import Engine
    from spmrepro.sim.scene import build_scene
    cfg = yaml.safe_load((ROOT / "bench" / "scenes" / "hydro-central.yaml").read_text())
    cfg["particles"]["lattice"] = [16, 16]
    s = build_scene(cfg)
    e = Engine(s.state, s.box, s.physics)
    e.step()
    return e


def timings(rows: int, repeats: int, e) -> dict:
    from spmrepro.sim.run import load_checkpoint, save_checkpoint
    row = e.diagnostics()
    history = [dict(row) for _ in range(rows)]
    write, read = [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "checkpoint.npz"
        for _ in range(repeats):
            t0 = time.perf_counter()
            save_checkpoint(path, e, history, "bench", "bench")
            write.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            _, _, back = load_checkpoint(path, "bench")
            read.append(time.perf_counter() - t0)
            assert back == history
        size = path.stat().st_size
    return {"rows": rows, "bytes": size, "write_s": statistics.median(write), "read_s": statistics.median(read),
            "write_runs": write, "read_runs": read}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=float, nargs="+", default=[1e4, 1e5, 4e5])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if min(args.rows) < 1 or args.repeats < 1:
        parser.error("--rows and --repeats must be at least 1")
    e = engine()
    out = {"repeats": args.repeats, "load_average": os.getloadavg()[0], "lengths": []}
    print(f"{'rows':>8} {'MB':>7} {'write s':>8} {'read s':>8} {'read us/row':>12}")
    for rows in map(int, args.rows):
        r = timings(rows, args.repeats, e)
        out["lengths"].append(r)
        print(f"{rows:8d} {r['bytes'] / 1e6:7.1f} {r['write_s']:8.3f} {r['read_s']:8.3f} "
              f"{1e6 * r['read_s'] / rows:12.2f}")
    print(f"load average {out['load_average']:.2f}")
    RESULTS.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
