"""Stored reference numbers and the claims table. `test_reference_numbers_reproduce` is CI's reference check."""
import copy
import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from spmrepro.checks import claims as claims_module
from spmrepro.checks import reference as ref
from spmrepro.cli import cli
from spmrepro.linear.errata import ERRATA

ROOT = Path(__file__).resolve().parents[1]
STORED = ROOT / "results" / "reference" / "linear.json"


def run(args):
    return CliRunner().invoke(cli, args)


def test_reference_numbers_reproduce():
    """CI runs `spmrepro check` on the committed reference file: every stored number must reproduce."""
    result = run(["check", "--reference", str(STORED)])
    assert result.exit_code == 0, result.output
    assert "reference numbers reproduced" in result.output


def test_reference_covers_every_figure():
    entries = ref.read_reference(STORED)["entries"]
    figures = {e["figure"] for e in entries}
    assert figures == {"Figs 1, 2", "Fig 3", "Figs 4, 5", "Fig 12", "Fig 6", "Fig 7", "eq 26"}
    assert all(e["rtol"] > 0 and "params" in e for e in entries)
    kinds = {e["params"]["kind"] for e in entries}
    assert kinds == {"point", "map_peak", "slow_peak", "exchange", "beta_max", "xi_min"}


@pytest.fixture
def small_reference(tmp_path):
    """Three stored entries (a point, a map peak, a xi_min) so the perturbation tests stay fast."""
    entries = ref.read_reference(STORED)["entries"]
    pick = [next(e for e in entries if e["params"]["kind"] == kind) for kind in ("point", "map_peak", "xi_min")]
    path = tmp_path / "linear.json"
    path.write_text(json.dumps({"entries": pick}))
    return path, pick


def only(entries):
    return [arg for e in entries for arg in ("--only", e["id"])]


def test_check_passes_on_unperturbed_subset(small_reference, tmp_path):
    path, pick = small_reference
    report = tmp_path / "report.json"
    result = run(["check", "--reference", str(path), *only(pick), "--output", str(report)])
    assert result.exit_code == 0, result.output
    assert json.loads(report.read_text()) == {"reference": str(path), "checked": 3, "misses": 0}


def test_check_fails_listing_every_perturbed_number(small_reference, tmp_path):
    path, pick = small_reference
    perturbed = copy.deepcopy(pick)
    perturbed[0]["value"] *= 1 + 1e-6
    perturbed[2]["value"] += 1e-3
    path.write_text(json.dumps({"entries": perturbed}))
    report = tmp_path / "report.json"
    result = run(["check", "--reference", str(path), "-o", str(report), *only(pick)])
    assert result.exit_code == 1
    misses = [line for line in result.output.splitlines() if line.startswith("MISS")]
    assert len(misses) == 2
    for entry, line in zip((perturbed[0], perturbed[2]), misses):
        assert entry["id"] in line and repr(entry["value"]) in line and "tolerance atol" in line
    assert "2 of 3 reference numbers missed" in result.output
    assert not report.exists()


def test_check_missing_or_broken_reference_is_one_line(tmp_path):
    result = run(["check", "--reference", str(tmp_path / "none.json")])
    assert result.exit_code == 2 and result.output.count("\n") == 1 and "file not found" in result.output
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    result = run(["check", "--reference", str(broken)])
    assert result.exit_code == 2 and "is not a reference file" in result.output


def test_is_miss_tolerance():
    assert not ref.is_miss(1.0, 1.0 + 1e-9, 1e-8, 0.0)
    assert ref.is_miss(1.0, 1.0 + 1e-7, 1e-8, 0.0)
    assert ref.is_miss(float("nan"), 1.0, 1e-8, 0.0) and not ref.is_miss(float("nan"), float("nan"), 1e-8, 0.0)


def test_reference_update_refuses_without_data(tmp_path):
    result = run(["reference", "update", "--data-dir", str(tmp_path), "--output", str(tmp_path / "r.json")])
    assert result.exit_code == 2 and f"build them first: snakemake --cores 2 {tmp_path}/angle_xi1.npz" in result.output
    assert not (tmp_path / "r.json").exists()


