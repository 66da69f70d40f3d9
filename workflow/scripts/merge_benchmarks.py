"""Merge snakemake benchmark files results/benchmarks/<rule>/<wildcards>.tsv into one table:
rule, wildcards, wall seconds, max RSS (MB), CPU seconds (all threads). Run by rule merge_benchmarks via `script:`."""
import csv
import os
from pathlib import Path


def merge(paths, out_path):
    rows = []
    for path in map(Path, paths):
        with open(path) as fh:
            record = next(csv.DictReader(fh, delimiter="\t"))
        rows.append((path.parent.name, path.stem, float(record["s"]), record.get("max_rss", "NA"),
                     record.get("cpu_time", "NA")))
    tmp = f"{out_path}.tmp"
    with open(tmp, "w") as fh:
        fh.write("rule\twildcards\twall_s\tmax_rss_mb\tcpu_s\n")
        for rule, wildcards, wall, rss, cpu in rows:
            fh.write(f"{rule}\t{wildcards}\t{wall:.3f}\t{rss}\t{cpu}\n")
        cpu_total = sum(float(r[4]) for r in rows if r[4] != "NA")
        fh.write(f"TOTAL\t(sum over jobs)\t{sum(r[2] for r in rows):.3f}\tNA\t{cpu_total:.2f}\n")
    os.replace(tmp, out_path)


merge(snakemake.input, snakemake.output[0])  # noqa: F821 (snakemake injects this object)
