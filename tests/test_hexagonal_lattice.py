"""The hexagonal particle lattice (scene key particles.lattice_kind) and the isolated pulse on it: the engine's
run against the linear prediction on that lattice (spmrepro.linear.pulse with lattice="hexagonal")."""
import math

import numpy as np
import pytest

from spmrepro.errors import InputError
from spmrepro.experiments.lattice_pulse import run_strip, strip_scene
from spmrepro.linear import get_lattice, lattice_dispersion
from spmrepro.linear.pulse import pulse, row_columns
from spmrepro.sim.scene import build_scene
from spmrepro.sim.state import Box, lattice_positions

S3 = math.sqrt(3.0)
ROW = 0.01  # spacing a of the particles along a row
DX = ROW * math.sqrt(S3 / 2)  # sqrt(area per particle): the linear solver's dx


def hex_scene(nx, ny):
    return strip_scene("hexagonal", nx, ny, 0.5, 1e-5, row_spacing=ROW)


def periodic_distances(x, length):
    d = x[:, None, :] - x[None, :, :]
    d -= length * np.rint(d / length)
    return np.sort(np.linalg.norm(d, axis=-1), axis=1)[:, 1:]


def test_hexagonal_positions_are_the_triangular_lattice():
    nx, ny = 12, 6
    cfg = hex_scene(nx, ny)
    box = Box(tuple(cfg["box"]["lo"]), tuple(cfg["box"]["hi"]))
    x = lattice_positions(box, (nx, ny), "hexagonal")
    r = periodic_distances(x, box.length)
    np.testing.assert_allclose(r[:, :6], ROW, rtol=1e-12)  # six nearest neighbours at a
    np.testing.assert_allclose(r[:, 6:12], ROW * S3, rtol=1e-12)  # then six at a sqrt(3)
    columns = np.unique(np.round((x[:, 0] - box.lo[0]) / (ROW / 2), 9))
    np.testing.assert_array_equal(columns, np.arange(2 * nx) + 0.5)  # distinct x: a/2 apart, a/4 from the edge
    state = build_scene(cfg).state
    assert state.m[0] == pytest.approx(DX ** 2) and state.h[0] == pytest.approx(1.2 * DX)


def test_square_is_the_default_kind():
    cfg = hex_scene(8, 4)
    box = Box(tuple(cfg["box"]["lo"]), tuple(cfg["box"]["hi"]))
    np.testing.assert_array_equal(lattice_positions(box, (8, 4)), lattice_positions(box, (8, 4), "square"))
    square = dict(cfg, particles={"lattice": [8, 4], "lattice_kind": "square"})
    default = dict(cfg, particles={"lattice": [8, 4]})
    np.testing.assert_array_equal(build_scene(square).state.x, build_scene(default).state.x)


@pytest.mark.parametrize("change, message", [
    ({"particles": {"lattice": [12, 5], "lattice_kind": "hexagonal"}}, "particles.lattice: the hexagonal lattice"),
    ({"box": {"lo": [-0.06, -0.03], "hi": [0.06, 0.03]}}, "box.hi[1]: the box height"),
    ({"box": {"lo": [-0.06, -0.03], "hi": [0.06, 0.03], "boundary": ["periodic", "wall"]}},
     "box.boundary: the hexagonal"),
    ({"particles": {"lattice": [12, 4], "lattice_kind": "triangle"}},
     "particles.lattice_kind: 'triangle' is not one of square, hexagonal"),
    ({"particles": {"settled": {"count": [12, 4], "seed": 1}, "lattice_kind": "hexagonal"}},
     "particles.lattice_kind: only used with particles.lattice"),
])
def test_a_box_that_does_not_fit_names_the_key(change, message):
    with pytest.raises(InputError) as err:
        build_scene({**hex_scene(12, 4), **change})
    assert message in str(err.value) and "\n" not in str(err.value)


def test_the_rows_of_the_lattices():
    assert row_columns("square") == (1.0, 1)
    assert row_columns("hexagonal") == (pytest.approx((2 / S3) ** 0.5, rel=1e-15), 2)
    with pytest.raises(InputError, match="lattice: the pulse needs a 2D lattice"):
        row_columns("fcc")


