"""The pipeline end to end: dry run lists every figure, a quick-config run in a temporary copy of the
workflow produces every file, and one figure target rebuilds only what it needs."""
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ("fig01", "fig02", "fig03", "fig04", "fig05", "fig06", "fig07", "fig12")
QUICK = ["--configfile", "config/quick.yaml"]


def snakemake(workdir, *args):
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", *args], cwd=workdir,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout + proc.stderr


def copy_workflow(dest: Path) -> Path:
    """A fresh checkout's view of the pipeline: Snakefile, workflow, config, the stored reference."""
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copytree(ROOT / "workflow", dest / "workflow")
    shutil.copytree(ROOT / "config", dest / "config")
    (dest / "results" / "reference").mkdir(parents=True)
    shutil.copy(ROOT / "results" / "reference" / "linear.json", dest / "results" / "reference" / "linear.json")
    return dest


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    workdir = copy_workflow(tmp_path_factory.mktemp("pipeline"))
    log = snakemake(workdir, *QUICK)
    return workdir, log


def test_dry_run_lists_every_figure(tmp_path):
    out = snakemake(copy_workflow(tmp_path), "-n", *QUICK)
    for fig in FIGURES:
        assert f"results/figures/{fig}.png" in out and f"results/figures/{fig}.pdf" in out
    for target in ("results/claims.md", "results/reference/check.json", "results/benchmarks.tsv"):
        assert target in out


def test_one_figure_target_builds_only_what_it_needs(tmp_path):
    workdir = copy_workflow(tmp_path)
    out = snakemake(workdir, "-n", "fig05", *QUICK)
    assert "results/data/map_standard.npz" in out and "results/figures/fig05.png" in out
    assert "map_morris" not in out and "fig04" not in out and "claims" not in out
    out_by_path = snakemake(workdir, "-n", "results/figures/fig05.png", *QUICK)
    assert "results/figures/fig05.png" in out_by_path and "fig04" not in out_by_path


def test_quick_run_produces_every_file(quick_run):
    workdir, _ = quick_run
    for fig in FIGURES:
        png = workdir / "results" / "figures" / f"{fig}.png"
        pdf = workdir / "results" / "figures" / f"{fig}.pdf"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert pdf.read_bytes()[:5] == b"%PDF-"
    claims = json.loads((workdir / "results" / "claims.json").read_text())
    assert claims["summary"]["agrees"] + claims["summary"]["disagrees"] == sum(
        r["verdict"] != "erratum" for r in claims["claims"])
    assert json.loads((workdir / "results" / "reference" / "check.json").read_text())["misses"] == 0
    # no temporary files left next to outputs
    assert not [p for p in (workdir / "results").rglob(".*") if p.is_file()]


def test_benchmarks_are_merged(quick_run):
    workdir, _ = quick_run
    lines = (workdir / "results" / "benchmarks.tsv").read_text().splitlines()
    assert lines[0].split("\t") == ["rule", "wildcards", "wall_s", "max_rss_mb"]
    rules = {line.split("\t")[0] for line in lines[1:]}
    assert {"linear_scan", "figure", "claims", "reference_check", "TOTAL"} <= rules
    assert all(float(line.split("\t")[2]) >= 0 for line in lines[1:])


def test_rerun_does_nothing(quick_run):
    workdir, _ = quick_run
    out = snakemake(workdir, "-n", *QUICK)
    assert "Nothing to be done" in out


def test_figure_command_forwards_to_snakemake(quick_run):
    workdir, _ = quick_run
    (workdir / "results" / "figures" / "fig07.png").unlink()
    proc = subprocess.run([str(Path(sys.executable).parent / "spmrepro"), "figure", "7", *QUICK],
                          cwd=workdir, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (workdir / "results" / "figures" / "fig07.png").is_file()
    assert re.search(r"rule figure:.*?wildcards: fig=fig07", proc.stdout + proc.stderr, re.S)


def test_figure_command_rejects_unknown_figure():
    proc = subprocess.run([str(Path(sys.executable).parent / "spmrepro"), "figure", "9"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "spmrepro: error: figure: no figure '9' (choose from 1, 2, 3, 4, 5, 6, 7, 12)"
