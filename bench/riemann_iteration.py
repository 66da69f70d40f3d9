"""How much of the GSPM pair loop is the Riemann iteration, on a run's state: an experiment on variants of the loop.

The pair loop of the `riemann` stress takes each pair's second-order start of P* and iterates the pairs whose
start is not exact (a pressure jump above riemann.START_LIMIT on either side; terms/riemann.py). The iteration
is scalar code with a sqrt or two pows per wave and per update. On the state of a `spmrepro simulate` run
directory (its checkpoint.npz, scene from its summary.json), this script compiles two variants of the
effect set's generated module beside the real one, in a temporary directory:
  counting   the div v sums replaced by sums of the iterate flag, of 1, and of each pair's number of
             updates (riemann.iterate_pressure_counted, the engine's iteration): the pairs
             that iterate, all pairs and the updates (each pair is added to both its particles, so the sums
             are halved)
  no-iter    the iteration skipped (every pair keeps its start)
and times the real loop and `no-iter` on the same state, in alternating rounds (REPEATS evaluations each,
median). The variants are experiments, not the engine: only the real loop's numbers are results.

Usage: python bench/riemann_iteration.py RUN_DIR [--threads 2] [--repeats 5]
Prints and writes bench/results/riemann_iteration.json.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from against import positive, run_directory
from step_split import HERE, build, engine_label, scene_name

RESULTS = HERE / "results" / "riemann_iteration.json"
COUNT_A = "div_va += mb * w[DIVV_A + j]"
COUNT_B = "acc[row, DIVV] += ma * w[DIVV_B + j]"
ITERATE = "if w[ITERATE + j] != 0.0:"
ITERATION_CALL = "w[P_STAR + j] = iterate_pressure("
COUNTER = '''

from spmrepro.sim.riemann import iterate_pressure_counted


@numba.njit(inline="always")
def count_updates(p, pl, vl, cl, gl, pr, vr, cr, gr):
    return float(iterate_pressure_counted(p, pl, vl, cl, gl, pr, vr, cr, gr)[1])
'''


def variant(text: str, name: str, directory: Path):
    from spmrepro.sim import pairloop

    path = directory / f"variant_{name}.py"
    path.write_text(text)
    module = pairloop._import(path)
    pairloop._compile(module)
    return module


def pair_loop_seconds(engine, module) -> float:
    """Wall seconds of one evaluation's pair loop with `module` as the engine's loop."""
    engine._loop = module
    rates = module.rates
    spent = []

    def timed(*args):
        t0 = time.perf_counter()
        rates(*args)
        spent.append(time.perf_counter() - t0)

    module.rates = timed
    try:
        engine.evaluate()
    finally:
        module.rates = rates
    return spent[0]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=run_directory, help="a simulate run directory with checkpoint.npz and summary.json")
    parser.add_argument("--threads", type=positive, default=2)
    parser.add_argument("--repeats", type=positive, default=5)
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE.parent))
    import numba

    from spmrepro.sim import pairloop

    numba.set_num_threads(args.threads)
    engine = build(HERE.parent, str(args.run), 0)
    if engine.effects.stress != "riemann":
        parser.error(f"{args.run}: its stress is {engine.effects.stress!r}, not riemann")
    text = pairloop.source(engine.effects)
    for snippet in (COUNT_A, COUNT_B, ITERATE, ITERATION_CALL):
        if snippet not in text:
            sys.exit(f"bench/riemann_iteration.py: the generated loop no longer holds {snippet!r}")
    real = engine._loop
    state = engine.state
    with tempfile.TemporaryDirectory() as tmp:
        counts = {}
        counting = text.replace(ITERATION_CALL, "w[ITERATE + j] = count_updates(") + COUNTER
        for name, flag, source in (("iterating", "w[ITERATE + j]", text), ("all", "1.0", text),
                                   ("updates", "w[ITERATE + j]", counting)):
            module = variant(source.replace(COUNT_A, f"div_va += {flag}").replace(COUNT_B, f"acc[row, DIVV] += {flag}"),
                             f"count_{name}", Path(tmp))
            engine._loop = module
            r = engine.evaluate()
            counts[name] = float((-r.div_v * state.rho * state.omega).sum() / 2)
        no_iter = variant(text.replace(ITERATE, "if w[ITERATE + j] > 2.0:"), "no_iteration", Path(tmp))
        times = {"real": [], "no_iteration": []}
        for _ in range(args.repeats):
            times["real"].append(pair_loop_seconds(engine, real))
            times["no_iteration"].append(pair_loop_seconds(engine, no_iter))
        engine._loop = real
    ms = {k: 1e3 * statistics.median(v) for k, v in times.items()}
    result = {"run": f"{scene_name(args.run)} {engine_label(engine)}", "particles": state.n,
              "threads": args.threads, "repeats": args.repeats, "pairs": counts["all"],
              "iterating_pairs": counts["iterating"], "iterating_share": counts["iterating"] / counts["all"],
              "updates_per_iterating_pair": counts["updates"] / counts["iterating"],
              "pair_loop_ms": ms, "ms_runs": {k: [1e3 * t for t in v] for k, v in times.items()},
              "iteration_share_of_pair_loop": 1 - ms["no_iteration"] / ms["real"], "load_average": os.getloadavg()[0]}
    print(f"{result['run']}, {args.threads} thread(s): {counts['iterating']:.0f} of {counts['all']:.0f} pairs iterate "
          f"({100 * result['iterating_share']:.0f} %), {result['updates_per_iterating_pair']:.2f} updates each; pair loop {ms['real']:.0f} ms, without the iteration "
          f"{ms['no_iteration']:.0f} ms: the iteration is {100 * result['iteration_share_of_pair_loop']:.0f} % of it")
    args.output.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