@pytest.fixture
def claims_inputs(tmp_path, monkeypatch):
    """One data file and the claims the table is built from (the errata rows: no scan needed), so the
    test is about what `pipeline claims` writes where."""
    from spmrepro.linear.scans import save_scan

    data = tmp_path / "lines.npz"
    save_scan(data, "lines", {}, {"x": np.zeros(1)})
    rows = claims_module.errata_rows()
    monkeypatch.setattr(claims_module, "build_claims", lambda scans: list(rows))
    return data, rows


def test_claims_writes_each_output_in_the_format_its_suffix_names(claims_inputs, tmp_path):
    data, rows = claims_inputs
    result = run(["pipeline", "claims", str(data), "-o", str(tmp_path / "t.md"), "--output", str(tmp_path / "t.json")])
    assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "t.json").read_text())["claims"] == rows
    assert (tmp_path / "t.md").read_text().startswith("# Paper claims")
    assert run(["pipeline", "claims", str(data), "-o", str(tmp_path / "only.json")]).exit_code == 0
    assert (tmp_path / "only.json").is_file() and not (tmp_path / "only.md").exists()


def test_claims_default_outputs_and_a_bad_suffix(claims_inputs, tmp_path, monkeypatch):
    data, _ = claims_inputs
    monkeypatch.chdir(tmp_path)
    result = run(["pipeline", "claims", str(data), "-o", "claims.txt"])
    assert result.exit_code == 2
    assert result.stderr == "spmrepro: error: --output: claims.txt: the suffix says the format; use .md or .json\n"
    assert not (tmp_path / "results").exists() and not (tmp_path / "claims.txt").exists()
    assert run(["pipeline", "claims", str(data)]).exit_code == 0
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["claims.json", "claims.md"]


def test_committed_claims_table_is_consistent():
    table = json.loads((ROOT / "results" / "claims.json").read_text())
    rows = table["claims"]
    assert table["summary"] == claims_module.summary(rows)
    assert {r["verdict"] for r in rows} <= set(claims_module.VERDICTS)
    assert sum(r["verdict"] == "erratum" for r in rows) == len(ERRATA)
    for r in rows:
        assert r["statement"] and r["ours"] and r["tolerance"], r["id"]
        assert r["verdict"] == "erratum" or r["basis"], r["id"]        # every tolerance says where it comes from
    md = (ROOT / "results" / "claims.md").read_text()
    assert f"**{claims_module.summary_text(table['summary'])}**" in md
    assert md.startswith(f"# Paper claims: Iwasaki, sections {claims_module.covered_sections(rows)}\n")
    for section in ("3.1.1", "4.2", "5.1", "5.2", "5.3", "6.1", "6.2"):
        assert section in claims_module.covered_sections(rows)
    for r in rows:
        assert r["id"] in md


