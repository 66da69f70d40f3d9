"""The accuracy-cost atlas: its measures on known inputs, and the quick pipeline end to end."""
import csv
import json
import math
import subprocess

import numpy as np
import pytest
import yaml
from test_pipeline import QUICK, QUICK_RESULTS, SPMREPRO, quick_target, snakemake, snapshot

from spmrepro.atlas.linear import lattice_neighbours, worst_errors
from spmrepro.atlas.pareto import pareto_front
from spmrepro.atlas.pulse import convergence_order, pulse_runs, relative_l1, run_overrides, tolerance_axis_runs
from spmrepro.atlas.report import BEGIN, END, comparison_sentence, pulse_lines, recommendation_table
from spmrepro.atlas.treatment import TREATMENTS, overrides, treatment
from spmrepro.config import load_schema
from spmrepro.errors import InputError
from spmrepro.experiments.isolated_wave import exact_velocity
from spmrepro.experiments.snapshot import Snapshot

PULSE = {"amplitude": 0.01, "width": 0.1, "half_length": 1.0, "rows": 4, "t_end": 0.4, "step_cap": 3.0, "columns": [100, 200],
         "configurations": [{"kernel": ["cubic"], "h_over_dx": [1.2], "xi": [0.5], "stress": ["central"], "beta": [0.1]}]}


def pulse_snapshot(columns, shift=0.0):
    """A lattice snapshot of the pulse scene whose v_x is the exact solution at t_end, moved by `shift`."""
    rows, dx = PULSE["rows"], 2.0 / columns
    x = (np.arange(columns) + 0.5) * dx - 1.0
    y = (np.arange(rows) + 0.5) * dx - 0.5 * rows * dx
    xx, yy = np.meshgrid(x, y, indexing="ij")
    pos = np.column_stack([xx.ravel(), yy.ravel()])
    v = np.zeros_like(pos)
    v[:, 0] = exact_velocity(pos[:, 0] - shift, PULSE["t_end"], PULSE["amplitude"], PULSE["width"])
    snap = Snapshot({"x": pos, "v": v})
    snap.t, snap.path = PULSE["t_end"], "synthetic"
    snap.scene = {"box": {"lo": [-1.0, -0.5 * rows * dx], "hi": [1.0, 0.5 * rows * dx]}, "h_fact": 1.2,
                  "particles": {"lattice": [columns, rows]},
                  "initial": {"pulse": {"amplitude": PULSE["amplitude"], "width": PULSE["width"]}}}
    return snap


def test_l1_is_zero_for_the_exact_solution():
    assert relative_l1(pulse_snapshot(200)) == 0.0


def test_l1_of_a_shifted_pulse_is_twice_the_shift():
    """E = (1/L) int_0^L |f(x - d) - f(x)| dx / 1 -> d int |f'| dx = 2 d for a unit bump on L = 1."""
    shift = 1e-3
    assert relative_l1(pulse_snapshot(2000, shift)) == pytest.approx(2 * shift, rel=1e-2)


def test_convergence_order_of_a_synthetic_sequence():
    dx = np.array([0.04, 0.02, 0.01])
    assert convergence_order(dx, 3.0 * dx ** 2) == pytest.approx(2.0, abs=1e-12)
    assert math.isnan(convergence_order(dx[:1], dx[:1]))


def test_pareto_front_keeps_the_non_dominated_points_in_cost_order():
    cost = [1.0, 2.0, 3.0, 1.5, 4.0, np.nan]
    error = [0.5, 0.1, 0.2, 0.6, 0.01, 0.0]
    assert pareto_front(cost, error).tolist() == [0, 1, 4]


def test_lattice_neighbours_from_the_support():
    assert lattice_neighbours("cubic", 1.0) == 8          # r < 2 dx: the 3 x 3 block less the particle
    assert lattice_neighbours("quintic", 1.0) == 24       # r^2 < 9: shells r^2 = 1, 2, 4, 5, 8 of 4, 4, 4, 8, 4


