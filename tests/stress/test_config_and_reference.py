"""Classes 8 and 9 (conftest.CLASSES): pipeline config errors in one line naming the key; tampered reference files fail."""
import copy
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from spmrepro.config import load_config, validate_config
from spmrepro.errors import InputError

from .conftest import Outcome, assert_bad_input, spmrepro, tree

ROOT = Path(__file__).resolve().parents[2]
STORED = ROOT / "results" / "reference" / "linear.json"
pytestmark = pytest.mark.stress_quick


# -- 8: pipeline config ---------------------------------------------------------------------------------------
def _config():
    return load_config(ROOT / "config" / "config.yaml")


def _error(config) -> str:
    with pytest.raises(InputError) as err:
        validate_config(config)
    return str(err.value)


@pytest.mark.parametrize("change, expected", [
    (lambda c: c.update(results_dirr=c.pop("results_dir")), r"results_dirr: unknown key \(did you mean results_dir\?\)"),
    (lambda c: c["linear"]["lines"].update(n_kk=c["linear"]["lines"].pop("n_k")), r"linear\.lines\.n_kk: unknown key \(did you mean linear\.lines\.n_k\?\)"),
    (lambda c: c["linear"]["beta_scan"].update(beta_min=10.0, beta_max=0.1), r"linear\.beta_scan\.beta_min: 10\.0 is greater than beta_max"),
    (lambda c: c["linear"]["lines"].update(k_min=1), r"linear\.lines\.k_min: 1 is greater than or equal to the maximum"),
    (lambda c: c["linear"]["beta_scan"].update(k_min=1.0), r"linear\.beta_scan\.k_min"),
    (lambda c: c["linear"].update(map_standard=dict(c["linear"]["map_standard"], kernel="spline")), r"linear\.map_standard\.kernel: 'spline'"),
], ids=["top-level-typo", "nested-typo", "beta-range", "k_min-1-lines", "k_min-1-beta", "bad-kernel"])
def test_config_error_is_one_line_naming_the_key(record, change, expected):
    import re

    config = copy.deepcopy(_config())
    change(config)
    message = _error(config)
    record(8, Outcome(2, f"spmrepro: error: {message}"), f"config: {expected.split(':')[0].replace(chr(92), '')}")
    assert "\n" not in message and re.search(expected, message), message


@pytest.mark.parametrize("override, key", [
    ({"results_dirr": "x"}, "results_dirr"),
    ({"linear": {"beta_scan": {"beta_min": 10.0, "beta_max": 0.1}}}, "linear.beta_scan.beta_min"),
], ids=["typo", "beta-range"])
def test_snakemake_reports_one_line_first(tmp_path, record, override, key):
    """The pipeline itself (snakemake -n): the first line of the error names the key path."""
    extra = tmp_path / "bad.yaml"
    extra.write_text(yaml.safe_dump(override))
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(extra)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    lines = [line for line in (proc.stdout + proc.stderr).splitlines()
             if line and not line.startswith(("Using workflow specific profile", "Config file"))]
    record(8, Outcome(proc.returncode, lines[0] if lines else ""), f"snakemake -n --configfile with {key}")
    assert proc.returncode != 0 and len(lines) == 1 and lines[0].startswith(f"spmrepro: error: config: {key}:"), lines


def test_snakemake_refuses_a_duplicate_key(tmp_path, record):
    """Class 5 for the pipeline: snakemake's loader keeps the last of two equal keys; ours refuses them."""
    extra = tmp_path / "dup.yaml"
    extra.write_text("results_dir: results/quick\nresults_dir: results/other\n")
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(extra)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    lines = [line for line in (proc.stdout + proc.stderr).splitlines()
             if line and not line.startswith(("Using workflow specific profile", "Config file"))]
    record(5, Outcome(proc.returncode, lines[0] if lines else ""), "snakemake --configfile with a duplicate key")
    assert proc.returncode != 0 and len(lines) == 1, lines
    assert re.search(r"dup\.yaml.*duplicate key 'results_dir'", lines[0]), lines[0]


# -- 9: tampered reference files ---------------------------------------------------------------------------------
def _stored():
    return json.loads(STORED.read_text())


def _delete_one(ref):
    del ref["entries"][5]


def _delete_all(ref):
    ref["entries"] = []


def _raise_a_tolerance(ref):
    ref["entries"][0]["rtol"] = 0.5


def _raise_every_tolerance(ref):
    for e in ref["entries"]:
        e["rtol"], e["atol"] = 1.0, 1.0


def _text_value(ref):
    ref["entries"][3]["value"] = "1.5"


def _null_value(ref):
    ref["entries"][7]["value"] = None


def _moved_point(ref):
    ref["entries"][2]["params"]["kx"] *= 0.5


def _extra_entry(ref):
    extra = copy.deepcopy(ref["entries"][0])
    extra["id"] += "/again"
    ref["entries"].append(extra)


def _entries_not_a_list(ref):
    ref["entries"] = {"a": 1}


TAMPERING = [_delete_one, _delete_all, _raise_a_tolerance, _raise_every_tolerance, _text_value, _null_value, _moved_point,
             _extra_entry, _entries_not_a_list]


@pytest.mark.parametrize("tamper", TAMPERING, ids=lambda f: f.__name__.strip("_"))
def test_tampered_reference_fails(tmp_path, record, tamper):
    ref = _stored()
    tamper(ref)
    path = tmp_path / "linear.json"
    path.write_text(json.dumps(ref))
    before = tree(tmp_path)
    outcome = spmrepro("check", "--reference", path, cwd=ROOT)
    record(9, outcome, f"linear.json: {tamper.__name__.strip('_').replace('_', ' ')}")
    assert_bad_input(outcome, r"reference: .*linear\.json", before, tmp_path)


def test_deleted_slow_peak_is_recomputed(tmp_path, record):
    """A refined slow peak is stored only where the map has one: deleting one makes check recompute it (a miss)."""
    ref = _stored()
    ref["entries"] = [e for e in ref["entries"] if e["id"] != "map_standard/xi1/slow_peak_refined"]
    path = tmp_path / "linear.json"
    path.write_text(json.dumps(ref))
    outcome = spmrepro("check", "--reference", path, "--only", "map_standard/xi1/slow_peak", cwd=ROOT)
    record(9, outcome, "linear.json: a refined slow peak deleted", outcome.stderr.splitlines()[0] if outcome.stderr else "")
    assert outcome.exit_code == 1 and "MISS map_standard/xi1/slow_peak_refined: stored 'absent" in outcome.stderr
