"""The convergence study: the momentum diagnostic and the default-resolution rule on known inputs, and the
quick config's `convergence` target end to end."""
import csv
import json
import sys

import numpy as np
import pytest
import yaml
from test_pipeline import QUICK, QUICK_RESULTS, ROOT, SPMREPRO, copy_workflow, quick_target, run, snakemake, snapshot

from spmrepro.checks.convergence import default_level, default_resolution
from spmrepro.experiments.snapshot import Snapshot, measures_array, momentum_injected
from spmrepro.linear.scans import save_scan


def test_momentum_injected_is_measured_from_the_start_in_units_of_m_times_speed():
    snap = Snapshot(m=np.full(4, 0.5))                     # M = 2
    snap.history = {"momentum_x": np.array([1.0, 1.0, 1.6, 1.3]), "momentum_y": np.array([0.0, 0.8, 0.8, -0.4])}
    got = momentum_injected(snap, 2.0)                     # scale M * 2 = 4
    assert got["momentum_final"] == pytest.approx(0.5 / 4)  # (0.3, -0.4)
    assert got["momentum_max"] == pytest.approx(1.0 / 4)    # (0.6, 0.8)
    assert got["momentum_y_final"] == pytest.approx(0.4 / 4) and got["momentum_y_max"] == pytest.approx(0.8 / 4)


def test_momentum_injected_without_a_history_is_nan():
    assert all(np.isnan(v) for v in momentum_injected(Snapshot(m=np.ones(2)), 1.0).values())


def _rows(values, tolerance=1.0):
    """One experiment, measure 'a' of run 'r' at the mean spacings and values given; a reported measure too."""
    return ([{"experiment": "e", "measure": "a", "run": "r", "mean_spacing": dx, "value": v, "tolerance": tolerance,
              "in_rule": True} for dx, v in values.items()]
            + [{"experiment": "e", "measure": "p", "run": "r", "mean_spacing": dx, "value": 1e3 * dx, "tolerance": None,
                "in_rule": False} for dx in values])


def test_default_is_the_coarsest_within_the_finest_tolerance():
    rows = _rows({0.01: 5.0, 0.02: 5.5, 0.04: 5.9, 0.08: 7.0})
    assert default_resolution(rows) == {"e": 0.04}
    by = {(r["measure"], r["mean_spacing"]): r for r in rows}
    assert by["a", 0.08]["within"] is False and by["a", 0.04]["within"] is True and by["a", 0.04]["default"]
    assert by["p", 0.08]["within"] is None          # reported only: no part in the rule


def test_a_coarse_resolution_agreeing_by_chance_is_not_the_default():
    assert default_resolution(_rows({0.01: 5.0, 0.02: 5.5, 0.04: 7.0, 0.08: 5.2})) == {"e": 0.02}
    assert default_resolution(_rows({0.01: 5.0, 0.02: 6.5, 0.04: 5.0})) == {"e": 0.01}


def test_the_tolerance_is_the_finest_resolutions():
    rows = _rows({0.01: 5.0, 0.02: 5.5})
    rows[1]["tolerance"] = 0.1                      # the coarse row's own tolerance does not decide
    assert default_resolution(rows) == {"e": 0.02}


@pytest.fixture(scope="module")
def studies_run(tmp_path_factory):
    """Both quick studies in one fresh copy, so its engine compiles once for the two."""
    return quick_target(tmp_path_factory, "studies", "convergence", "density_tolerance")


@pytest.fixture(scope="module")
def convergence_run(studies_run):
    return studies_run


@pytest.fixture(scope="module")
def tolerance_run(studies_run):
    return studies_run


def study_table(study_run, study):
    """(workdir, its quick results, the study's table) of a quick study run."""
    workdir = study_run[0]
    results = workdir / QUICK_RESULTS
    return workdir, results, json.loads((results / f"{study}.json").read_text())


