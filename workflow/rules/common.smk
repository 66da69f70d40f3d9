# Config validation and the helpers the rules share (no science: names, paths and wiring only).
#
# Where outputs go: every rule names its outputs, logs and benchmark files through one helper,
#
#     results_path("figures/{fig}.png")   ->  "<results_dir>/figures/{fig}.png"
#
# with RESULTS = config["results_dir"]: "results" in config/config.yaml (the committed full-resolution
# tree), "results/quick" in config/quick.yaml (git-ignored), so a CI-sized run never overwrites the
# committed results. The argument is a path relative to that tree; snakemake wildcards pass through.
# Layout below it: data/<job>.npz, figures/, claims.md|json, reference/check.json, logs/<rule>/,
# benchmarks/<rule>/, and (the particle rules, simulate.smk) sim/<scene>/.
# The one input that does not move is the stored reference, REFERENCE_FILE (results/reference/linear.json):
# it is committed source, written only by `spmrepro reference update`.
import ast
import functools
import json
import os
import re
import sys
from pathlib import Path

import numpy
import spmrepro.config
import spmrepro.job_order
import spmrepro.sim.sources
from spmrepro.errors import InputError

# The schema ships inside the package (spmrepro/config.schema.yaml), so `spmrepro` finds it when installed.
# spmrepro's validator, not snakemake's: one line naming the key path first (with a "did you mean" for a typo).
# snakemake's own YAML loader keeps the last of two equal keys: read every config file again with spmrepro's
# (duplicate keys refused) before validating the merged config.
try:
    for _configfile in ["config/config.yaml", *(workflow.overwrite_configfiles or [])]:
        if Path(_configfile).is_file():
            spmrepro.config.read_yaml(_configfile, "config")
    spmrepro.config.validate_config(config)
except InputError as err:
    sys.exit(f"spmrepro: error: {err}")

# Rules call `spmrepro`: put the console script next to the Python running snakemake first on PATH,
# so `.venv/bin/snakemake` works without activating the venv.
os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
# The same bits on every machine: numpy picks its SIMD kernels at import by the CPU, and they round
# differently in the last bit (AVX2 tanh against the baseline one; the AVX-512 kernels moved fig07.png's
# axis edge by a pixel). Jobs run with every dispatched target switched off, so they compute with the
# baseline kernels, the same machine code on any CPU of the architecture
# (tests/test_pipeline.py::test_jobs_run_numpys_baseline_kernels). A value the user sets is kept.
# numpy's dispatched targets, from its public build report: those found and not found on this CPU (an empty
# list is left out), e.g. X86_V3 X86_V4 AVX512_ICL AVX512_SPR on x86-64.
_NUMPY_SIMD = numpy.show_config(mode="dicts")["SIMD Extensions"]
_NUMPY_DISPATCHED = _NUMPY_SIMD.get("found", []) + _NUMPY_SIMD.get("not found", [])
os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", " ".join(_NUMPY_DISPATCHED))


envvars:
    "PATH",
    "NPY_DISABLE_CPU_FEATURES",

ENV = "../envs/spmrepro.yaml"

RESULTS = config["results_dir"]
REFERENCE_FILE = "results/reference/linear.json"


def results_path(path):
    """`path` (relative, may hold {wildcards}) inside this run's results tree RESULTS."""
    return f"{RESULTS}/{path}"


LINEAR_JOBS = list(config["linear"])

# The code behind each step is an input too, so an edit reruns exactly the steps whose output it can
# change: the modules whose code the step's command runs on success (the CLI dispatch, the config
# reader and atomic writer, the computation itself), not modules it merely imports on the way (the
# figures read data through linear/scans.py, but never call the solver) and not errors.py (an error
# ends a run without output). tests/test_pipeline.py checks that an edit reruns exactly those steps.
# Paths are relative to the working directory when the package lives inside it (an editable install
# in the checkout), else absolute.
PACKAGE = Path(spmrepro.__file__).resolve().parent
_CODE_ROOT = PACKAGE.relative_to(Path.cwd()) if PACKAGE.is_relative_to(Path.cwd()) else PACKAGE


def code(*modules):
    """Paths of the package files `modules` (relative to the package, e.g. "linear/scans.py")."""
    return [str(_CODE_ROOT / module) for module in modules]


