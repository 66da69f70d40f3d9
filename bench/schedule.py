"""Replay the rebuild's schedule on N cores with measured job costs: predicted wall time, figure times, idle cores.

A model, not a measurement: every job of the cost table (`results/benchmarks.tsv`, the last full rebuild's
timings, `snakemake --cores 2 cost_table`) takes its measured wall time; a job starts when its inputs exist and
enough cores are free, ready jobs in the order snakemake uses (highest priority first: figures 30, analyses
20, linear scans 10, particle jobs spmrepro.job_order's; equal priorities the longer job first). Dependencies:
a particle figure needs its experiment's analysis, the analysis all its runs, a run its experiment's settled
particles; the linear figures need the linear scans, the lattice table and figure the lattice scan; the claims
and the reference check need every figure and the lattice scan.

`--threads EXPERIMENT=N` replays another thread count for an experiment measured at 2 threads: a one-thread
job takes 2 / R times its two-thread wall time, R the median ratio of bench/results/job_threads.json (two
one-thread jobs side by side against one two-thread job twice), which measures exactly the blast-wave runs'
case. `--unordered` gives every particle job priority 0 (ties: the longer first), the order without
spmrepro.job_order.

Usage: python bench/schedule.py [--table results/benchmarks.tsv] [--cores 2] [--threads blast_wave=1] [--unordered]
Prints the prediction; writes bench/results/schedule.json with --write.
"""
from __future__ import annotations

import argparse
import csv
import heapq
import json
import statistics
import sys
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from spmrepro.job_order import SETTLE, particle_priorities  # noqa: E402

RESULTS = ROOT / "bench" / "results" / "schedule.json"
FIGURE_OF_EXPERIMENT = {"isolated_wave": "fig08", "colliding_flows": "fig09", "hydrostatic": "fig10",
                        "blast_wave": "fig11"}
RULE_PRIORITY = {"figure": 30, "lattice_figure": 30, "analyse": 20, "linear_scan": 10, "lattice_scan": 10}


@dataclass
class Job:
    rule: str
    name: str
    wall: float
    cpu: float
    threads: int = 1
    needs: list[str] = field(default_factory=list)
    priority: float = 0.0

    @property
    def key(self) -> str:
        return f"{self.rule}:{self.name}"

    @property
    def experiment(self) -> str:
        return self.name.split(".")[0]


def read_table(path: Path) -> list[Job]:
    with open(path) as handle:
        rows = [r for r in csv.DictReader(handle, delimiter="\t") if r["rule"] != "TOTAL"]
    if rows and "cpu_s" not in rows[0]:
        sys.exit(f"bench/schedule.py: {path} has no cpu_s column (written by an older merge_benchmarks)")
    return [Job(r["rule"], r["wildcards"], float(r["wall_s"]), float(r["cpu_s"])) for r in rows]


def wire(jobs: list[Job], threads: dict[str, int], ordered: bool) -> dict[str, Job]:
    """Dependencies, threads and priorities of the jobs, as the workflow sets them."""
    by_key = {j.key: j for j in jobs}
    particle = [j for j in jobs if j.rule in ("settle", "simulate")]
    for j in particle:
        j.threads = threads.get(j.experiment, 1)
    costs: dict[str, dict[str, float]] = {}
    for j in particle:
        run = SETTLE if j.rule == "settle" else j.name.split(".", 1)[1]
        costs.setdefault(j.experiment, {})
        costs[j.experiment][run] = costs[j.experiment].get(run, 0.0) + j.cpu
    priority = particle_priorities(costs)
    figures_of_experiments = set(FIGURE_OF_EXPERIMENT.values())
    for j in jobs:
        if j.rule in ("settle", "simulate"):
            run = SETTLE if j.rule == "settle" else j.name.split(".", 1)[1]
            j.priority = priority[(j.experiment, run)] if ordered else 0.0
            if j.rule == "simulate":
                j.needs = [p.key for p in particle if p.rule == "settle" and p.experiment == j.experiment]
        elif j.rule == "analyse":
            j.priority = RULE_PRIORITY["analyse"]
            j.needs = [p.key for p in particle if p.rule == "simulate" and p.experiment == j.name]
        elif j.rule == "figure":
            j.priority = RULE_PRIORITY["figure"]
            experiment = {f: e for e, f in FIGURE_OF_EXPERIMENT.items()}.get(j.name)
            j.needs = ([f"analyse:{experiment}"] if j.name in figures_of_experiments
                       else [s.key for s in jobs if s.rule == "linear_scan"])
        elif j.rule in ("linear_scan", "lattice_scan"):
            j.priority = RULE_PRIORITY[j.rule]
        elif j.rule in ("lattice_table", "lattice_figure"):
            j.priority = RULE_PRIORITY.get(j.rule, 0.0)
            j.needs = [s.key for s in jobs if s.rule == "lattice_scan"]
        else:  # claims, reference check: after every figure and the lattice findings
            j.needs = [f.key for f in jobs if f.rule in ("figure", "lattice_scan")]
        j.needs = [k for k in j.needs if k in by_key]
    return by_key