def test_modes_along_the_bonds_are_decoupled_and_distinct():
    """On the hexagonal lattice with bonds along x: A(k_x, 0) is diagonal (the lattice is symmetric under
    y -> -y), the sums repeat with (4 pi/a, 0), and no reciprocal vector on the k_x axis is shorter, so the
    2 columns per spacing a sample distinct Bloch waves, |k_x| <= 2 pi/a."""
    a, m = row_columns("hexagonal")
    k = np.linspace(0.0, 2.0 / a, 97)  # units of pi/dx
    for kernel in ("truncated-gaussian", "cubic", "quintic"):
        for xi in (1.0, 0.5):
            res = lattice_dispersion("hexagonal", kernel, 1.2, 0.1, xi, np.stack([k, 0 * k], -1))
            scale = np.abs(res.A).max()
            assert np.abs(res.A[..., 0, 1]).max() < 1e-14 * scale and np.abs(res.A[..., 1, 0]).max() < 1e-14 * scale
            shifted = lattice_dispersion("hexagonal", kernel, 1.2, 0.1, xi, np.stack([k + 2 * m / a, 0 * k], -1))
            assert np.abs(shifted.A - res.A).max() < 1e-13 * scale
    b = get_lattice("hexagonal").reciprocal
    g = np.array([i * b[0] + j * b[1] for i in range(-6, 7) for j in range(-6, 7) if i or j])
    on_axis = g[np.abs(g[:, 1]) < 1e-12]
    assert np.abs(on_axis[:, 0]).min() == pytest.approx(2 * m / a, rel=1e-14)


