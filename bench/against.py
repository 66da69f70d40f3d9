"""Same-run speed of this tree's engine against another revision's, for a shared machine.

The machine's speed swings by up to 2x between hours, so an absolute rate says little on
its own. This runs each benchmark scene's full step at 256^2 in alternating rounds: REV (a git worktree in a
temporary directory, with its own numba cache) and this tree, each round and scene in a fresh process per
tree, the median of REPEATS runs per thread count, and prints each round's rates and their ratio. Scenes
(bench/scenes/): gspm-blast, the full GSPM step, and hydro-central, the cheapest effect set; a REV whose
benchmark knows no scenes runs its one scene, the full GSPM step, whatever the scene asked.

Each tree is driven through its own bench/engine.py `throughput`, i.e. the benchmark as it stood in that
tree. The default REV, 093c76f, is the baseline engine the speed targets are set against; its benchmark
scene, config/scenes/periodic-box.yaml there, is the set-up of bench/scenes/gspm-blast.yaml here (TP12
blast, adiabatic, B_HL = 10, riemann, second order, cleaning, xi = 1, variable h, h = 1.2 dx). The
targets, 4.5e5 updates/s on one thread and 8e5 on two, are ratios 1.384 and 1.507 to the rates that
REV's bench/results/engine.json holds (printed at the end of a run).

--run DIR times, instead of the benchmark scenes, STEPS steps from the state a `spmrepro simulate` run
directory holds (checkpoint.npz, the scene of its summary.json; bench/step_split.py reads it for both
trees): e.g. the pipeline's 512^2 blast wave near its end, whose steps cost more than the benchmark
scene's first ones.

Usage: python bench/against.py [--rev 093c76f] [--scenes gspm-blast hydro-central] [--rounds 3] [--repeats 3]
                               [--n 256] [--run DIR [--steps 4]]
Writes bench/results/against.json.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results" / "against.json"
BASELINE = "093c76f"  # the engine the targets are set against
TARGET = {"1": 4.5e5, "2": 8e5}  # updates/s of the full GSPM step at 256^2

CHILD = """
import inspect, json, os, sys
sys.path.insert(0, {root!r})
sys.path.insert(0, {root!r} + "/bench")
import engine as bench
scene = ({scene!r},) if "scene" in inspect.signature(bench.throughput).parameters else ()
bench.build(*scene, 16).step()  # compile or load the cache outside the timing
runs = {{t: [bench.throughput(*scene, {n}, t, 1e6)[0] for _ in range({repeats})] for t in (1, 2)}}
print(json.dumps({{"runs": runs, "load": os.getloadavg()}}))
"""

RUN_CHILD = """
import json, os, sys, time
from pathlib import Path
sys.path.insert(0, {root!r})
sys.path.insert(0, {bench!r})
import numba
import step_split
runs = {{}}
for threads in (1, 2):
    numba.set_num_threads(threads)
    engine = step_split.build(Path({root!r}), {run!r}, 0)
    engine.step()
    rates = []
    for _ in range({repeats}):
        t0 = time.perf_counter()
        for _ in range({steps}):
            engine.step()
        rates.append(engine.state.n * {steps} / (time.perf_counter() - t0))
    runs[str(threads)] = rates
