"""Wall time of the whole pipeline (all 12 figures, claims, reference check) from an empty results/.

Copies the Snakefile, workflow/, config/, profiles/ and the committed reference and cost files into a
directory, runs `snakemake --cores 2 all` there (config/config.yaml, the paper's sizes, by default) and
reports, per figure, when its PNG was written (seconds after the start: what a user waits for it in a
full rebuild) and the wall seconds of the jobs it needs (its linear scans or its settle/simulate/analyse
jobs, and the figure job; a scan two figures share counts for both). Per rule: jobs, summed wall
seconds, largest peak memory. Numbers are this machine's; the load average before and after is printed.
Targets: all twelve figures in <= 30 min on 2 cores; the quick config (CI) in <= 10 min with cold caches.

    .venv/bin/python bench/pipeline.py [--quick] [--cold] [--repeat N] [--keep DIR]

--cold gives the run empty numba and pair-loop caches (NUMBA_CACHE_DIR, SPMREPRO_PAIRLOOP_DIR), as on a
fresh machine: every effect set's compile is then inside the wall time.

--keep DIR runs in DIR (which must not exist) and leaves the rebuilt results there. Writes
bench/results/pipeline[-quick].json.
"""
from __future__ import annotations

import argparse
import ast
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COPIED = ["results/reference/linear.json", "results/reference/experiments.json", "results/benchmarks.tsv"]


def fresh_copy(dest: Path):
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    for tree in ("workflow", "config", "profiles"):
        shutil.copytree(ROOT / tree, dest / tree)
    for name in COPIED:
        if (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(ROOT / name, dest / name)


def _literal(smk: str, name: str) -> dict:
    """A dict literal `NAME = {...}` of a workflow file (the workflow's own figure mapping)."""
    text = (ROOT / "workflow" / "rules" / smk).read_text()
    match = re.search(rf"^{name} = (\{{.*?^\}}|\{{[^\n]*\}})", text, re.S | re.M)
    return ast.literal_eval(match.group(1))


def figure_jobs() -> dict[str, list[tuple[str, str]]]:
    """figure -> the (rule, benchmark-file prefix) of the jobs it needs."""
    jobs = {fig: [("linear_scan", d) for d in data] for fig, data in _literal("common.smk", "FIGURE_DATA").items()}
    for experiment, fig in _literal("simulate.smk", "FIGURE_OF_EXPERIMENT").items():
        jobs[fig] = [("settle", experiment + "."), ("simulate", experiment + "."), ("analyse", experiment)]
    for fig in jobs:
        jobs[fig].append(("figure", fig))
    return dict(sorted(jobs.items()))


def benchmarks(results: Path) -> list[tuple[str, str, float, float]]:
    rows = []
    for path in sorted((results / "benchmarks").glob("*/*.tsv")):
        with open(path) as fh:
            record = next(csv.DictReader(fh, delimiter="\t"))
        rss = record.get("max_rss", "NA")
        rows.append((path.parent.name, path.stem, float(record["s"]), float(rss) if rss not in ("NA", "-") else 0.0))
    return rows


def summarise(results: Path, start: float) -> dict:
    """Per figure (PNG time after `start`, summed wall time of its jobs) and per rule, from a run's benchmark files."""
    rows = benchmarks(results)
    figures = {}
    for fig, needs in figure_jobs().items():
        png = results / "figures" / f"{fig}.png"
        job_s = sum(s for rule, name, s, _ in rows for r, prefix in needs
                    if rule == r and (name == prefix or (prefix.endswith(".") and name.startswith(prefix))))
        figures[fig] = {"finished_after_s": png.stat().st_mtime - start, "job_seconds": job_s}
    per_rule = defaultdict(lambda: {"jobs": 0, "wall_s": 0.0, "max_rss_mb": 0.0})
    for rule, _, s, rss in rows:
        entry = per_rule[rule]
        entry["jobs"] += 1
        entry["wall_s"] += s
        entry["max_rss_mb"] = max(entry["max_rss_mb"], rss)
    return {"figures": figures, "rules": dict(per_rule)}


def run_once(quick: bool, cold: bool, workdir: Path) -> dict:
    fresh_copy(workdir)
    env = dict(os.environ)
    if cold:
        env.update(NUMBA_CACHE_DIR=str(workdir / "cache" / "numba"), SPMREPRO_PAIRLOOP_DIR=str(workdir / "cache" / "pairloops"))
    command = [sys.executable, "-m", "snakemake", "--cores", "2", "all"]
    if quick:
        command += ["--configfile", "config/quick.yaml"]
    load0 = os.getloadavg()
    start = time.time()
    proc = subprocess.run(command, cwd=workdir, env=env, capture_output=True, text=True)
    wall = time.time() - start
    if proc.returncode:
        sys.exit(f"pipeline failed:\n{proc.stderr[-3000:]}")
    results = workdir / ("results/quick" if quick else "results")
    return {"wall_s": wall, "cold_caches": cold, **summarise(results, start),
            "load_average_before": load0, "load_average_after": os.getloadavg()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="use config/quick.yaml (CI size)")
    parser.add_argument("--cold", action="store_true", help="empty numba and pair-loop caches (a fresh machine)")
    parser.add_argument("--repeat", type=int, default=1, help="runs; the median wall time is reported")
    parser.add_argument("--keep", type=Path, help="run in this new directory and keep its results (one run)")
    args = parser.parse_args()
    runs = []
    for _ in range(1 if args.keep else args.repeat):
        if args.keep:
            args.keep.mkdir(parents=True)
            runs.append(run_once(args.quick, args.cold, args.keep))
        else:
            with tempfile.TemporaryDirectory() as tmp:
                runs.append(run_once(args.quick, args.cold, Path(tmp)))
    walls = [r["wall_s"] for r in runs]
    last = runs[-1]
    label = ("quick" if args.quick else "default (paper sizes)") + (", cold caches" if args.cold else "")
    print(f"pipeline, {label} config, empty results/, 2 cores: wall {statistics.median(walls):.0f} s "
          f"(median of {len(walls)}: {', '.join(f'{w:.0f}' for w in walls)}); target {600 if args.quick else 1800} s; load average "
          f"{last['load_average_before'][0]:.1f} before, {last['load_average_after'][0]:.1f} after")
    print("| figure | PNG written after [s] | wall seconds of its jobs |\n| --- | --- | --- |")
    for fig, f in last["figures"].items():
        print(f"| {fig} | {f['finished_after_s']:.0f} | {f['job_seconds']:.1f} |")
    print("| rule | jobs | summed wall [s] | max RSS [MB] |\n| --- | --- | --- | --- |")
    for rule, r in sorted(last["rules"].items(), key=lambda kv: -kv[1]["wall_s"]):
        print(f"| {rule} | {r['jobs']} | {r['wall_s']:.1f} | {r['max_rss_mb']:.0f} |")
    out = ROOT / "bench" / "results" / f"pipeline{'-quick' if args.quick else ''}.json"
    out.write_text(json.dumps({"config": label, "cpus": os.cpu_count(), "runs": runs}, indent=2) + "\n")


if __name__ == "__main__":
    main()
