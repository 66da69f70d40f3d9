"""The particle jobs' start order (spmrepro.job_order), the workflow's settle and simulate priorities."""
import pytest

from spmrepro.job_order import HIGHEST, LOWEST, SETTLE, particle_order, particle_priorities

COSTS = {
    "blast": {"a": 1900.0, "b": 1800.0},
    "hydro": {SETTLE: 9.0, "slow": 1300.0, "fast": 90.0, "mid": 380.0},
    "wave": {"x": 12.0, "y": 40.0},
}


def test_longest_chain_first_a_settling_ranked_with_its_longest_run():
    # hydro's settling ranks 9 + 1300 = 1309: after the blast runs, before its own slow run
    assert particle_order(COSTS) == [("blast", "a"), ("blast", "b"), ("hydro", SETTLE), ("hydro", "slow"),
                                     ("hydro", "mid"), ("hydro", "fast"), ("wave", "y"), ("wave", "x")]


def test_a_settling_whose_chain_is_longest_starts_first():
    costs = {"blast": {"a": 1000.0}, "hydro": {SETTLE: 50.0, "slow": 990.0}}
    assert particle_order(costs) == [("hydro", SETTLE), ("blast", "a"), ("hydro", "slow")]


def test_priorities_fall_evenly_from_highest_to_lowest_below_the_linear_scans():
    priority = particle_priorities(COSTS)
    values = [priority[job] for job in particle_order(COSTS)]
    assert values[0] == HIGHEST and values[-1] == pytest.approx(LOWEST)
    assert all(a > b for a, b in zip(values, values[1:]))
    assert len({round(a - b, 12) for a, b in zip(values, values[1:])}) == 1
    assert 0 < LOWEST < HIGHEST < 10   # the linear scans' priority (workflow/rules/linear.smk)


def test_equal_costs_are_ordered_by_name_so_the_order_is_reproducible():
    costs = {"e2": {"r": 5.0}, "e1": {"s": 5.0, "q": 5.0}}
    assert particle_order(costs) == [("e1", "q"), ("e1", "s"), ("e2", "r")]