def replay(jobs: dict[str, Job], cores: int) -> dict:
    """List scheduling: at t = 0 and whenever a job ends, start ready jobs in priority order while cores fit."""
    t, free, running, pending = 0.0, cores, [], set(jobs)
    start, end, busy = {}, {}, 0.0
    while pending or running:
        ready = sorted((k for k in pending if all(d in end for d in jobs[k].needs)),
                       key=lambda k: (-jobs[k].priority, -jobs[k].wall, k))
        for k in ready:
            if jobs[k].threads <= free:
                free -= jobs[k].threads
                pending.remove(k)
                start[k] = t
                heapq.heappush(running, (t + jobs[k].wall, k))
        if not running:
            sys.exit(f"bench/schedule.py: jobs {sorted(pending)} need more than {cores} cores")
        t_next, k = heapq.heappop(running)
        busy += jobs[k].threads * jobs[k].wall
        t = end[k] = t_next
        free += jobs[k].threads
    makespan = max(end.values())
    figures = {j.name: round(end[k], 1) for k, j in jobs.items() if j.rule == "figure"}
    return {"makespan_s": round(makespan, 1), "idle_core_s": round(cores * makespan - busy, 1),
            "busy_core_s": round(busy, 1), "figures_done_s": dict(sorted(figures.items())),
            "critical_path": critical_path(jobs, start, end),
            "particle_start_s": {k: round(start[k], 1) for k in sorted(start, key=start.get)
                                 if jobs[k].rule in ("settle", "simulate")}}


def critical_path(jobs: dict[str, Job], start: dict, end: dict) -> list[str]:
    """From the last job back: each job's predecessor is the dependency, or else the job, whose end it started at."""
    path = [max(end, key=end.get)]
    while start[path[-1]] > 0:
        t = start[path[-1]]
        before = [k for k, e in end.items() if abs(e - t) < 1e-9]
        needs = [k for k in before if k in jobs[path[-1]].needs]
        path.append((needs or before)[0])
    return [f"{k} ({start[k]:.0f}-{end[k]:.0f} s)" for k in reversed(path)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", type=Path, default=ROOT / "results" / "benchmarks.tsv")
    parser.add_argument("--config", type=Path, default=ROOT / "config" / "config.yaml")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--threads", action="append", default=[], metavar="EXPERIMENT=N")
    parser.add_argument("--unordered", action="store_true")
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args()
    config = yaml.safe_load(args.config.read_text())
    measured_threads = {e: spec.get("threads", 1) for e, spec in config["simulate"].items()}
    threads = dict(measured_threads)
    for item in args.threads:
        experiment, _, n = item.partition("=")
        if experiment not in threads or n not in ("1", "2"):
            sys.exit(f"bench/schedule.py: --threads {item!r}: need EXPERIMENT=1 or 2, EXPERIMENT one of {sorted(threads)}")
        threads[experiment] = int(n)
    jobs = read_table(args.table)
    ratio = statistics.median(r["ratio"] for r in json.loads((ROOT / "bench" / "results" / "job_threads.json")
                                                              .read_text())["rounds"])
    for j in jobs:
        if j.rule == "simulate" and threads.get(j.experiment, 1) != measured_threads.get(j.experiment, 1):
            if measured_threads[j.experiment] != 2:
                sys.exit(f"bench/schedule.py: --threads: {j.experiment} was measured at "
                         f"{measured_threads[j.experiment]} threads; only 2 -> 1 is modelled")
            j.wall *= 2.0 / ratio
    result = replay(wire(jobs, threads, not args.unordered), args.cores)
    result.update(table=str(args.table.relative_to(ROOT) if args.table.is_relative_to(ROOT) else args.table),
                  cores=args.cores, threads=threads, ordered=not args.unordered, job_threads_ratio=round(ratio, 3))
    print(json.dumps(result, indent=1))
    if args.write:
        RESULTS.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
