"""The pipeline end to end, in a temporary copy of a checkout (workflow, package, committed results):
a quick-config run produces every file under results/quick/ and leaves the committed files as they
were; the console shows one line per job; one figure target, or an edit of one module, reruns only
what it affects; the reference-update hint names a command that rebuilds a missing data file."""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIGURES = tuple(f"fig{n:02d}" for n in range(1, 13))
EXPERIMENTS = ("isolated_wave", "colliding_flows", "hydrostatic", "blast_wave")
QUICK = ["--configfile", "config/quick.yaml"]
QUICK_RESULTS = "results/quick"
SPMREPRO = str(Path(sys.executable).parent / "spmrepro")


def env_for(workdir):
    """Run against the copy's package (PYTHONPATH precedes the editable install), as from that checkout."""
    return {**os.environ, "PYTHONPATH": str(workdir)}


def run(workdir, *command):
    return subprocess.run(command, cwd=workdir, env=env_for(workdir), capture_output=True, text=True)


def snakemake(workdir, *args):
    proc = run(workdir, sys.executable, "-m", "snakemake", "--cores", "2", *args)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout + proc.stderr


def committed_results() -> list[str]:
    """Every file under results/ in this checkout that git would commit (tracked, or new and not ignored)."""
    proc = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "results"],
                          cwd=ROOT, capture_output=True, text=True, check=True)
    return [name for name in proc.stdout.splitlines() if (ROOT / name).is_file()]


def copy_workflow(dest: Path) -> Path:
    """A fresh checkout's view: Snakefile, workflow, profiles, config, .gitignore, the package (with its
    numba cache, timestamps kept) and the committed results."""
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    shutil.copy(ROOT / ".gitignore", dest / ".gitignore")
    for folder in ("workflow", "profiles", "config", "spmrepro"):
        shutil.copytree(ROOT / folder, dest / folder)
    for name in committed_results():
        (dest / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / name, dest / name)
    return dest


def snapshot(workdir: Path) -> dict:
    return {name: (workdir / name).read_bytes() for name in committed_results()}


def jobs_to_run(workdir, *args) -> list[str]:
    """The one-line messages of the jobs a dry run of the quick config would execute (target rules left out)."""
    out = snakemake(workdir, "-n", *QUICK, *args)
    return sorted(m for m in re.findall(r"^Job \d+: (.*)$", out, re.M) if not m.endswith("up to date"))


def edit(path: Path):
    """Change a module's text, which also makes it newer than every output: snakemake reruns for an input
    that is newer than the outputs and whose checksum differs from the one recorded when they were made."""
    path.write_text(path.read_text() + "\n# an edit\n")


def quick_target(tmp_path_factory, name, *targets):
    """A fresh copy made by `snakemake` of the quick config's `targets` (default: all): (workdir, its log, the
    committed results before)."""
    workdir = copy_workflow(tmp_path_factory.mktemp(name))
    before = snapshot(workdir)
    log = snakemake(workdir, *QUICK, *(("--", *targets) if targets else ()))
    return workdir, log, before


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    return quick_target(tmp_path_factory, "pipeline")


def test_dry_run_lists_every_figure(tmp_path):
    out = snakemake(copy_workflow(tmp_path), "-n", *QUICK)
    for fig in FIGURES:
        assert f"{QUICK_RESULTS}/figures/{fig}.png" in out and f"{QUICK_RESULTS}/figures/{fig}.pdf" in out
    for target in ("claims.md", "reference/check.json", "benchmarks/all.tsv"):
        assert f"{QUICK_RESULTS}/{target}" in out


def test_one_figure_target_builds_only_what_it_needs(tmp_path):
    workdir = copy_workflow(tmp_path)
    out = snakemake(workdir, "-n", "fig05", *QUICK)
    assert f"{QUICK_RESULTS}/data/map_standard.npz" in out and f"{QUICK_RESULTS}/figures/fig05.png" in out
    assert "map_morris" not in out and "fig04" not in out and "claims" not in out
    out_by_path = snakemake(workdir, "-n", f"{QUICK_RESULTS}/figures/fig05.png", *QUICK)
    assert f"{QUICK_RESULTS}/figures/fig05.png" in out_by_path and "fig04" not in out_by_path


