"""`spmrepro draw`: a snapshot's particles coloured by a field, or the field's SPH interpolate on a grid."""
import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from spmrepro.experiments import blast_wave
from spmrepro.experiments.snapshot import load_snapshot
from spmrepro.cli import cli
from spmrepro.experiments.draw import FIELDS, draw, field_map
from spmrepro.sim.state import Box, lattice_positions

PNG = b"\x89PNG\r\n\x1a\n"


def lattice_snapshot(tmp_path, n=(24, 16), lo=(-0.75, -0.5), hi=(0.75, 0.5), boundary=("periodic", "periodic")):
    """A snapshot file laid out as spmrepro simulate writes it: a lattice of unit density with a velocity wave."""
    box = Box(lo, hi)
    x = lattice_positions(box, n)
    count = x.shape[0]
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    spacing = np.sqrt(area / count)
    v = np.stack([0.1 * np.sin(2 * np.pi * x[:, 0] / (hi[0] - lo[0])), np.zeros(count)], axis=1)
    scene = {"name": "lattice", "kernel": "truncated-gaussian",
             "box": {"lo": list(lo), "hi": list(hi), "boundary": list(boundary)}}
    path = tmp_path / "snapshot.npz"
    np.savez(path, x=x, v=v, B=np.tile([2.0, -1.0], (count, 1)), rho=np.ones(count), P=np.full(count, 0.6),
             u=np.full(count, 1.5), psi=1e-3 * v[:, 0], h=np.full(count, 1.2 * spacing), omega=np.ones(count),
             m=np.full(count, area / count), div_B_error=np.abs(v[:, 0]), t=0.25, step=40,
             scene=yaml.safe_dump(scene), history_t=np.linspace(0, 0.25, 41))
    return path


@pytest.mark.parametrize("as_map", [False, True])
@pytest.mark.parametrize("field", list(FIELDS))
def test_every_field_draws_a_png(tmp_path, field, as_map):
    out = draw(lattice_snapshot(tmp_path), tmp_path / "picture.png", field=field, map=as_map)
    assert out.read_bytes().startswith(PNG)


def test_map_of_a_field_interpolates_it(tmp_path):
    """On a lattice of unit density the SPH interpolate of a constant is that constant (to the kernel sum's
    1 - 2.9e-5 for the truncated Gaussian at h = 1.2 dx), and the map of rho is the blast-wave figure's map."""
    snap = load_snapshot(lattice_snapshot(tmp_path, n=(32, 32), lo=(-0.5, -0.5), hi=(0.5, 0.5)))
    _, _, pressure = field_map(snap, "P")
    assert np.abs(pressure / 0.6 - 1).max() < 1e-4
    _, _, strength = field_map(snap, "B")
    assert np.abs(strength / np.sqrt(5.0) - 1).max() < 1e-4
    _, _, rho = field_map(snap, "rho")
    assert rho.shape == (128, 128)    # four cells per particle spacing on a 32 x 32 lattice
    assert np.abs(rho - 1).max() < 1e-4
    _, _, coarse = blast_wave.sph_map(snap, None, (32, 32))
    assert coarse.tobytes() == blast_wave.density_map(snap, 32)[2].tobytes()


def test_command_writes_the_picture(tmp_path):
    snapshot = lattice_snapshot(tmp_path)
    out = tmp_path / "map.png"
    result = CliRunner().invoke(cli, ["draw", str(snapshot), "-o", str(out), "--field", "speed", "--map"])
    assert result.exit_code == 0, result.output
    assert result.stdout.strip() == str(out) and out.read_bytes().startswith(PNG)


@pytest.mark.parametrize("args, message", [
    (["--field", "density"], "spmrepro: error: --field: 'density' is not one of rho, P, u, psi, h, vx, vy, speed, "
                             "Bx, By, B, div_B_error\n"),
    (["-o", "picture.gif"], "spmrepro: error: --output: unsupported figure format '.gif'"),
])
def test_bad_field_or_format_is_one_line(tmp_path, args, message):
    snapshot = lattice_snapshot(tmp_path)
    args = [str(tmp_path / a) if a.endswith(".gif") else a for a in args]
    result = CliRunner().invoke(cli, ["draw", str(snapshot), "-o", str(tmp_path / "p.png"), *args])
    assert result.exit_code == 2
    assert result.stderr.startswith(message) and result.stderr.count("\n") == 1
    assert not (tmp_path / "p.png").exists()


def test_missing_or_foreign_snapshot_is_one_line(tmp_path):
    result = CliRunner().invoke(cli, ["draw", str(tmp_path / "none.npz"), "-o", str(tmp_path / "p.png")])
    assert result.exit_code == 2
    assert result.stderr == f"spmrepro: error: snapshot: file not found: {tmp_path / 'none.npz'}\n"
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, a=np.zeros(3))
    result = CliRunner().invoke(cli, ["draw", str(foreign), "-o", str(tmp_path / "p.png")])
    assert result.exit_code == 2 and "is not a spmrepro snapshot" in result.stderr
    assert result.stderr.count("\n") == 1