def test_linear_errors_report_instability_as_such():
    """W_4 at h = dx, xi = 1, beta = 0.01 is unstable (paper §4.1, Fig 2): omega^2 < 0, not an error value;
    the Gaussian at h = 1.5 dx, xi = 1/2 is accurate to a few 1e-5 at long wavelengths."""
    bad = worst_errors("cubic", 1.0, 0.01, 1.0, n_k=8, n_theta=10)
    assert bad[("slow", "long")][1] and math.isnan(bad[("slow", "long")][0])
    good = worst_errors("gaussian", 1.5, 0.01, 0.5, n_k=8, n_theta=10)
    assert not good[("slow", "long")][1] and good[("slow", "long")][0] < 1e-4


def test_pulse_runs_are_the_product_times_the_resolutions():
    runs = pulse_runs(PULSE)
    assert sorted(runs) == ["cubic_h1.2_xi0.5_central_beta0.1_n100", "cubic_h1.2_xi0.5_central_beta0.1_n200"]
    sets = run_overrides(PULSE, runs["cubic_h1.2_xi0.5_central_beta0.1_n200"])
    assert "particles.lattice=[200, 4]" in sets and "box.hi=[1.0, 0.02]" in sets
    # 3 x t_end c_f / (0.3 h): c_f = sqrt(21) at beta = 0.1, h = 1.2 dx = 0.012
    assert f"run.max_steps={math.ceil(3 * 0.4 * math.sqrt(21) / (0.3 * 1.2 * 0.01))}" in sets


def test_the_tolerance_axis_runs_one_configuration_with_variable_h_at_each_tolerance():
    from spmrepro.sim.scene import apply_overrides, build_scene, read_scene_yaml

    atlas = {"pulse": PULSE, "density_tolerance": {"tolerances": [1e-2, 1e-6], "kernel": "quintic", "h_over_dx": 1.2,
                                                   "xi": 0.5, "stress": "central", "beta": 0.1, "columns": 50}}
    runs = tolerance_axis_runs(atlas)
    assert sorted(runs) == ["quintic_h1.2_xi0.5_central_beta0.1_n50_variable-h_tol0.01",
                            "quintic_h1.2_xi0.5_central_beta0.1_n50_variable-h_tol1e-06"]
    assert tolerance_axis_runs({"pulse": PULSE}) == {}
    sets = run_overrides(PULSE, runs["quintic_h1.2_xi0.5_central_beta0.1_n50_variable-h_tol1e-06"])
    scene = build_scene(apply_overrides(read_scene_yaml("config/scenes/isolated-wave.yaml"), sets))
    assert scene.physics.variable_h and scene.physics.density_tolerance == 1e-6
    # the constant-h runs' assignments are those they always had
    assert not any("variable_h" in a or "density_tolerance" in a for a in run_overrides(PULSE, next(iter(pulse_runs(PULSE).values()))))


def test_a_table_without_tolerance_rows_draws_the_committed_figure(tmp_path):
    """The density-tolerance axis adds a row to the figure only when the table has tolerance rows: the committed
    table, which has none, still draws the committed figure, byte for byte."""
    from spmrepro.atlas.figure import draw
    from spmrepro.atlas.table import read_table

    out = tmp_path / "accuracy_cost.png"
    draw(read_table("results/accuracy_cost.csv"), [str(out)], 0.01)
    assert out.read_bytes() == open("results/figures/accuracy_cost.png", "rb").read()


def test_each_stress_label_sets_its_scene_and_reads_back_from_the_built_scene():
    """label -> --set assignments -> a scene built from them -> the run's resolved scene (as summary.json
    stores it) -> the same label; artificial-switch is artificial with the switch at its defaults."""
    from spmrepro.atlas.probe import probe_scene
    from spmrepro.sim.scene import build_scene

    assert overrides("artificial") == ["physics.stress=artificial"]
    assert overrides("artificial-switch") == ["physics.stress=artificial", "physics.viscosity_switch={}"]
    for label in TREATMENTS:
        scene = build_scene(probe_scene("config/scenes/isolated-wave.yaml", "quintic", 1.2, label, 8))
        assert scene.physics.stress == label.removesuffix("-switch")
        assert (scene.physics.viscosity_switch is not None) == (label == "artificial-switch")
        stored = Snapshot()
        stored.scene = json.loads(json.dumps(scene.resolved))
        assert treatment(stored) == label
    odd = Snapshot()
    odd.scene = {"physics": {"stress": "artificial", "viscosity_switch": {"alpha_min": 0.05}}}
    with pytest.raises(InputError, match="none of the atlas's treatments"):
        treatment(odd)