def test_quick_run_produces_every_file(quick_run):
    workdir, _, _ = quick_run
    quick = workdir / QUICK_RESULTS
    for fig in FIGURES:
        assert (quick / "figures" / f"{fig}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (quick / "figures" / f"{fig}.pdf").read_bytes()[:5] == b"%PDF-"
    claims = json.loads((quick / "claims.json").read_text())
    assert claims["summary"]["agrees"] + claims["summary"]["disagrees"] + claims["summary"]["not stated"] == sum(
        r["verdict"] != "erratum" for r in claims["claims"])
    assert {r["section"].split(" /")[0] for r in claims["claims"]} >= {"5.1", "5.2", "5.3", "6.1"}
    assert json.loads((quick / "reference" / "check.json").read_text())["misses"] == 0
    # no temporary files left next to outputs
    assert not [p for p in (workdir / "results").rglob(".*") if p.is_file()]


def test_quick_run_leaves_committed_results_untouched(quick_run):
    workdir, _, before = quick_run
    assert "results/benchmarks.tsv" in before and "results/claims.json" in before
    assert snapshot(workdir) == before
    written = {p.relative_to(workdir).as_posix() for p in (workdir / "results").rglob("*") if p.is_file()}
    assert all(name.startswith(f"{QUICK_RESULTS}/") for name in written - set(before))


def test_console_shows_one_line_per_job(quick_run):
    workdir, log, _ = quick_run
    jobs = re.findall(r"^Job \d+: (.*)$", log, re.M)
    assert len(jobs) >= 7 + 8 + 2 + 1 + 1        # scans, figures, claims + reference check, merge, all
    # every job is announced by its rule's message, never by snakemake's listing of its files
    assert not re.search(r"^\s*(local)?rule \w+:", log, re.M)
    assert "input:" not in log and str(workdir / "spmrepro") not in log and str(ROOT / "spmrepro") not in log


def test_benchmarks_are_merged_and_the_cost_table_is_written_on_request(quick_run):
    workdir, _, _ = quick_run
    merged = workdir / QUICK_RESULTS / "benchmarks" / "all.tsv"
    lines = merged.read_text().splitlines()
    assert lines[0].split("\t") == ["rule", "wildcards", "wall_s", "max_rss_mb", "cpu_s"]
    rules = {line.split("\t")[0] for line in lines[1:]}
    assert {"linear_scan", "figure", "claims", "reference_check", "TOTAL"} <= rules
    assert all(float(line.split("\t")[2]) >= 0 and float(line.split("\t")[4]) >= 0 for line in lines[1:])
    table = workdir / QUICK_RESULTS / "benchmarks.tsv"
    assert not table.exists()
    snakemake(workdir, "cost_table", *QUICK)
    assert table.read_bytes() == merged.read_bytes()


def test_rerun_does_nothing(quick_run):
    workdir, _, _ = quick_run
    out = snakemake(workdir, "-n", *QUICK)
    assert "Nothing to be done" in out


def test_each_rule_reruns_for_its_own_code_only(quick_run):
    workdir, _, _ = quick_run
    package = workdir / "spmrepro"
    for unrelated in ("errors.py", "figures/fig07.py"):
        edit(package / unrelated)
    assert jobs_to_run(workdir) == ["figure fig07 -> results/quick/figures/fig07.pdf results/quick/figures/fig07.png",
                                    "timings of every job -> results/quick/benchmarks/all.tsv"]
    snakemake(workdir, "--touch", *QUICK)                    # the README's advice after an edit that changes no result
    assert jobs_to_run(workdir) == []
    edit(package / "figures" / "kmap_panels.py")             # drawn with by Figs 4, 5, 12
    assert [job.split()[1] for job in jobs_to_run(workdir) if job.startswith("figure")] == ["fig04", "fig05", "fig12"]
    snakemake(workdir, "--touch", *QUICK)
    edit(package / "experiments" / "hydrostatic.py")         # Fig 10's analysis and what reads its data only
    jobs = {" ".join(job.split()[:2]) for job in jobs_to_run(workdir)}
    assert {"analyse hydrostatic", "claims table", "figure fig10"} <= jobs
    assert jobs <= {"analyse hydrostatic", "claims table", "figure fig10", "reference check", "timings of"}
    snakemake(workdir, "--touch", *QUICK)
    edit(package / "sim" / "engine.py")                      # every particle run, nothing of the linear half
    rules = [job.split()[0] for job in jobs_to_run(workdir)]
    assert "linear" not in rules and rules.count("simulate") == 22 and rules.count("settle") == 2
    assert sorted(job.split()[1] for job in jobs_to_run(workdir) if job.startswith("figure")) == [
        "fig08", "fig09", "fig10", "fig11"]
    snakemake(workdir, "--touch", *QUICK)
    edit(package / "linear" / "scans.py")                    # the scans and the data reader behind every figure
    rules = [job.split()[0] for job in jobs_to_run(workdir)]
    assert rules.count("linear") == 12 and rules.count("figure") == 12 and {"claims", "reference"} <= set(rules)
    assert "simulate" not in rules
    snakemake(workdir, "--touch", *QUICK)


def test_figure_command_forwards_to_snakemake(quick_run):
    workdir, _, _ = quick_run
    (workdir / QUICK_RESULTS / "figures" / "fig07.png").unlink()
    proc = run(workdir, SPMREPRO, "figure", "7", *QUICK)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (workdir / QUICK_RESULTS / "figures" / "fig07.png").is_file()
    assert re.findall(r"^Job \d+: (figure .*)$", proc.stdout + proc.stderr, re.M) == [
        "figure fig07 -> results/quick/figures/fig07.pdf results/quick/figures/fig07.png"]


def test_reference_update_hint_rebuilds_the_missing_data(quick_run):
    workdir, _, _ = quick_run
    data = workdir / QUICK_RESULTS / "data"
    (data / "lines.npz").unlink()
    assert not [job for job in jobs_to_run(workdir) if "lines" in job]   # a plain rebuild skips it
    proc = run(workdir, SPMREPRO, "reference", "update", "--data-dir", f"{QUICK_RESULTS}/data", "--output", "r.json")
    assert proc.returncode == 2 and not (workdir / "r.json").exists()
    hint = proc.stderr.strip().split("build them first: ")[1]
    assert hint == f"snakemake --cores 2 {QUICK_RESULTS}/data/lines.npz"
    snakemake(workdir, *hint.split()[3:], *QUICK)
    assert (data / "lines.npz").is_file()


@pytest.mark.slow
def test_default_rebuild_leaves_git_status_clean(tmp_path):
    """The linear half of `snakemake --cores 2` at full resolution in a fresh copy (no data, no logs, no
    timings): every committed linear figure is rebuilt byte for byte and nothing new appears outside the
    ignored paths. (The particle half at full resolution takes ~40 min on 2 cores: `snakemake --cores 2`
    by hand; in CI its quick twin is test_quick_run_leaves_committed_results_untouched.)

    Machine independence: the jobs run numpy's baseline SIMD kernels (NPY_DISABLE_CPU_FEATURES, set in
    workflow/rules/common.smk), so the bytes are the same on any x86-64 machine; with numpy's dispatched
    kernels, fig07.png made on a machine without AVX-512 differs from one made with it in 818 of its
    224 296 pixels (docs/explanation/determinism.md)."""
    workdir = copy_workflow(tmp_path)
    git = ["git", "-c", "core.autocrlf=false", "-c", "user.name=test", "-c", "user.email=test@localhost"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "fresh clone"]):
        subprocess.run([*git, *command], cwd=workdir, check=True)
    linear = [f for f in FIGURES if f not in ("fig08", "fig09", "fig10", "fig11")]
    log = snakemake(workdir, "--forceall", *linear)      # the committed figures exist: rebuild them from scratch
    assert len(re.findall(r"^Job \d+: figure ", log, re.M)) == len(linear)
    status = subprocess.run([*git, "status", "--porcelain"], cwd=workdir, capture_output=True, text=True, check=True)
    assert status.stdout == ""