RUN_CODE = ["cli.py", "config.py"]
SOLVER_CODE = ["kernels.py", "linear/__init__.py", "linear/lattice.py", "linear/dispersion.py"]
SCAN_CODE = code(*RUN_CODE, *SOLVER_CODE, "config.schema.yaml", "linear/scans.py")
CLAIMS_CODE = code(*RUN_CODE, "checks/cli.py", "checks/claims.py", "linear/scans.py", "linear/errata.py")
REFERENCE_CODE = code(*RUN_CODE, *SOLVER_CODE, "checks/cli.py", "checks/reference.py", "linear/scans.py")


def figure_helpers(fig):
    """The figure modules figures/<fig>.py draws with: its `from . import ...` siblings, and theirs."""
    found, todo = set(), [fig]
    while todo:
        tree = ast.parse((PACKAGE / "figures" / f"{todo.pop()}.py").read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None:
                new = {alias.name for alias in node.names} - found
                found |= new
                todo += new
    return [f"figures/{name}.py" for name in sorted(found)]


FIGURE_EXTRA_CODE = {}  # fig -> further modules it reads data with (simulate.smk: experiments/snapshot.py)


def figure_code(wildcards):
    """The figure's own module, the figure modules it draws with, the plot command and the data reader."""
    fig = wildcards.fig
    return code(*RUN_CODE, "figures/__init__.py", "figures/cli.py", f"figures/{fig}.py", *figure_helpers(fig),
                "linear/scans.py", *FIGURE_EXTRA_CODE.get(fig, []))


# Which data files each figure draws (the figure modules check the kinds); a second file of the same kind is the
# variable-h scan drawn beside the constant-h one (spmrepro.figures.style.h_mode_pair).
FIGURE_DATA = {
    "fig01": ["angle_xi1", "angle_xi1_variable_h"],
    "fig02": ["angle_xi1", "angle_xi1_variable_h"],
    "fig03": ["angle_xi_half", "angle_xi_half_variable_h"],
    "fig04": ["map_standard"],
    "fig05": ["map_standard"],
    "fig06": ["lines"],
    "fig07": ["beta_scan", "beta_scan_variable_h"],
    "fig12": ["map_morris"],
}

def figure_files(fig):
    return [results_path(f"figures/{fig}.{ext}") for ext in ("pdf", "png")]


FIGURE_FILES = [path for fig in FIGURE_DATA for path in figure_files(fig)]

# Every rule's benchmark file lands here; rule merge_benchmarks (bench.smk) collects them.
BENCHMARK_FILES = [
    results_path(path)
    for path in [f"benchmarks/linear_scan/{job}.tsv" for job in LINEAR_JOBS]
    + [f"benchmarks/figure/{fig}.tsv" for fig in FIGURE_DATA]
    + ["benchmarks/claims/claims.tsv", "benchmarks/reference_check/check.tsv"]
]


def data_file(job):
    return results_path(f"data/{job}.npz")


def figure_data(wildcards):
    return [data_file(job) for job in FIGURE_DATA[wildcards.fig]]


def job_spec(wildcards):
    """The job's config section as JSON: passed to the CLI, and a params rerun trigger for snakemake."""
    return json.dumps(config["linear"][wildcards.job], sort_keys=True)


# -- the particle runs (simulate.smk) -------------------------------------------------------------------
# A run's scene is the experiment's scene file with the config's `set` overrides and the run's sweep values
# applied; spmrepro resolves it (checked, every default filled in) and the rules read the resolved scene:
# its kernel, and whether its particles are settled.


def analyse_code(wildcards):
    """The analyse command, the experiment's own module, the snapshot reader and the data writer."""
    return code(*ANALYSE_CODE, f"experiments/{wildcards.experiment}.py",
                *ANALYSE_EXTRA_CODE.get(wildcards.experiment, []))


def _label(key, value):
    """A run id's part for one sweep value: xi0.5, cubic; a switch only when on (variable-h), so the runs of
    the scene's default keep their names."""
    if isinstance(value, bool):
        return key.replace("_", "-") if value else ""
    return f"{key}{value:g}" if isinstance(value, (int, float)) else str(value)


def experiment_runs(experiment):
    """{run id: {sweep key: value}} for every combination of the experiment's sweep lists."""
    return sweep_runs(config["simulate"][experiment].get("sweep", {}))


def sweep_runs(sweep):
    """{run id: {sweep key: value}} for every combination of the lists of `sweep` ({xi: [...], beta: [...]})."""
    runs = [{}]
    for key in SWEEP_KEYS:
        if key in sweep:
            runs = [{**run, key: value} for run in runs for value in sweep[key]]
    return {"_".join(label for k, v in run.items() if (label := _label(k, v))) or "run": run for run in runs}


def scene_file(wildcards):
    return config["simulate"][wildcards.experiment]["scene"]


def _sets(experiment, values):
    """{scene key: value} of the config's overrides and the sweep `values` of one run (or settling)."""
    return {**config["simulate"][experiment].get("set", {}), **{SWEEP_KEYS[k]: v for k, v in values.items()}}


def _overrides(experiment, values):
    return set_options(_sets(experiment, values))


def set_options(sets):
    """`--set key=value` options of the overrides `sets` ({scene key: value})."""
    return " ".join(f"--set {key}={json.dumps(value)!r}" for key, value in sorted(sets.items()))


@functools.cache
def resolved_run_scene(experiment, run):
    """The run's scene as `spmrepro simulate` resolves it: the scene file, the overrides, the schema's defaults."""
    return resolve_with(experiment, _sets(experiment, experiment_runs(experiment)[run]))


def resolve_with(experiment, sets):
    """The experiment's scene file with the overrides `sets` ({scene key: value}) applied, resolved by spmrepro."""
    from spmrepro.sim.scene import apply_overrides, read_scene_yaml, resolve_scene

    cfg = read_scene_yaml(config["simulate"][experiment]["scene"])
    return resolve_scene(apply_overrides(cfg, [f"{key}={json.dumps(value)}" for key, value in sorted(sets.items())]))


def check_run_scenes(experiments):
    """Resolve every run's scene now: a bad scene or override is one line before any job starts."""
    for experiment in experiments:
        for run in experiment_runs(experiment):
            try:
                resolved_run_scene(experiment, run)
            except InputError as err:
                sys.exit(f"spmrepro: error: simulate.{experiment} (run {run}): {err}")


def run_kernel(experiment, run):
    return resolved_run_scene(experiment, run)["kernel"]


def run_settles(experiment, run):
    """Whether the run's particles are settled ones (`spmrepro settle` makes them first)."""
    return resolved_run_scene(experiment, run)["particles"].get("settled") is not None


def settled_kernels(experiment):
    """The kernels the experiment's runs settle particles for (one settle job each)."""
    return sorted({run_kernel(experiment, run) for run in experiment_runs(experiment) if run_settles(experiment, run)})


def _settled_file(wildcards):
    kernel = run_kernel(wildcards.experiment, wildcards.run)
    return results_path(f"sim/{wildcards.experiment}/settled-{kernel}.npz")


def run_inputs(wildcards):
    inputs = {"scene": scene_file(wildcards), "code": ENGINE_CODE}
    if run_settles(wildcards.experiment, wildcards.run):
        inputs["particles"] = _settled_file(wildcards)
    return inputs


def run_options(wildcards):
    options = _overrides(wildcards.experiment, experiment_runs(wildcards.experiment)[wildcards.run])
    if run_settles(wildcards.experiment, wildcards.run):
        options += f" --particles {_settled_file(wildcards)}"
    return options


def settle_options(wildcards):
    return _overrides(wildcards.experiment, {"kernel": wildcards.kernel})


def experiment_threads(wildcards):
    return config["simulate"][wildcards.experiment].get("threads", 1)


def experiment_snapshots(wildcards):
    return [results_path(f"sim/{wildcards.experiment}/{run}/snapshot.npz") for run in experiment_runs(wildcards.experiment)]


def measured_costs(table_path):
    """{(rule, wildcards): (wall seconds, peak MB, CPU seconds)} of the cost table's measured jobs ({} without
    one); CPU seconds are the wall time where the table has no cpu_s column."""
    table = {}
    if Path(table_path).is_file():
        with open(table_path) as handle:
            columns = next(handle).rstrip("\n").split("\t")
            for line in handle:
                row = dict(zip(columns, line.rstrip("\n").split("\t")))
                if row["max_rss_mb"] != "NA":
                    wall = float(row["wall_s"])
                    table[(row["rule"], row["wildcards"])] = (wall, float(row["max_rss_mb"]),
                                                              float(row.get("cpu_s", wall)))
    return table


def _cost(rule_name, experiment, key):
    exact = MEASURED.get((rule_name, key))
    if exact:
        return exact
    same = [v for (r, w), v in MEASURED.items() if r == rule_name and w.split(".")[0] == experiment]
    return tuple(max(column) for column in zip(*same)) if same else None


def particle_costs(experiments):
    """{experiment: {run or "settle": measured CPU seconds}} of the particle jobs (spmrepro.job_order): a job the
    cost table does not hold costs the largest measurement of its experiment's rule, or nothing."""
    costs = {}
    for experiment in experiments:
        jobs = {run: (_cost("simulate", experiment, f"{experiment}.{run}") or (0, 0, 0))[2]
                for run in experiment_runs(experiment)}
        kernels = settled_kernels(experiment)
        if kernels:
            jobs[spmrepro.job_order.SETTLE] = sum((_cost("settle", experiment, f"{experiment}.{k}") or (0, 0, 0))[2]
                                                  for k in kernels)
        costs[experiment] = jobs
    return costs


def job_priority(priorities, settle, group=lambda wildcards: wildcards.experiment):
    """A particle rule's job priority, looked up in `priorities` ({(group, run or SETTLE): priority}, from
    spmrepro.job_order.particle_priorities) under the job's group (its experiment, or experiment/level) and its
    run, or SETTLE for a settling rule."""
    def priority(wildcards):
        return priorities[(group(wildcards), spmrepro.job_order.SETTLE if settle else wildcards.run)]
    return priority


def measured_mem_mb(rule_name):
    def mem_mb(wildcards):
        key = f"{wildcards.experiment}.{getattr(wildcards, 'run', getattr(wildcards, 'kernel', ''))}"
        cost = _cost(rule_name, wildcards.experiment, key)
        return int(1.5 * cost[1] + 100) if cost else 1000
    return mem_mb


def measured_runtime(rule_name):
    def runtime(wildcards):
        key = f"{wildcards.experiment}.{getattr(wildcards, 'run', getattr(wildcards, 'kernel', ''))}"
        cost = _cost(rule_name, wildcards.experiment, key)
        return int((2 * cost[0] + COLD_COMPILE_S) / 60) + 1 if cost else 60
    return runtime


def experiment_check_options(wildcards, input):
    """The reference check's options for the stored experiment numbers and the data files checked against them."""
    return " ".join([f"--experiments-reference {path}" for path in input.experiments_reference]
                    + [f"--experiments {path}" for path in input.experiments])


# -- the accuracy-cost atlas (atlas.smk) ------------------------------------------------------------------


def atlas_run_options(wildcards):
    from spmrepro.atlas.pulse import run_overrides

    return " ".join(f"--set {s!r}" for s in run_overrides(ATLAS["pulse"], ATLAS_RUNS[wildcards.run]))


def atlas_table_options(wildcards, input):
    return " ".join([f"--probe {p}" for p in input.probes]
                    + [f"--tolerance-probe {p}" for p in input.tolerance_probe]
                    + [f"--run {Path(s).parent} {b}" for s, b in zip(input.runs, input.benchmarks)])


# -- the report (report.smk): the numbers the captions quote ---------------------------------------------


class FigureClaims(dict):
    """Every claim of a claims file by id; in `about` the ids of those whose paper section names the figure
    (e.g. "4.2 / Fig 5a" for fig05), in `verdicts` how many of those agree, disagree and are findings the paper
    does not state (keyed `not_stated`, a name Jinja2 can read). The report lists it
    among the job's parameters by its source only."""

    def __init__(self, path, fig):
        claims = {}
        if Path(path).is_file():
            with open(path) as handle:
                claims = {claim["id"]: claim for claim in json.load(handle)["claims"]}
        super().__init__(claims)
        number = int(fig.removeprefix("fig"))
        self.source = path
        self.about = [cid for cid, claim in claims.items()
                      if number in {int(n) for n in re.findall(r"Fig (\d+)", claim["section"])}]
        self.verdicts = {verdict.replace(" ", "_"): sum(claims[cid]["verdict"] == verdict for cid in self.about)
                         for verdict in ("agrees", "disagrees", "not stated")}

    def __str__(self):
        return f"{self.source} ({len(self.about)} claims about this figure)"


def figure_claims(wildcards, input):
    """The claims table's claims, for the caption of figure `wildcards.fig` ({} before claims.json exists)."""
    return FigureClaims(results_path("claims.json"), wildcards.fig)


def claims_summary(wildcards, input):
    """The verdict counts of the claims table, for its caption, keyed as in claims.json but `not_stated` for
    `not stated` ({} while claims.json is still to be made)."""
    if not Path(input.json).is_file():
        return {}
    with open(input.json) as handle:
        return {verdict.replace(" ", "_"): n for verdict, n in json.load(handle)["summary"].items()}


def atlas_pulse_sentences(wildcards, input):
    """The accuracy-cost section's sentences on the cheapest accurate pulse runs, from the table, for a caption
    ([] while the table is still to be made)."""
    from spmrepro.atlas.report import pulse_lines
    from spmrepro.atlas.table import read_table

    if not Path(input.table).is_file():
        return []
    return [line for line in pulse_lines(read_table(input.table), ATLAS["report"]["threshold"])
            if line.startswith("At beta = ")]


# The convergence study (workflow/rules/convergence.smk): config `convergence.<experiment>`.
CONVERGENCE = config.get("convergence") or {}


def convergence_levels(experiment):
    """{level id: particles.settled.count} of the experiment's resolutions."""
    return {f"{nx}x{ny}": [nx, ny] for nx, ny in CONVERGENCE[experiment]["counts"]}


def convergence_runs(experiment):
    sweep = CONVERGENCE[experiment].get("sweep", config["simulate"][experiment].get("sweep", {}))
    return sweep_runs(sweep)


def _level_sets(experiment, level, values):
    return {**_sets(experiment, values), "particles.settled.count": convergence_levels(experiment)[level]}


@functools.cache
def convergence_scene(experiment, level, run):
    return resolve_with(experiment, _level_sets(experiment, level, convergence_runs(experiment)[run]))


def check_convergence_scenes():
    """Every resolution's runs resolved before any job starts: a bad count or sweep is one line."""
    for experiment in CONVERGENCE:
        if experiment not in config.get("simulate", {}):
            sys.exit(f"spmrepro: error: convergence.{experiment}: no simulate.{experiment} to take its runs from")
        for level in convergence_levels(experiment):
            for run in convergence_runs(experiment):
                try:
                    scene = convergence_scene(experiment, level, run)
                except InputError as err:
                    sys.exit(f"spmrepro: error: convergence.{experiment} (count {level}, run {run}): {err}")
                if scene["particles"].get("settled") is None:
                    sys.exit(f"spmrepro: error: convergence.{experiment}: its scene has no particles.settled, "
                             "so counts cannot set its resolution")


def _level_settled(wildcards):
    kernel = convergence_scene(wildcards.experiment, wildcards.level, wildcards.run)["kernel"]
    return results_path(f"convergence/{wildcards.experiment}/{wildcards.level}/settled-{kernel}.npz")


def _particle_ratio(experiment, level):
    """The resolution's particle count over that of the experiment's runs under `simulate` (the measured ones)."""
    nx, ny = convergence_levels(experiment)[level]
    mx, my = resolved_run_scene(experiment, next(iter(experiment_runs(experiment))))["particles"]["settled"]["count"]
    return nx * ny / (mx * my)


# A run's cost from the cost table's measurement of the same run at the default resolution (simulate.smk),
# scaled: particles x steps grows as (particle ratio)^(3/2) (docs/how-to/convergence.md, "What it costs").
COST_EXPONENT = 1.5


def convergence_cost(rule_name, experiment, level, key):
    """(wall s, max RSS MB, CPU s) estimated for a convergence job from the cost table's measurement of the same
    job at the default resolution, or None; `key` is the run, or the kernel for a settling."""
    cost = _cost(rule_name, experiment, f"{experiment}.{key}")
    if not cost:
        return None
    ratio = _particle_ratio(experiment, level)
    scale = ratio ** COST_EXPONENT
    return cost[0] * scale, cost[1] * max(ratio, 1.0), cost[2] * scale


def convergence_costs():
    """{"<experiment>/<level>": {run or "settle": estimated CPU seconds}} of the convergence study's particle
    jobs, for spmrepro.job_order: each resolution is ranked as an experiment of its own."""
    costs = {}
    for experiment in CONVERGENCE:
        for level in convergence_levels(experiment):
            jobs = {run: (convergence_cost("simulate", experiment, level, run) or (0, 0, 0))[2]
                    for run in convergence_runs(experiment)}
            jobs[spmrepro.job_order.SETTLE] = sum(
                (convergence_cost("settle", experiment, level, kernel) or (0, 0, 0))[2]
                for kernel in {convergence_scene(experiment, level, run)["kernel"] for run in convergence_runs(experiment)})
            costs[level_key(experiment, level)] = jobs
    return costs


def level_key(experiment, level):
    """A resolution's group for spmrepro.job_order: each resolution is ranked as an experiment of its own."""
    return f"{experiment}/{level}"


def level_group(wildcards):
    """A convergence job's group (level_key) from its wildcards."""
    return level_key(wildcards.experiment, wildcards.level)


def convergence_mem_mb(wildcards):
    cost = convergence_cost("simulate", wildcards.experiment, wildcards.level, wildcards.run)
    return int(1.5 * cost[1] + 100) if cost else 1000


def convergence_runtime(wildcards):
    cost = convergence_cost("simulate", wildcards.experiment, wildcards.level, wildcards.run)
    return int((2 * cost[0] + COLD_COMPILE_S) / 60) + 1 if cost else 60



# The density-tolerance study (workflow/rules/convergence.smk): config `density_tolerance.<experiment>`. Its runs
# are the experiment's runs under `simulate` (same resolution, same settled particles) with
# physics.density_tolerance set; wildcard {level} = "tol<value>".
DENSITY_TOLERANCE = config.get("density_tolerance") or {}
# what each study's levels vary (spmrepro pipeline convergence table --axis), and its levels' data files
STUDY_AXIS = {"convergence": "mean_spacing", "density_tolerance": "density_tolerance"}


def tolerance_levels(experiment):
    """{level id: physics.density_tolerance} of the experiment's tolerances."""
    return {f"tol{tol:g}": tol for tol in DENSITY_TOLERANCE[experiment]["tolerances"]}


def tolerance_runs(experiment):
    sweep = DENSITY_TOLERANCE[experiment].get("sweep", config["simulate"][experiment].get("sweep", {}))
    return sweep_runs(sweep)


def _tolerance_sets(experiment, level, run):
    return {**_sets(experiment, tolerance_runs(experiment)[run]),
            "physics.density_tolerance": tolerance_levels(experiment)[level]}


@functools.cache
def tolerance_scene(experiment, level, run):
    return resolve_with(experiment, _tolerance_sets(experiment, level, run))


def check_tolerance_scenes():
    """Every tolerance's runs resolved before any job starts: a bad tolerance or sweep is one line."""
    for experiment in DENSITY_TOLERANCE:
        if experiment not in config.get("simulate", {}):
            sys.exit(f"spmrepro: error: density_tolerance.{experiment}: no simulate.{experiment} to take its runs from")
        for level in tolerance_levels(experiment):
            for run in tolerance_runs(experiment):
                try:
                    scene = tolerance_scene(experiment, level, run)
                except InputError as err:
                    sys.exit(f"spmrepro: error: density_tolerance.{experiment} ({level}, run {run}): {err}")
                if not scene["variable_h"]:
                    sys.exit(f"spmrepro: error: density_tolerance.{experiment} (run {run}): constant h "
                             "(variable_h: false) does not iterate h; sweep variable_h: [true]")


def _tolerance_settled(wildcards):
    """The settled particles of the experiment's runs under `simulate` (rule settle), for a scene that settles."""
    scene = tolerance_scene(wildcards.experiment, wildcards.level, wildcards.run)
    return results_path(f"sim/{wildcards.experiment}/settled-{scene['kernel']}.npz") if scene["particles"].get("settled") else None


def tolerance_run_inputs(wildcards):
    particles = _tolerance_settled(wildcards)
    return {"scene": scene_file(wildcards), "code": ENGINE_CODE, **({"particles": particles} if particles else {})}


def tolerance_run_options(wildcards):
    options = set_options(_tolerance_sets(wildcards.experiment, wildcards.level, wildcards.run))
    particles = _tolerance_settled(wildcards)
    return options + (f" --particles {particles}" if particles else "")


def study_levels(study, experiment):
    return convergence_levels(experiment) if study == "convergence" else tolerance_levels(experiment)


def study_runs(study, experiment):
    return convergence_runs(experiment) if study == "convergence" else tolerance_runs(experiment)


def study_snapshots(wildcards):
    return [results_path(f"{wildcards.study}/{wildcards.experiment}/{wildcards.level}/{run}/snapshot.npz")
            for run in study_runs(wildcards.study, wildcards.experiment)]


def study_data(wildcards):
    experiments = CONVERGENCE if wildcards.study == "convergence" else DENSITY_TOLERANCE
    return [results_path(f"{wildcards.study}/{e}/{level}.npz") for e in experiments
            for level in study_levels(wildcards.study, e)]
