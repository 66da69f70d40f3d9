"""The particle jobs' start order (spmrepro.job_order), the workflow's settle and simulate priorities."""
import pytest

from spmrepro.job_order import HIGHEST, LOWEST, SETTLE, particle_order, particle_priorities

COSTS = {
    "blast": {"a": 1900.0, "b": 1800.0},
    "hydro": {SETTLE: 9.0, "slow": 1300.0, "fast": 90.0, "mid": 380.0},
    "wave": {"x": 12.0, "y": 40.0},
}


def test_cheapest_experiment_first_and_its_longest_run_first():
    assert particle_order(COSTS) == [("wave", "y"), ("wave", "x"),
                                     ("hydro", SETTLE), ("hydro", "slow"), ("hydro", "mid"), ("hydro", "fast"),
                                     ("blast", "a"), ("blast", "b")]


def test_priorities_fall_evenly_from_highest_to_lowest_below_the_linear_scans():
    priority = particle_priorities(COSTS)
    values = [priority[job] for job in particle_order(COSTS)]
    assert values[0] == HIGHEST and values[-1] == pytest.approx(LOWEST)
    assert all(a > b for a, b in zip(values, values[1:]))
    assert len({round(a - b, 12) for a, b in zip(values, values[1:])}) == 1
    assert 0 < LOWEST < HIGHEST < 10   # the linear scans' priority (workflow/rules/linear.smk)


def test_equal_costs_are_ordered_by_name_so_the_order_is_reproducible():
    costs = {"e2": {"r": 10.0}, "e1": {"s": 5.0, "q": 5.0}}
    assert particle_order(costs) == [("e1", "q"), ("e1", "s"), ("e2", "r")]

