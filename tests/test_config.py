"""Config validation: the shipped configs pass; a bad config fails with one message naming the key."""
import copy
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from spmrepro.cli import cli
from spmrepro.config import DEFAULT_CONFIG, atomic_path, load_config, merge, validate_config, validate_job
from spmrepro.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
FULL = ROOT / DEFAULT_CONFIG
QUICK = ROOT / "config" / "quick.yaml"


@pytest.fixture(scope="module")
def config():
    return load_config(FULL)


def test_shipped_configs_are_valid(config):
    assert set(config["linear"]) >= {"angle_xi1", "map_standard", "map_morris", "lines", "beta_scan", "stability"}
    quick = load_config(FULL, overrides=[QUICK])
    assert quick["linear"]["map_standard"]["n_grid"] < config["linear"]["map_standard"]["n_grid"]
    # the override shrinks grids but keeps the physics of every job
    assert quick["linear"]["map_standard"]["beta"] == config["linear"]["map_standard"]["beta"]


def test_merge_is_recursive():
    assert merge({"a": {"b": 1, "c": 2}}, {"a": {"c": 3}}) == {"a": {"b": 1, "c": 3}}


def _mutated(config, path, value=None, delete=False):
    bad = copy.deepcopy(config)
    node = bad
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return bad


@pytest.mark.parametrize("path, value, delete, expected", [
    (("linear", "map_standard", "kernel"), "spline", False, "linear.map_standard.kernel: 'spline' is not one of"),
    (("linear", "lines", "n_k"), "many", False, "linear.lines.n_k: 'many' is not of type 'integer'"),
    (("linear", "beta_scan", "xi"), 1.5, False, "linear.beta_scan.xi: 1.5 is greater than the maximum of 1"),
    (("linear", "map_morris", "h_over_dx"), -1.2, False, "linear.map_morris.h_over_dx: -1.2 is less than or equal"),
    (("linear", "lines", "beta"), None, True, "linear.lines.beta: missing required key"),
    (("linear", "stability"), None, True, "linear.stability: missing required key"),
    (("linear", "lines", "colour"), "red", False, "linear.lines.colour: unknown key"),
])
def test_bad_config_names_the_key(config, path, value, delete, expected):
    with pytest.raises(InputError) as err:
        validate_config(_mutated(config, path, value, delete))
    assert expected in str(err.value)
    assert "\n" not in str(err.value)


def test_malformed_and_missing_files(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("linear:\n  lines: {kind: line\n")
    with pytest.raises(InputError, match=r"broken.yaml: malformed YAML \(line"):
        load_config(broken)
    with pytest.raises(InputError, match="file not found"):
        load_config(tmp_path / "absent.yaml")


def test_job_validation_rejects_unknown_kind():
    with pytest.raises(InputError, match=r"linear.x.kind: 'spiral' is not one of"):
        validate_job({"kind": "spiral"}, name="linear.x")


def test_scan_cli_bad_config_one_line_no_output(tmp_path, config):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_mutated(config, ("linear", "lines", "kernel"), "sinc")))
    out = tmp_path / "lines.npz"
    result = CliRunner().invoke(cli, ["pipeline", "scan", "lines", "--config", str(bad), "--output", str(out)])
    assert result.exit_code == 2
    assert result.output.strip().count("\n") == 0
    assert "linear.lines.kernel: 'sinc'" in result.output
    assert not out.exists() and not list(tmp_path.glob(".lines*"))


def test_snakemake_rejects_bad_config_at_load_time(tmp_path, config):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"linear": {"map_standard": {"kernel": "sinc"}}}))
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", str(bad)],
                          cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode != 0
    assert "sinc" in proc.stdout + proc.stderr


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)], ids=["022", "077", "002"])
def test_outputs_get_the_usual_mode(tmp_path, config, umask, mode):
    """atomic_path's file gets 0666 minus the umask, written directly and through `pipeline scan`."""
    spec = {**config["linear"]["stability"], "kernels": ["cubic"], "h_over_dx": [1.2], "beta": [0.1], "n_grid": 8}
    old = os.umask(umask)
    try:
        with atomic_path(tmp_path / "plain.txt") as tmp:
            tmp.write_text("x")
        result = CliRunner().invoke(cli, ["pipeline", "scan", "stability", "--spec", json.dumps(spec),
                                          "--output", str(tmp_path / "stability.npz")])
    finally:
        os.umask(old)
    assert result.exit_code == 0, result.output
    for name in ("plain.txt", "stability.npz"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == mode
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plain.txt", "stability.npz"]
