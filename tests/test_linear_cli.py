"""The `spmrepro linear` contract through click's CliRunner, bad input included."""
import json

import pytest
from click.testing import CliRunner

from spmrepro.cli import cli

POINT = ["linear", "point", "--kernel", "gaussian", "--h-over-dx", "1.2", "--beta", "0.1", "--xi", "1",
         "--kx", "0.4", "--ky", "0"]
MODE_KEYS = {"omega2", "phase_velocity", "exact_phase_velocity", "ratio", "stable", "compressible"}


def run(args):
    return CliRunner().invoke(cli, args, catch_exceptions=False)


def test_point_json_contract():
    result = run(POINT + ["--json"])
    assert result.exit_code == 0
    out = json.loads(result.output)
    assert set(out) == {"kernel", "h_over_dx", "beta", "xi", "kx", "ky", "formulation", "norm", "h_mode", "xi_form",
                        "modes"}
    assert (out["h_mode"], out["xi_form"]) == ("constant", "symmetric")
    assert set(out["modes"]) == {"fast", "slow"}
    for mode in out["modes"].values():
        assert set(mode) == MODE_KEYS
    slow = out["modes"]["slow"]
    assert slow["compressible"] and slow["stable"]
    assert slow["ratio"] == pytest.approx(slow["phase_velocity"] / slow["exact_phase_velocity"])
    assert out["modes"]["fast"]["omega2"] >= slow["omega2"]


def test_unstable_mode_has_null_velocity():
    args = ["linear", "point", "--kernel", "cubic", "--h-over-dx", "1.2", "--beta", "0.1", "--xi", "0.4",
            "--kx", "1", "--ky", "0", "--json"]
    out = json.loads(run(args).output)
    unstable = [m for m in out["modes"].values() if not m["stable"]]
    assert unstable and all(m["phase_velocity"] is None and m["ratio"] is None for m in unstable)


def test_exact_zero_speed_gives_null_ratio():
    args = ["linear", "point", "--kernel", "gaussian", "--h-over-dx", "2", "--beta", "0.1", "--xi", "1",
            "--kx", "0", "--ky", "0.1", "--json"]
    slow = json.loads(run(args).output)["modes"]["slow"]
    assert slow["exact_phase_velocity"] == 0 and slow["ratio"] is None


def test_points_matches_point(tmp_path):
    requests = [
        {"kernel": "gaussian", "h_over_dx": 1.2, "beta": 0.1, "xi": 1, "kx": 0.4, "ky": 0},
        {"kernel": "cubic", "h_over_dx": 1.0, "beta": 0.01, "xi": 0.5, "kx": 0.2, "ky": 0.3, "formulation": "morris"},
        {"kernel": "gaussian", "h_over_dx": 1.2, "beta": 0.1, "xi": 1, "kx": 0.1, "ky": 0.1, "norm": "dx2"},
    ]
    path = tmp_path / "in.json"
    path.write_text(json.dumps(requests))
    result = run(["linear", "points", str(path), "--json"])
    assert result.exit_code == 0
    out = json.loads(result.output)
    assert len(out) == 3 and out[1]["formulation"] == "morris" and out[2]["norm"] == "dx2"
    assert out[0] == json.loads(run(POINT + ["--json"]).output)
    from_stdin = CliRunner().invoke(cli, ["linear", "points", "-", "--json"], input=json.dumps(requests))
    assert from_stdin.exit_code == 0 and json.loads(from_stdin.stdout) == out


def test_points_prints_a_table_without_json(tmp_path):
    path = tmp_path / "in.json"
    path.write_text(json.dumps([{"kernel": "gaussian", "h_over_dx": 1.2, "beta": 0.1, "xi": 1, "kx": 0.4, "ky": 0}]))
    result = run(["linear", "points", str(path)])
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert lines[0] == "gaussian h/dx=1.2 beta=0.1 xi=1 k=(0.4, 0) pi/dx [standard, norm=sph]"
    assert [line.split()[0] for line in lines[1:]] == ["fast", "slow"]


