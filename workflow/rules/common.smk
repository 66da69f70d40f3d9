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
import json
import os
import sys
from pathlib import Path

import numpy
import spmrepro.config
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


# Which data files each figure draws (the figure modules check the kinds).
FIGURE_DATA = {
    "fig01": ["angle_xi1"],
    "fig02": ["angle_xi1"],
    "fig03": ["angle_xi_half"],
    "fig04": ["map_standard"],
    "fig05": ["map_standard"],
    "fig06": ["lines"],
    "fig07": ["beta_scan"],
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
