"""The order in which the pipeline starts its particle jobs: the `priority:` of rules settle and simulate.

On a machine with few cores the rebuild's wall time is set by how its particle jobs are packed, and the
order in which snakemake starts the jobs that are ready is all that decides it: among ready jobs it starts
the one of highest priority that fits the free cores. From the committed cost table's measured core-seconds
the order is

1. the experiments by their total cost, the cheapest first: each figure comes as early as its cost allows,
   and the most expensive experiment, whose runs are the longest, comes last, when its runs can fill every
   core until the end;
2. within an experiment, its settling first (its runs need the particles), then its runs, the longest first:
   a long run started last would leave the other cores idle at the end of its experiment.

This is list scheduling in the order of a known schedule (an experiment's runs longest-processing-time
first); `bench/schedule.py` replays it with the measured costs and reports the predicted wall time and the
idle cores. Priorities lie in (0, 10), below the linear scans' 10 and the analyses' and figures' 20 and 30,
so the seconds-long linear figures come first and a figure follows its last run at once.
"""
from __future__ import annotations

from collections.abc import Mapping

SETTLE = "settle"
HIGHEST = 9.0
LOWEST = 1.0


def particle_order(costs: Mapping[str, Mapping[str, float]]) -> list[tuple[str, str]]:
    """The particle jobs as (experiment, job) in the order above. `costs[experiment][job]`: measured
    core-seconds of each job, SETTLE for the experiment's settling (absent if it has none)."""
    total = {experiment: sum(jobs.values()) for experiment, jobs in costs.items()}
    order = []
    for experiment in sorted(costs, key=lambda e: (total[e], e)):
        jobs = costs[experiment]
        if SETTLE in jobs:
            order.append((experiment, SETTLE))
        runs = sorted((j for j in jobs if j != SETTLE), key=lambda j: (-jobs[j], j))
        order.extend((experiment, run) for run in runs)
    return order


def particle_priorities(costs: Mapping[str, Mapping[str, float]]) -> dict[tuple[str, str], float]:
    """{(experiment, job): priority}, from HIGHEST for the first job of `particle_order` down to LOWEST for
    the last, evenly spaced."""
    order = particle_order(costs)
    step = (HIGHEST - LOWEST) / max(len(order) - 1, 1)
    return {job: HIGHEST - i * step for i, job in enumerate(order)}