def test_stress_labels_are_the_config_schema_and_the_existing_run_ids_keep_their_settings():
    schema = load_schema()
    assert schema["$defs"]["stress"]["enum"] == list(TREATMENTS)
    spec = {**PULSE, "configurations": [{"kernel": ["quintic"], "h_over_dx": [1.2], "xi": [0.5],
                                         "stress": ["artificial", "artificial-switch"], "beta": [0.1]}]}
    runs = pulse_runs(spec)
    assert sorted(runs) == ["quintic_h1.2_xi0.5_artificial-switch_beta0.1_n100",
                            "quintic_h1.2_xi0.5_artificial-switch_beta0.1_n200",
                            "quintic_h1.2_xi0.5_artificial_beta0.1_n100", "quintic_h1.2_xi0.5_artificial_beta0.1_n200"]
    plain = run_overrides(spec, runs["quintic_h1.2_xi0.5_artificial_beta0.1_n200"])
    switched = run_overrides(spec, runs["quintic_h1.2_xi0.5_artificial-switch_beta0.1_n200"])
    assert plain[2:5] == ["physics.xi=0.5", "physics.stress=artificial", "initial.magnetic_field.beta=0.1"]
    assert switched == plain[:4] + ["physics.viscosity_switch={}"] + plain[4:]


def test_the_report_names_each_treatment_by_its_scene_settings():
    rows = [{"part": "pulse", "kernel": "quintic", "h_over_dx": 1.2, "xi": 0.5, "beta": 0.1, "stress": stress,
             "columns": 80, "value": 0.5, "unstable": False, "step_seconds": 1.0, "wall_seconds": 2.0,
             "max_rss_mb": 100.0, "particles": 640, "steps": 200} for stress in ("artificial-switch", "artificial")]
    text = "\n".join(pulse_lines(rows, 0.01))
    assert ("artificial `physics.stress=artificial`; "
            "artificial-switch `physics.stress=artificial physics.viscosity_switch={}`.") in text
    assert "central" not in text


def _linear(entries):
    return {key: {"step": cost, "dt": 0.1, "cost": cost / 0.1, "neighbours": n, ("slow", "long"): slow,
                  ("fast", "long"): fast} for key, cost, n, slow, fast in entries}


def test_recommendation_is_the_cheapest_below_threshold_and_the_sentence_uses_the_table():
    linear = _linear([(("cubic", 1.2, 0.5, 0.01), 1.0, 20, (0.05, False), (0.001, False)),
                      (("quintic", 1.2, 0.5, 0.01), 2.0, 36, (0.005, False), (0.002, False)),
                      (("gaussian", 1.5, 0.5, 0.01), 8.0, 248, (0.0001, False), (0.0001, False)),
                      (("wendland-c2", 1.0, 0.5, 0.01), 0.5, 8, (math.nan, True), (0.001, False))])
    table = "\n".join(recommendation_table(linear, 0.01))
    assert "| 0.01 | long wavelengths (\\|k\\| -> 0) | quintic h=1.2dx, xi=0.5 |" in table and "2 of 4" in table
    sentence = comparison_sentence(linear, 0.01, 0.5, ["cubic", 1.2], ["quintic", 1.2])
    assert "costs 2x the cubic's" in sentence and "cuts" in sentence and "10x" in sentence
    assert "unstable" in comparison_sentence(linear, 0.01, 0.5, ["cubic", 1.2], ["wendland-c2", 1.0])


