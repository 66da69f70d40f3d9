"""Cell-list neighbours against brute force, with strongly varying smoothing lengths (physics §9), through the
pass the engine runs: neighbours.fill_rows with density.DensitySolve, which scans each row and solves its density
at once."""
import numpy as np
import pytest

from spmrepro.kernels import get_kernel
from spmrepro.sim.density import CONVERGED, DensitySolve, Smoothing
from spmrepro.sim.neighbours import fill_rows, make_ghosts, row_layout
from spmrepro.sim.state import PERIODIC, WALL, Box

KERNEL = get_kernel("truncated-gaussian")
RADIUS = KERNEL.support


def brute_force(x, hs, n_real, radius):
    d2 = ((x[:n_real, None, :] - x[None, :, :]) ** 2).sum(axis=2)
    reach = radius * np.maximum(hs[:n_real, None], hs[None, :])
    hits = d2 < reach ** 2
    hits[np.arange(n_real), np.arange(n_real)] = False
    return [set(np.flatnonzero(row)) for row in hits]


def solve(x_ext, hs_ext, n, h, variable_h, previous=None):
    """The engine's pass (Engine._density), unit masses: the list, and h, rho, Omega end to end."""
    h, rho, omega = h.copy(), np.empty(n), np.empty(n)
    density = DensitySolve(np.ones(x_ext.shape[0]), Smoothing(KERNEL.kid, KERNEL.norm(2), 1.2, 1e-4, variable_h),
                           h, rho, omega)
    nl = fill_rows(x_ext, hs_ext, n, RADIUS, previous, density)
    assert (density.status == CONVERGED).all()
    return nl, np.concatenate([h, rho, omega])


def rows_and_density(x_ext, hs_ext, n, previous=None):
    """At fixed h = hs (variable_h off): the list and rho."""
    nl, result = solve(x_ext, hs_ext, n, hs_ext[:n], False, previous)
    return nl, result[n:2 * n]


def extended(x, hs, box):
    ghosts = make_ghosts(x, box, RADIUS * hs.max())
    return np.concatenate([x, ghosts.x]), np.concatenate([hs, hs[ghosts.parent]])


@pytest.mark.parametrize("contrast", [1.0, 4.0, 20.0])
@pytest.mark.parametrize("boundary", [(PERIODIC, PERIODIC), (WALL, PERIODIC)])
def test_cell_list_matches_brute_force(contrast, boundary):
    """The rows are the brute-force neighbour sets, and each density is the sum over its own row:
    rho_a = sum_b m_b W(r_ab, h_a) with the self term, to the sum's round-off (a few ulps of ~50 terms)."""
    rng = np.random.default_rng(7)
    box = Box((0.0, 0.0), (1.0, 0.6), boundary)
    n = 400
    x = rng.random((n, 2)) * [1.0, 0.6]
    hs = 0.02 * (1.0 + (contrast - 1.0) * (x[:, 0] > 0.5) * rng.random(n))  # h varies by up to `contrast`
    x_ext, hs_ext = extended(x, hs, box)
    nl, rho = rows_and_density(x_ext, hs_ext, n)
    expected = brute_force(x_ext, hs_ext, n, RADIUS)
    for a in range(n):
        assert set(nl.row(a)) == expected[a]
        r = np.hypot(*(x_ext[sorted(expected[a])] - x_ext[a]).T)
        assert rho[a] == pytest.approx(KERNEL.W(0.0, hs[a]) + KERNEL.W(r, hs[a]).sum(), rel=1e-13)


def test_reused_rows_regrow_and_shrink():
    """A list built into the last list's rows (as every step does): rows that outgrow their room and rows
    left with far more room than they need are laid out again, the pass repeated, and every row still
    matches brute force, with its density that of the final rows."""
    rng = np.random.default_rng(11)
    box = Box((0.0, 0.0), (1.0, 1.0), (PERIODIC, PERIODIC))
    n = 300
    x = rng.random((n, 2))
    nl = None
    buffers = []
    for scale in (1.0, 1.6, 1.6, 0.7):  # grow, the same again (rows reused as they are), shrink
        hs = 0.02 * scale * (1.0 + (x[:, 0] > 0.5))
        x_ext, hs_ext = extended(x, hs, box)
        nl, rho = rows_and_density(x_ext, hs_ext, n, nl)
        buffers.append(nl.nbr)
        fresh, rho_fresh = rows_and_density(x_ext, hs_ext, n)
        expected = brute_force(x_ext, hs_ext, n, RADIUS)
        assert all(set(nl.row(a)) == expected[a] for a in range(n))
        assert all(np.array_equal(nl.row(a), fresh.row(a)) for a in range(n))
        assert np.array_equal(rho, rho_fresh)  # the same bits as a list built from nothing
        assert (nl.count <= np.diff(nl.start)).all() and nl.start[-1] == nl.nbr.size
        assert nl.start[-1] <= 1.25 * row_layout(nl.count)[-1]  # never far more room than the counts need
    assert buffers[1] is not buffers[0] and buffers[2] is buffers[1] and buffers[3] is not buffers[2]


def test_a_repeated_pass_solves_from_the_initial_guess():
    """Variable h: when some rows outgrow their room, the pass that has solved the others is repeated, and
    h, rho and Omega come out bit for bit those of a pass into rows that fit at once."""
    rng = np.random.default_rng(3)
    box = Box((0.0, 0.0), (1.0, 1.0), (PERIODIC, PERIODIC))
    n = 300
    x = rng.random((n, 2))
    guess = np.full(n, 1.2 / np.sqrt(n))  # h_fact (m / rho)^(1/2) at the mean density, unit masses
    hs = 2.0 * guess * (1.0 + 0.2 * (x[:, 0] > 0.5))

    narrow, _ = solve(*extended(x, hs / 1.1, box), n, guess, True)
    grew = (brute_force(*extended(x, hs, box), n, RADIUS), np.diff(narrow.start))
    outgrown = sum(len(row) > room for row, room in zip(*grew))
    assert 0 < outgrown < n  # some rows are solved in the first pass and solved again in the second
    _, result = solve(*extended(x, hs, box), n, guess, True, narrow)
    _, expected = solve(*extended(x, hs, box), n, guess, True)
    assert np.array_equal(result, expected)