PROBE = """
from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
print(" ".join(f for f in __cpu_dispatch__ if __cpu_features__[f]) or "baseline")
"""


def test_jobs_run_numpys_baseline_kernels(tmp_path):
    """A job of the pipeline (workflow/rules/common.smk) runs with every SIMD target numpy dispatches
    switched off, whatever this machine has: the same numpy kernels, and so the same bits, on any CPU."""
    shutil.copytree(ROOT / "workflow", tmp_path / "workflow")
    shutil.copytree(ROOT / "config", tmp_path / "config")
    (tmp_path / "probe.py").write_text(PROBE)
    (tmp_path / "Snakefile").write_text('configfile: "config/config.yaml"\ninclude: "workflow/rules/common.smk"\n\n'
                                        'rule probe:\n    output: "targets.txt"\n'
                                        f'    shell: "{sys.executable} probe.py > {{output}}"\n')
    env = {k: v for k, v in env_for(tmp_path).items() if k != "NPY_DISABLE_CPU_FEATURES"}
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "targets.txt"], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "targets.txt").read_text().strip() == "baseline"


def test_figure_command_rejects_unknown_figure():
    proc = subprocess.run([SPMREPRO, "figure", "13"], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "spmrepro: error: figure: no figure '13' (choose from 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12)"