def test_a_run_a_guard_stops_is_an_unstable_row(tmp_path):
    """A pulse run below xi_min clumps (the tensile instability) and the clumping guard stops it, exit 3.
    In the atlas that is an outcome, not a failure: its summary.json says "stopped" and the table records
    the run as unstable with no error number, so a configuration on the edge (cubic h = dx at xi = 1/2
    clumps or grows depending on round-off) does not fail the whole rebuild."""
    from spmrepro.atlas.table import pulse_row

    out = tmp_path / "run"
    proc = subprocess.run([SPMREPRO, "simulate", "config/scenes/isolated-wave.yaml", "-o", str(out), "--no-progress",
                           "--threads", "1", "--set", "physics.xi=0.3", "--set", "initial.pulse.amplitude=1e-4"],
                          capture_output=True, text=True)
    assert proc.returncode == 3 and "tensile instability" in proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["end"] == "stopped" and summary["finished"] is False
    assert summary["message"] in proc.stderr and not (out / "snapshot.npz").exists()
    benchmark = tmp_path / "benchmark.tsv"
    benchmark.write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t150.0\n")
    row = pulse_row(out, benchmark)
    assert row["unstable"] is True and row["value"] is None
    assert row["steps"] == summary["steps"] > 0 and row["xi"] == 0.3 and row["seconds_per_particle_step"] is None
    assert row["wall_seconds"] == 12.5


def test_bad_spec_is_one_line_exit_2(tmp_path):
    out = tmp_path / "linear.json"
    proc = subprocess.run([SPMREPRO, "pipeline", "atlas", "linear", "--spec", '{"linear": {}}', "--output", str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert "accuracy_cost" in proc.stderr and not out.exists()


@pytest.fixture(scope="module")
def atlas_run(tmp_path_factory):
    return quick_target(tmp_path_factory, "atlas", "accuracy_cost")


def test_quick_atlas_measures_every_part(atlas_run):
    """The real code path at CI size: linear errors with probe costs, pulse runs with their own timers and
    benchmark files, a convergence order, the figure and the generated section."""
    workdir, _, _ = atlas_run
    results = workdir / QUICK_RESULTS
    with open(results / "accuracy_cost.csv") as handle:
        rows = list(csv.DictReader(handle))
    parts = {r["part"] for r in rows}
    assert parts == {"linear", "pulse", "order", "tolerance"}
    linear = [r for r in rows if r["part"] == "linear"]
    assert all(float(r["seconds_per_particle_step"]) > 0 for r in linear)
    assert all((r["value"] == "") == (r["unstable"] == "true") for r in linear)
    quick = yaml.safe_load((workdir / "config" / "quick.yaml").read_text())["accuracy_cost"]["density_tolerance"]
    tolerance = [r for r in rows if r["part"] == "tolerance"]
    for measure in ("probe_cost", "l1_relative"):
        mine = sorted((r for r in tolerance if r["measure"] == measure), key=lambda r: float(r["density_tolerance"]))
        assert [float(r["density_tolerance"]) for r in mine] == sorted(quick["tolerances"])
        assert all(r["kernel"] == quick["kernel"] and float(r["seconds_per_particle_step"]) > 0 for r in mine)
        evaluations = [float(r["density_iterations"]) for r in mine]
        assert evaluations[0] >= evaluations[-1] >= 1      # a tighter tolerance takes at least as many
    assert all(float(r["value"]) > 0 for r in tolerance)
    pulses = [r for r in rows if r["part"] == "pulse"]
    assert len(pulses) == 3 and all(float(r["wall_seconds"]) > 0 and float(r["max_rss_mb"]) > 0 for r in pulses)
    errors = [float(r["value"]) for r in sorted(pulses, key=lambda r: int(r["columns"]))]
    assert errors[0] > errors[1] > errors[2]              # the fixed-width pulse converges
    assert (results / "figures" / "accuracy_cost.png").stat().st_size > 0
    text = (results / "accuracy_cost.md").read_text()
    assert text.startswith(BEGIN) and END in text
    assert "**Density tolerance**" in text and all(f"| {t:g} |" in text for t in quick["tolerances"])


def test_quick_atlas_leaves_committed_files_and_reruns_nothing(atlas_run):
    workdir, _, before = atlas_run
    assert snapshot(workdir) == before
    assert "Nothing to be done" in snakemake(workdir, "-n", *QUICK, "--", "accuracy_cost")