def test_quick_convergence_tables_every_resolution_and_states_the_default(convergence_run):
    workdir, results, table = study_table(convergence_run, "convergence")
    with open(results / "convergence.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == len(table["rows"])
    quick = yaml.safe_load((workdir / "config" / "quick.yaml").read_text())["convergence"]
    for experiment, spec in quick.items():
        mine = [r for r in table["rows"] if r["experiment"] == experiment]
        assert sorted({tuple(r["settled_count"]) for r in mine}) == sorted(map(tuple, spec["counts"]))
        assert {r["measure"] for r in mine} >= {"momentum"}
        default = table["default"][experiment]
        assert list(default["settled_count"]) in spec["counts"]
        assert default["mean_spacing"] == pytest.approx(min(r["mean_spacing"] for r in mine if r["default"]))
        # the stated default is the rule's, recomputed from the table's own numbers
        assert default_resolution([dict(r) for r in mine]) == {experiment: default["mean_spacing"]}
    assert (results / "figures" / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_quick_convergence_leaves_committed_files_and_reruns_nothing(convergence_run):
    workdir, _, before = convergence_run
    assert snapshot(workdir) == before
    assert "Nothing to be done" in snakemake(workdir, "-n", *QUICK, "--", "convergence")


@pytest.mark.parametrize("target, bad, words", [
    ("convergence", "convergence: {hydrostatic: {counts: [[100, 0], [200, 25]]}}\n", "convergence.hydrostatic.counts"),
    ("density_tolerance", "density_tolerance: {hydrostatic: {tolerances: [1.0e-3, 2.0]}}\n",
     "density_tolerance.hydrostatic.tolerances"),
    ("density_tolerance", "density_tolerance: {isolated_wave: {tolerances: [1.0e-3, 1.0e-4], sweep: {variable_h: [false]}}}\n",
     "density_tolerance.isolated_wave"),
])
def test_a_bad_study_config_is_one_line(tmp_path, target, bad, words):
    workdir = copy_workflow(tmp_path)
    (workdir / "bad.yaml").write_text(bad)
    proc = run(workdir, sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", "bad.yaml", "--", target)
    assert proc.returncode != 0
    lines = [line for line in (proc.stdout + proc.stderr).splitlines() if line.startswith("spmrepro: error:")]
    assert len(lines) == 1 and words in lines[0], proc.stdout + proc.stderr


def _hydrostatic_file(path, count, centre, **more):
    """A hydrostatic data file of one run at particles.settled.count `count` (box 4 x 0.5), with the run measures
    `more`."""
    run_ = {"xi": 1.0, "beta": 0.1, "particles": count[0] * count[1], "settled_count": list(count),
            "mean_spacing": (2.0 / (count[0] * count[1])) ** 0.5, "median_residual_centre": centre,
            "median_residual_tails": -centre, "momentum_max": 1e-4, **more}
    save_scan(path, "hydrostatic", {"kind": "hydrostatic"},
              {"residual": np.array([[-0.5, 0.5]]), "measures": measures_array({"runs": [run_]})})
    return str(path)


def test_table_from_data_files_and_bad_inputs_are_one_line(tmp_path):
    coarse = _hydrostatic_file(tmp_path / "coarse.npz", (50, 6), -0.050)
    fine = _hydrostatic_file(tmp_path / "fine.npz", (100, 12), -0.045)
    out = tmp_path / "t.json"
    proc = run(tmp_path, SPMREPRO, "pipeline", "convergence", "table", coarse, fine, "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    table = json.loads(out.read_text())
    assert table["default"]["hydrostatic"]["settled_count"] == [50, 6]     # 0.5 % apart, one line width is 1 %
    for args, words in (([fine, fine, "-o", str(tmp_path / "d.json")], "two hydrostatic data files"),
                        ([fine, "-o", str(tmp_path / "t.txt")], "--output"),
                        ([str(tmp_path / "none.npz"), "-o", str(tmp_path / "n.json")], "file not found")):
        proc = run(tmp_path, SPMREPRO, "pipeline", "convergence", "table", *args)
        assert proc.returncode == 2 and proc.stderr.startswith("spmrepro: error:") and words in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "d.json").exists() and not (tmp_path / "n.json").exists()


def test_the_density_tolerance_axis_picks_the_loosest_within_the_tightests_tolerance():
    rows = [{"experiment": "e", "measure": "a", "run": "r", "density_tolerance": tol, "value": v, "tolerance": 0.1,
             "in_rule": True} for tol, v in {1e-6: 1.0, 1e-5: 1.0, 1e-4: 1.05, 1e-3: 1.3, 1e-2: 1.05}.items()]
    assert default_level(rows, "density_tolerance") == {"e": 1e-4}    # 1e-2 agrees by chance past 1e-3
    assert [r["within"] for r in sorted(rows, key=lambda r: r["density_tolerance"])] == [True, True, True, False, True]


def test_quick_density_tolerance_runs_every_tolerance_and_states_the_default(tolerance_run):
    workdir, results, table = study_table(tolerance_run, "density_tolerance")
    assert table["axis"] == "density_tolerance"
    quick = yaml.safe_load((workdir / "config" / "quick.yaml").read_text())["density_tolerance"]
    assert set(quick) == {"isolated_wave", "colliding_flows", "hydrostatic"}
    for experiment, spec in quick.items():
        mine = [r for r in table["rows"] if r["experiment"] == experiment]
        assert sorted({r["density_tolerance"] for r in mine}) == sorted(spec["tolerances"])
        assert len({r["mean_spacing"] for r in mine}) == 1          # one resolution: the tolerance alone varies
        default = table["default"][experiment]
        assert default["density_tolerance"] in spec["tolerances"]
        assert default_level([dict(r) for r in mine], "density_tolerance") == {experiment: default["density_tolerance"]}
        # each level's run ran with its tolerance, and a tighter tolerance takes at least as many evaluations
        evaluations = {}
        for tol in spec["tolerances"]:
            run_dirs = list((results / "density_tolerance" / experiment / f"tol{tol:g}").glob("*/summary.json"))
            assert len(run_dirs) == 1
            summary = json.loads(run_dirs[0].read_text())
            assert summary["scene"]["physics"]["density_tolerance"] == tol and summary["scene"]["variable_h"]
            history = np.load(run_dirs[0].parent / "snapshot.npz")["history_density_iterations"]
            evaluations[tol] = history[1:].mean()
        tols = sorted(evaluations)
        assert evaluations[tols[0]] >= evaluations[tols[-1]] >= 1
        assert evaluations[tols[0]] > 1 or experiment == "isolated_wave", evaluations
    pulse = {r["measure"] for r in table["rows"] if r["experiment"] == "isolated_wave"}
    assert pulse == {"peak position", "peak height", "width", "peak vs linear"}
    assert (results / "figures" / "density_tolerance.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_quick_density_tolerance_starts_from_the_default_runs_particles_and_reruns_nothing(tolerance_run):
    workdir, log, before = tolerance_run
    assert snapshot(workdir) == before
    results = workdir / QUICK_RESULTS
    settled = sorted(p.relative_to(results).as_posix() for p in results.rglob("settled-*.npz")
                     if not p.is_relative_to(results / "convergence"))   # the convergence study settles its own
    assert settled == ["sim/colliding_flows/settled-truncated-gaussian.npz", "sim/hydrostatic/settled-truncated-gaussian.npz"]
    assert "Nothing to be done" in snakemake(workdir, "-n", *QUICK, "--", "density_tolerance")


def test_tolerance_table_from_data_files_and_a_file_without_tolerances(tmp_path):
    """(Run against this checkout's package: PYTHONPATH=ROOT.)"""
    tight = _hydrostatic_file(tmp_path / "tight.npz", (100, 12), -0.045, density_tolerance=1e-6)
    loose = _hydrostatic_file(tmp_path / "loose.npz", (100, 12), -0.047, density_tolerance=1e-3)
    out = tmp_path / "t.json"
    proc = run(ROOT, SPMREPRO, "pipeline", "convergence", "table", "--axis", "density_tolerance", loose, tight,
               "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    table = json.loads(out.read_text())
    assert table["axis"] == "density_tolerance"
    assert table["default"]["hydrostatic"]["density_tolerance"] == 1e-3     # 0.2 % apart, one line width is 1 %
    assert table["default"]["hydrostatic"]["finest_density_tolerance"] == 1e-6
    old = _hydrostatic_file(tmp_path / "old.npz", (100, 12), -0.045)
    proc = run(ROOT, SPMREPRO, "pipeline", "convergence", "table", "--axis", "density_tolerance", old, tight,
               "-o", str(tmp_path / "n.json"))
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "no measure density_tolerance" in proc.stderr and not (tmp_path / "n.json").exists()