def fourier_resample(v, length, x0, x_new):
    """The trigonometric interpolant of v (columns spaced length/n from x0) at x_new."""
    n = v.size
    c = np.fft.rfft(v) / n
    c[1:(n + 1) // 2] *= 2.0
    k = 2 * math.pi * np.arange(c.size) / length
    return (c[None, :] * np.exp(1j * k[None, :] * (x_new[:, None] - x0))).real.sum(axis=1)


def square_on_hex(xi, nx, amplitude, width, t):
    """The square lattice's prediction (same area per particle dx^2 and h/dx; its box 172 columns long, 1.6007
    against 1.6, which moves a train wrapped round the box by 0.07 dx) at the hexagonal lattice's columns."""
    columns = int(round(nx * ROW / DX))
    xs, vs = pulse("truncated-gaussian", 1.2, 0.1, xi, columns, DX, amplitude, width, t)
    xh = pulse("truncated-gaussian", 1.2, 0.1, xi, nx, DX, amplitude, width, t, lattice="hexagonal")[0]
    return fourier_resample(vs, columns * DX, xs[0], xh)


# The engine check's tolerance at dt = 3.5e-4, in units of the amplitude A: twice the leapfrog's error there,
# estimated from the runs alone as (4/3) max|v(dt) - v(dt/2)| (the error falls as dt^2): 9.39e-3 at xi = 1/2,
# 8.40e-4 at xi = 1. The rest of the difference from the prediction (the Richardson-extrapolated run's, 6.5e-5
# and 3.4e-5) is under 1 % of it; it holds the nonlinear steepening, ~ (A/2c)(c t/w) = 9e-5 of A at A = 1e-5 c
# (2e-5 measured from the runs at A = 1e-4). A must stay below 1.7e-3 c on this lattice with this kernel
# (test_truncated_gaussian_cut_meets_a_hexagonal_shell).
# docs/explanation/lattices.md, "The engine's check on the hexagonal lattice", has the command.
ENGINE_TOLERANCE = {0.5: 2e-2, 1.0: 2e-3}


@pytest.mark.parametrize("xi", [1.0, 0.5])
def test_hexagonal_prediction_is_not_the_square_one(xi):
    """Where the two lattices' dispersions differ (the long-wavelength sound speed along B0 is 0.895 c (xi = 1)
    and 0.9895 c (xi = 1/2) on the hexagonal lattice, 0.973 c and 0.9973 c on the square one), their pulses
    differ by more than twice the engine check's tolerance (by 0.16 and 5.6e-2 of A)."""
    width = 3 * 1.2 * DX
    xh, vh = pulse("truncated-gaussian", 1.2, 0.1, xi, 160, DX, 1.0, width, 0.6, lattice="hexagonal")
    vs = square_on_hex(xi, 160, 1.0, width, 0.6)
    assert np.abs(vh - vs).max() > 2 * ENGINE_TOLERANCE[xi]


@pytest.mark.slow  # ~20-50 s each: 1714 engine steps of 320 particles
@pytest.mark.parametrize("xi", [1.0, 0.5])
def test_engine_pulse_on_the_hexagonal_lattice_follows_its_prediction(xi):
    """The isolated wave (truncated Gaussian, h = 1.2 dx, beta = 0.1, width 3h, t = 0.6) on a periodic strip of
    two hexagonal rows of 160 particles, run by the engine at dt = 3.5e-4, is the hexagonal lattice's linear
    pulse to ENGINE_TOLERANCE[xi] of the amplitude, measured through the isolated-wave analysis; the square
    lattice's pulse is farther than the tolerance."""
    check = run_strip(strip_scene("hexagonal", 160, 2, xi, 1e-5, row_spacing=ROW), 3.5e-4)
    p = check.parameters
    assert (p["columns"], p["spacing"], p["dx"]) == (320, pytest.approx(ROW / 2), pytest.approx(DX))
    assert check.error < ENGINE_TOLERANCE[xi]
    square = square_on_hex(xi, 160, p["amplitude"], p["width"], check.t)
    assert np.abs(check.measured - square).max() / p["amplitude"] > ENGINE_TOLERANCE[xi]


def test_truncated_gaussian_cut_meets_a_hexagonal_shell():
    """At h = 1.2 dx the truncated Gaussian's cut, 3.1h = 3.72 dx, lies 6.5e-4 of itself inside the hexagonal
    lattice's shell at 2 sqrt(3) a (six neighbours, at 30 and 90 degrees to the bonds and their mirror images),
    where W and W' jump: a compression along x by more than 6.5e-4 / cos^2(30 deg) = 8.7e-4 brings four of
    them into the kernel. A pulse of amplitude A compresses the lattice by A/(2c), hence the check's A < 1.7e-3 c."""
    from spmrepro.kernels import get_kernel

    _, r = get_lattice("hexagonal").vectors(4.0)
    shell = np.linalg.norm(r, axis=1)
    cut = get_kernel("truncated-gaussian").support * 1.2
    outside = shell[shell > cut].min()
    assert outside == pytest.approx(2 * S3 * (2 / S3) ** 0.5, rel=1e-12)
    assert (outside - cut) / cut == pytest.approx(6.5e-4, abs=1e-5)
    assert shell[shell <= cut].max() < 0.97 * cut
    speed = {h: lattice_dispersion("hexagonal", "truncated-gaussian", h, 0.1, 1.0, [[1e-4, 0]]).slow.phase_velocity[0]
             for h in (1.2007, 1.2009)}  # the linear solver sees the shell enter as a jump in h at 1.2008 dx
    assert speed[1.2007] == pytest.approx(0.8944, abs=1e-4) and speed[1.2009] == pytest.approx(0.9442, abs=1e-4)


@pytest.mark.slow  # ~5-15 s: twice 143 engine steps of 320 particles
def test_a_pulse_that_pushes_the_shell_into_the_kernel_leaves_the_prediction():
    """At A = 3e-3 (compression 1.5e-3 > 8.7e-4) the pulse leaves the linear prediction by 0.16 of A within
    t = 0.05; with h = 1.19 dx, the cut 0.9 % inside the shell, it follows it (1.2e-3 of A)."""
    at_shell = run_strip(strip_scene("hexagonal", 160, 2, 0.5, 3e-3, row_spacing=ROW, t_end=0.05), 3.5e-4)
    clear = run_strip(strip_scene("hexagonal", 160, 2, 0.5, 3e-3, row_spacing=ROW, t_end=0.05, h_fact=1.19), 3.5e-4)
    assert at_shell.error > 0.1
    assert clear.error < ENGINE_TOLERANCE[0.5]