@pytest.mark.parametrize("change,needle", [
    (("--kernel", "spline"), "kernel"),
    (("--h-over-dx", "0"), "h_over_dx"),
    (("--h-over-dx", "-1"), "h_over_dx"),
    (("--beta", "-0.1"), "beta"),
    (("--xi", "1.5"), "xi"),
    (("--kx", "1.2"), "kx"),
    (("--ky", "-3"), "ky"),
    (("--h-over-dx", "abc"), "--h-over-dx"),
    (("--h-mode", "adaptive"), "--h-mode"),
    (("--xi-form", "ndspmhd"), "--xi-form"),
])
def test_bad_point_input(change, needle):
    args = list(POINT) if change[0] in POINT else POINT + [change[0], ""]
    i = args.index(change[0])
    args[i + 1] = change[1]
    result = CliRunner().invoke(cli, args + ["--json"])
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and change[1] in lines[0]
    assert "Traceback" not in result.output


def test_zero_wavevector_is_rejected():
    args = list(POINT)
    args[args.index("--kx") + 1] = "0"
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2 and "k = 0" in result.output


@pytest.mark.parametrize("content,needle", [
    ("[{\"kernel\": ", "not valid JSON"),
    ("{\"kernel\": \"cubic\"}", "JSON list"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5}]", "requests[0]: missing key 'ky'"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0, \"q\": 1}]", "unknown key 'q'"),
    ("[{\"kernel\": \"nope\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0}]", "requests[0]: kernel"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": \"1\", \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0}]", "h_over_dx must be a number"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0, \"h_mode\": \"grad-h\"}]",
     "requests[0]: h_mode: unknown smoothing-length mode 'grad-h'"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0, \"lattice\": [\"sc\"]}]",
     "requests[0]: lattice must be a string"),
    ("[{\"kernel\": [\"cubic\"], \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0}]",
     "requests[0]: kernel must be a string"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0, \"lattice\": \"sc\", "
     "\"field\": {\"x\": 1}}]", "requests[0]: field: expected a list of numbers"),
    ("[{\"kernel\": \"cubic\", \"h_over_dx\": 1, \"beta\": 0.1, \"xi\": 1, \"kx\": 0.5, \"ky\": 0, \"lattice\": \"hex\"}]",
     "requests[0]: lattice: unknown lattice 'hex'"),
])
def test_bad_points_file(tmp_path, content, needle):
    path = tmp_path / "in.json"
    path.write_text(content)
    result = CliRunner().invoke(cli, ["linear", "points", str(path), "--json"])
    assert result.exit_code == 2 and needle in result.output
    assert len(result.output.strip().splitlines()) == 1
    from_stdin = CliRunner().invoke(cli, ["linear", "points", "-", "--json"], input=content)
    assert from_stdin.exit_code == 2 and needle in from_stdin.stderr


def test_missing_points_file(tmp_path):
    result = CliRunner().invoke(cli, ["linear", "points", str(tmp_path / "none.json")])
    assert result.exit_code == 2 and result.stderr == f"spmrepro: error: REQUESTS.json: file not found: {tmp_path / 'none.json'}\n"
    result = CliRunner().invoke(cli, ["linear", "points"])
    assert result.exit_code == 2 and "Missing argument 'REQUESTS.json'" in result.stderr


def test_variable_h_point_is_the_solvers():
    from spmrepro.linear import dispersion

    out = json.loads(run(POINT + ["--h-mode", "variable", "--xi-form", "paper", "--json"]).output)
    assert (out["h_mode"], out["xi_form"]) == ("variable", "paper")
    res = dispersion("gaussian", 1.2, 0.1, 1.0, [0.4], [0.0], h_mode="variable", xi_form="paper")
    assert out["modes"]["slow"]["omega2"] == float(res.slow.omega2[0])
    assert out["modes"]["slow"]["omega2"] != json.loads(run(POINT + ["--json"]).output)["modes"]["slow"]["omega2"]
    table = run(POINT + ["--h-mode", "variable"]).output.splitlines()[0]
    assert table.endswith("[standard, norm=sph, variable h, xi_form=symmetric]")