print(json.dumps({{"runs": runs, "load": os.getloadavg()}}))
"""


def measure(root: Path, scene: str, n: int, repeats: int, steps: int = 0) -> dict:
    """The rates of root's engine on `scene` (a benchmark scene, or a run directory with `steps`),
    {threads: [updates/s per run]}, and the load average after them."""
    env = dict(os.environ, PYTHONPATH=str(root))
    code = (RUN_CHILD.format(root=str(root), bench=str(ROOT / "bench"), run=scene, repeats=repeats, steps=steps)
            if steps else CHILD.format(root=str(root), scene=scene, n=n, repeats=repeats))
    out = subprocess.run([sys.executable, "-c", code],
                         cwd=root,
                         env=env, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"bench/against.py: the engine of {root} failed: {(out.stderr.strip().splitlines() or ['no output'])[-1]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def stored_rates(rev: str, n: int) -> dict:
    """The full GSPM step's rates that REV's own bench/results/engine.json holds at n^2, by thread count."""
    out = subprocess.run(["git", "-C", str(ROOT), "show", f"{rev}:bench/results/engine.json"], capture_output=True,
                         text=True)
    if out.returncode:
        return {}
    return {str(row["threads"]): row["updates_per_s_median"] for row in json.loads(out.stdout)["rows"]
            if row["n"] == n and row.get("scene", "gspm-blast") == "gspm-blast"}


RUN_FILES = ("checkpoint.npz", "summary.json")


def run_directory(text: str) -> Path:
    """An argparse type: a `spmrepro simulate` run directory holding a checkpoint and a summary."""
    run = Path(text)
    missing = [name for name in RUN_FILES if not (run / name).is_file()]
    if missing:
        raise argparse.ArgumentTypeError(f"{run} holds no {' or '.join(missing)} (not a simulate run directory)")
    return run


def positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rev", default=BASELINE)
    parser.add_argument("--scenes", nargs="+", default=["gspm-blast", "hydro-central"],
                        choices=["gspm-blast", "hydro-central"])
    parser.add_argument("--rounds", type=positive, default=3)
    parser.add_argument("--repeats", type=positive, default=3)
    parser.add_argument("--n", type=positive, default=256)
    parser.add_argument("--run", type=run_directory, help="time the steps from this run directory's state")
    parser.add_argument("--steps", type=positive, default=4, help="with --run: steps per timed run")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    if args.run is not None:
        args.scenes = [str(args.run.resolve())]
    try:  # before the rounds, not after them
        args.output.parent.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=args.output.parent).close()
    except OSError as err:
        parser.error(f"--output {args.output}: {err.filename}: {err.strerror}")

    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "ref"
        made = subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(ref), args.rev],
                              capture_output=True, text=True)
        if made.returncode:
            sys.exit(f"bench/against.py: --rev {args.rev}: {(made.stderr.strip().splitlines() or ['git failed'])[-1]}")
        try:
            rounds = {scene: [] for scene in args.scenes}
            for r in range(args.rounds):
                for scene in args.scenes:
                    steps = args.steps if args.run is not None else 0
                    row = {"ref": measure(ref, scene, args.n, args.repeats, steps),
                           "this": measure(ROOT, scene, args.n, args.repeats, steps)}
                    for t in ("1", "2"):
                        ref_med = statistics.median(row["ref"]["runs"][t])
                        this_med = statistics.median(row["this"]["runs"][t])
                        row[f"ratio_{t}"] = this_med / ref_med
                        print(f"round {r}, {scene}, {t} thread(s): {args.rev} {ref_med:.3e}, this tree "
                              f"{this_med:.3e}, ratio {this_med / ref_med:.3f}  (load {row['this']['load'][0]:.2f})",
                              flush=True)
                    rounds[scene].append(row)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(ref)], capture_output=True)
    stored = stored_rates(args.rev, args.n)
    scenes = {}
    for scene, rows in rounds.items():
        summary = {t: statistics.median(row[f"ratio_{t}"] for row in rows) for t in ("1", "2")}
        spread = {t: [min(row[f"ratio_{t}"] for row in rows), max(row[f"ratio_{t}"] for row in rows)]
                  for t in ("1", "2")}
        scenes[scene] = {"rounds": rows, "median_ratio": summary, "ratio_range": spread}
        for t in ("1", "2"):
            line = (f"{scene}, {t} thread(s): median ratio {summary[t]:.3f} "
                    f"(rounds {spread[t][0]:.3f} to {spread[t][1]:.3f})")
            if scene == "gspm-blast" and t in stored and args.n == 256:
                line += (f"; the target {TARGET[t]:.2e} is {TARGET[t] / stored[t]:.3f} x the {stored[t]:.3e} "
                         f"that {args.rev}'s bench/results/engine.json holds")
            print(line)
    record = {"rev": args.rev, "n": args.n, "repeats": args.repeats, "scenes": scenes, "rev_stored_rates": stored}
    if args.run is not None:
        record["steps"] = args.steps
    args.output.write_text(json.dumps(record, indent=2) + "\n")

if __name__ == "__main__":
    main()