# a number: digits not glued to a name (W_4), a power (omega^2) or a fraction bar (c_a/2), nor a reference (Fig 6a, eq 36)
NUMBER = re.compile(r"(?<![\w^/.])(?<!Fig )(?<!Figs )(?<!eq )(?<!eqs )-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def unmatched_numbers(text, values):
    """Numbers stated in `text` that no entry of `values` rounds to (at the number's printed precision)."""
    missing = []
    for token in NUMBER.findall(text):
        mantissa, _, exponent = token.lower().partition("e")
        decimals = len(mantissa.partition(".")[2])
        half_unit = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
        if not any(abs(float(token) - v) <= half_unit * (1 + 1e-9) for v in values.values()):
            missing.append(token)
    return missing


def test_every_committed_claim_states_only_its_values():
    """Each row's `values` holds every number its `ours` text states (erratum rows state equations, no values)."""
    rows = json.loads((ROOT / "results" / "claims.json").read_text())["claims"]
    for r in rows:
        assert isinstance(r["values"], dict), r["id"]
        if r["verdict"] == "erratum":
            assert r["values"] == {}, r["id"]
            continue
        assert r["values"], r["id"]
        assert all(isinstance(v, float) and np.isfinite(v) for v in r["values"].values()), r["id"]
        assert unmatched_numbers(r["ours"], r["values"]) == [], r["id"]


def test_claim_text_is_formatted_from_its_values():
    r = claims_module.row("x", "s", "st", "p", "peak {peak:.4g} at |k| = {k:.3f}, W_4 omega^2", {"peak": 2.41054, "k": 0.41673},
                          "within {k:.2f}", True, "basis {peak:.1f}")
    assert r["ours"] == "peak 2.411 at |k| = 0.417, W_4 omega^2" and r["values"] == {"peak": 2.41054, "k": 0.41673}
    assert r["tolerance"] == "within 0.42" and r["basis"] == "basis 2.4"
    assert unmatched_numbers(r["ours"], r["values"]) == []
    assert unmatched_numbers("peak 2.411 of 19 rays", r["values"]) == ["19"]
    assert unmatched_numbers("peak 2.412", r["values"]) == ["2.412"]
    assert claims_module.key("err", "W_G", 0.1, "h", 1.2) == "err_W_G_0p1_h_1p2"


def test_claim_row_verdicts_follow_their_numbers():
    ok = claims_module.row("x", "4.2 / Fig 4", "st", "p", "o", {}, "t", True, "b")
    bad = claims_module.row("y", "5.1 / Fig 8", "st", "p", "o", {}, "t", False, "b")
    new = claims_module.finding("z", "3.1.1", "st", "not stated", "o {n:g}", {"n": 2}, "a finding")
    assert ok["verdict"] == "agrees" and bad["verdict"] == "disagrees" and new["verdict"] == "not stated"
    assert new["tolerance"] == "none: a finding" and new["ours"] == "o 2"
    md = claims_module.to_markdown([ok, bad, new], ["d.npz"])
    assert "**DISAGREES**" in md and "*not stated*" in md
    assert md.startswith("# Paper claims: Iwasaki, sections 3.1.1, 4.2, 5.1\n")
    assert "**1 agree, 1 disagree, 1 not stated (findings beyond the paper)**" in md
    assert claims_module.summary([ok, bad, new]) == {"agrees": 1, "disagrees": 1, "not stated": 1, "erratum": 0}


def test_ray_rise_detects_a_bump():
    """The monotonicity probe of the map claims sees an off-centre peak and passes a monotone map."""
    axis = (np.arange(40) + 0.5) / 20 - 1
    kx, ky = np.meshgrid(axis, axis, indexing="ij")
    k = np.hypot(kx, ky)

    class Map(dict):
        pass

    for field, expect_rise in ((1 - k, False), (np.exp(-((k - 0.4) / 0.1) ** 2), True)):
        scan = Map(kx=axis, ky=axis, slow_ratio=field[None], slow_stable=np.ones((1, 40, 40), bool))
        rise, _ = claims_module._ray_rise(scan, "slow", 0)
        assert (rise > claims_module._colour_step(field)) == expect_rise


def test_largest_rise_is_the_climb_above_the_running_minimum():
    """A rise is judged against a colour step or a line width, so it is the whole climb, not one step of it."""
    assert claims_module.largest_rise([3.0, 2.0, 1.0]) == (0.0, -1)
    rise, j = claims_module.largest_rise([3.0, 1.0, 1.2, 1.4, 1.3, 0.5, 0.7])
    assert rise == pytest.approx(0.4) and j == 3                    # 1.0 -> 1.4 in two steps of 0.2
    assert claims_module.largest_rise([np.nan, 2.0, np.nan, 2.5])[0] == pytest.approx(0.5)


def test_figure_resolution_units():
    assert claims_module.speed_line(np.array([0.5, 2.0]), np.array([1.0, np.nan])) == pytest.approx(0.01 * 1.05 * 2.0)
    assert claims_module._colour_step(np.array([[0.2, np.nan], [1.2, 0.7]])) == pytest.approx(0.1)


def test_wave_train_outline_and_lobes():
    """The outline of a wave train (the last x above a level) and the lobe it falls in, on a known train."""
    from spmrepro.checks import experiment_claims as xc

    class Scan(dict):
        spec = {"pulse": {"centre": 0.0, "amplitude": 0.01}}

    x = np.linspace(-1.0, 2.0, 3001)
    v = 0.005 * np.sin(2 * np.pi * x / 0.1) * np.exp(-((x - 1.0) / 0.3) ** 2)   # lobes 0.05 wide
    scan = Scan(x=x[None], vx=v[None])
    front = xc._front(scan, 0, 0.1)
    assert 1.3 < front < 1.5 and np.all(np.abs(v[x > front + 1e-9]) <= 0.1 * 0.005)
    assert xc._lobe(scan, 0, front) == pytest.approx(0.05, abs=2e-3)


def test_experiment_data_without_a_needed_measure_is_refused():
    """A data file analysed before a measure the rows read existed: one error naming it and the remedy."""
    from spmrepro.checks import experiment_claims as xc
    from spmrepro.errors import InputError

    scan = {"measures": json.dumps({"runs": [{"xi": 1.0, "kernel": "quintic", "peak_x": 0.7}]})}
    with pytest.raises(InputError, match=r"isolated_wave.npz has no measure fwhm, fwhm_exact, peak_x_linear, variable_h; remake it with "
                                         r"spmrepro pipeline analyse isolated_wave"):
        xc.experiment_claims({"isolated_wave": scan})


def test_residual_scatter_ignores_a_smooth_bowl_and_profile_bins_it():
    from spmrepro.checks import experiment_claims as xc

    class Scan(dict):
        spec = {"half_width": 2.0}

    rng = np.random.default_rng(1)
    x = np.sort(rng.uniform(-2, 2, 4000))
    res = 0.02 * (x / 2) ** 2 - 0.01 + 1e-4 * rng.standard_normal(x.size)     # a bowl and a 1e-4 scatter
    walls = np.abs(x) > 1.8
    res[walls] += 0.05 * rng.standard_normal(walls.sum())                      # the wall layer: not scatter
    scan = Scan(x=x[None], residual=res[None], wall_layer=walls[None].astype(float))
    assert xc._residual_scatter(scan, 0) == pytest.approx(1e-4, rel=0.1)
    edges, profile = xc._residual_profile(scan, 0)
    assert list(edges) == [0.0, 0.5, 1.0, 1.5, 2.0] and profile == sorted(profile)
    assert profile[0] == pytest.approx(-0.01 + 0.02 * 0.25 ** 2 / 4, abs=5e-4)


def test_front_pixels_mark_a_step_and_its_neighbours():
    from spmrepro.checks import experiment_claims as xc

    m = np.ones((20, 20))
    m[10:, :] = 3.0
    front = xc._front_pixels(m, 1.0, 1)
    assert front[9:11].all() and not front[1:9].any() and not front[11:19].any()
    assert front[0].all() and front[19].all()                       # the box is periodic: the step wraps round


def test_an_upstream_disturbance_is_one_fig9_could_show():
    """The colliding flows' rows count a disturbance ahead of the shock when its 5 % front is beyond 4 h and it
    deviates there by more than one line width of Fig 9's density axis (0 to rho_2 = 16: 16 %)."""
    from spmrepro.checks import experiment_claims as xc

    run = {"disturbance_x": 0.05 + 4.5 * 0.006, "shock_x_exact": 0.05, "h_upstream": 0.006,
           "plateau_exact": 16.0, "inflow_density": 1.0}
    assert xc._visible_line(run) == pytest.approx(0.16)
    assert not xc._upstream({**run, "ahead_deviation": 0.058})     # a dip the paper's eye could not see
    assert xc._upstream({**run, "ahead_deviation": 0.57})          # a train it saw
    assert not xc._upstream({**run, "disturbance_x": 0.05 + 3.5 * 0.006, "ahead_deviation": 0.57})