def test_point_on_other_lattices():
    """--lattice, --kz and --field take the general solver; its JSON adds lattice, field (normalised), kz in
    3D and the alfven mode; the numbers are spmrepro.linear.lattice_dispersion's."""
    from spmrepro.linear import lattice_dispersion

    hexagonal = json.loads(run(POINT + ["--lattice", "hexagonal", "--json"]).output)
    assert hexagonal["lattice"] == "hexagonal" and hexagonal["field"] == [1.0, 0.0] and "kz" not in hexagonal
    assert set(hexagonal["modes"]) == {"fast", "slow"}
    args = ["linear", "point", "--kernel", "cubic", "--h-over-dx", "1.2", "--beta", "0.1", "--xi", "0.5",
            "--kx", "0.4", "--ky", "0.1", "--kz", "0.2", "--lattice", "fcc", "--field", "1,1,1", "--json"]
    out = json.loads(run(args).output)
    assert set(out["modes"]) == {"fast", "alfven", "slow"} and out["kz"] == 0.2
    assert out["field"] == pytest.approx([3 ** -0.5] * 3)
    res = lattice_dispersion("fcc", "cubic", 1.2, 0.1, 0.5, [0.4, 0.1, 0.2], field=(1, 1, 1))
    for name in ("fast", "alfven", "slow"):
        assert out["modes"][name]["omega2"] == float(res.modes[name].omega2)
    square = json.loads(run(POINT + ["--lattice", "square", "--field", "1,0", "--json"]).output)
    plain = json.loads(run(POINT + ["--json"]).output)
    for name in ("fast", "slow"):
        assert square["modes"][name]["omega2"] == pytest.approx(plain["modes"][name]["omega2"], rel=1e-13)


def test_points_take_lattice_keys(tmp_path):
    requests = [
        {"kernel": "quintic", "h_over_dx": 1.2, "beta": 0.1, "xi": 0.5, "kx": 0.4, "ky": 0.0, "lattice": "bcc",
         "kz": 0.3, "field": [0, 0, 1]},
        {"kernel": "quintic", "h_over_dx": 1.2, "beta": 0.1, "xi": 0.5, "kx": 0.4, "ky": 0.0},
        {"kernel": "quintic", "h_over_dx": 1.2, "beta": 0.1, "xi": 0.5, "kx": 0.4, "ky": 0.0, "lattice": "bcc"},
    ]
    path = tmp_path / "in.json"
    path.write_text(json.dumps(requests))
    out = json.loads(run(["linear", "points", str(path), "--json"]).output)
    assert [r.get("lattice") for r in out] == ["bcc", None, "bcc"]
    assert out[0]["field"] == [0.0, 0.0, 1.0] and out[2]["kz"] == 0.0 and "alfven" in out[2]["modes"]


@pytest.mark.parametrize("extra,message", [
    (["--lattice", "hexagonal", "--kz", "0.1"], "spmrepro: error: kz: the hexagonal lattice is two-dimensional"),
    (["--lattice", "bcc", "--field", "1,0"], "spmrepro: error: field: need a non-zero direction of 3"),
    (["--field", "a,b"], "spmrepro: error: field: expected comma-separated numbers"),
    (["--lattice", "sc", "--field", "0,0,0"], "spmrepro: error: field: need a non-zero direction"),
])
def test_bad_lattice_options_give_one_line(extra, message):
    result = CliRunner().invoke(cli, POINT + extra)
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr.startswith(message) and result.stderr.count("\n") == 1
