"""The order in which the pipeline starts its particle jobs: the `priority:` of rules settle and simulate.

On a machine with few cores the rebuild's wall time is set by how its particle jobs are packed, and the
order in which snakemake starts the jobs that are ready is all that decides it: among ready jobs it starts
the one of highest priority that fits the free cores. The order is the longest path first (list scheduling
by static level): each job is ranked by the measured core-seconds of the longest chain of particle jobs it
starts, from the committed cost table:

- a run's rank is its own cost;
- an experiment's settling ranks as its own cost plus its longest run's, since every run of the experiment
  waits for the settled particles.

The longest runs start first and the short ones fill the cores at the end, so no core waits while another
finishes a long run alone. The price is that the figures of the cheap experiments come late in a full
rebuild; `snakemake fig08` (any one figure) builds a figure alone. `bench/schedule.py` replays the order with
the measured costs and reports the predicted wall time, the idle core-seconds and the critical path.
Priorities lie in (0, 10), below the linear scans' 10 and the analyses' and figures' 20 and 30, so the
seconds-long linear figures come first and a figure follows its last run at once.
"""
from __future__ import annotations

from collections.abc import Mapping

SETTLE = "settle"
HIGHEST = 9.0
LOWEST = 1.0


def particle_ranks(costs: Mapping[str, Mapping[str, float]]) -> dict[tuple[str, str], float]:
    """{(experiment, job): core-seconds of the longest chain of particle jobs from it}. `costs[experiment][job]`:
    measured core-seconds of each job, SETTLE for the experiment's settling (absent if it has none)."""
    ranks = {}
    for experiment, jobs in costs.items():
        runs = {job: cost for job, cost in jobs.items() if job != SETTLE}
        ranks.update(((experiment, job), cost) for job, cost in runs.items())
        if SETTLE in jobs:
            ranks[(experiment, SETTLE)] = jobs[SETTLE] + max(runs.values(), default=0.0)
    return ranks


def particle_order(costs: Mapping[str, Mapping[str, float]]) -> list[tuple[str, str]]:
    """The particle jobs as (experiment, job), the highest rank first; equal ranks by name."""
    ranks = particle_ranks(costs)
    return sorted(ranks, key=lambda job: (-ranks[job], job))


def particle_priorities(costs: Mapping[str, Mapping[str, float]]) -> dict[tuple[str, str], float]:
    """{(experiment, job): priority}, from HIGHEST for the first job of `particle_order` down to LOWEST for
    the last, evenly spaced."""
    order = particle_order(costs)
    step = (HIGHEST - LOWEST) / max(len(order) - 1, 1)
    return {job: HIGHEST - i * step for i, job in enumerate(order)}
