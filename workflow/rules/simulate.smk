# The particle half (paper §5, §6.1; Figs 8-11): scene -> (settled particles) -> run -> figure data.
#
#   config `simulate.<experiment>`: scene (a file under config/scenes/), sweep (lists of xi, beta, kernel:
#   one run per combination), set (overrides for every run and for the settling, e.g. resolution in
#   config/quick.yaml), threads.
#   settle    <results>/sim/<experiment>/settled-<kernel>.npz   (`spmrepro settle`; scenes with
#             particles.settled only; shared by every run of that kernel)
#   simulate  <results>/sim/<experiment>/<run>/snapshot.npz     (`spmrepro simulate --set ...`; a rerun after
#             a killed job resumes from <run>/checkpoint.npz when the scene is unchanged)
#   analyse   <results>/data/<experiment>.npz                   (`spmrepro pipeline analyse`: exact solutions, measures)
# The figure rule (figures.smk) draws Figs 8-11 from those data files like any other figure.
import yaml

SWEEP_KEYS = {"xi": "physics.xi", "beta": "initial.magnetic_field.beta", "kernel": "kernel"}
ENGINE_CODE = code(*RUN_CODE, "kernels.py", *sorted(f"sim/{p.name}" for p in (PACKAGE / "sim").glob("*.py")))
EXPERIMENT_READ_CODE = ["experiments/__init__.py", "experiments/snapshot.py", "sim/run.py"]
EXPERIMENT_CODE = code(*EXPERIMENT_READ_CODE, "checks/experiment_claims.py")
EXPERIMENTS = list(config.get("simulate", {}))
EXPERIMENTS_REFERENCE_FILE = "results/reference/experiments.json"
EXPERIMENT_REFERENCE_CODE = code(*EXPERIMENT_READ_CODE, "checks/experiment_reference.py")
# Checked against the stored values if there are any (`spmrepro reference update-experiments` writes them);
# without them, the reference check covers the linear numbers only.
EXPERIMENTS_CHECKED = EXPERIMENTS if Path(EXPERIMENTS_REFERENCE_FILE).is_file() else []
EXPERIMENT_CHECK_OPTIONS = " ".join(
    [f"--experiments-reference {EXPERIMENTS_REFERENCE_FILE}"] * bool(EXPERIMENTS_CHECKED)
    + [f"--experiments {data_file(e)}" for e in EXPERIMENTS_CHECKED])


def analyse_code(wildcards):
    """The analyse command, the experiment's own module, the snapshot reader and the data writer."""
    return code(*RUN_CODE, *EXPERIMENT_READ_CODE, "experiments/cli.py", f"experiments/{wildcards.experiment}.py",
                "kernels.py", "linear/scans.py")


def _label(key, value):
    return f"{key}{value:g}" if isinstance(value, (int, float)) else str(value)


def experiment_runs(experiment):
    """{run id: {sweep key: value}} for every combination of the experiment's sweep lists."""
    sweep = config["simulate"][experiment].get("sweep", {})
    runs = [{}]
    for key in SWEEP_KEYS:
        if key in sweep:
            runs = [{**run, key: value} for run in runs for value in sweep[key]]
    return {"_".join(_label(k, v) for k, v in run.items()) or "run": run for run in runs}


def scene_file(wildcards):
    return config["simulate"][wildcards.experiment]["scene"]


def _scene(experiment):
    with open(config["simulate"][experiment]["scene"]) as handle:
        return yaml.safe_load(handle)


def _overrides(experiment, values):
    sets = {**config["simulate"][experiment].get("set", {}), **{SWEEP_KEYS[k]: v for k, v in values.items()}}
    return " ".join(f"--set {key}={json.dumps(value)!r}" for key, value in sorted(sets.items()))


def run_kernel(experiment, run):
    return experiment_runs(experiment)[run].get("kernel", _scene(experiment).get("kernel", "truncated-gaussian"))


def run_inputs(wildcards):
    inputs = {"scene": scene_file(wildcards), "code": ENGINE_CODE}
    if "settled" in _scene(wildcards.experiment).get("particles", {}):
        kernel = run_kernel(wildcards.experiment, wildcards.run)
        inputs["particles"] = results_path(f"sim/{wildcards.experiment}/settled-{kernel}.npz")
    return inputs


def run_options(wildcards):
    options = _overrides(wildcards.experiment, experiment_runs(wildcards.experiment)[wildcards.run])
    if "settled" in _scene(wildcards.experiment).get("particles", {}):
        kernel = run_kernel(wildcards.experiment, wildcards.run)
        options += f" --particles {results_path(f'sim/{wildcards.experiment}/settled-{kernel}.npz')}"
    return options


def settle_options(wildcards):
    return _overrides(wildcards.experiment, {"kernel": wildcards.kernel})


def experiment_threads(wildcards):
    return config["simulate"][wildcards.experiment].get("threads", 1)


# Resources from measurement, not guesses: the committed cost table (results/benchmarks.tsv, written on
# purpose by `snakemake --cores 2 cost_table` after a full rebuild) holds each job's wall time and peak
# memory. A job asks for 1.5x its measured memory (+100 MB) and 2x its measured wall time (+6 min); a job
# the table does not hold takes the largest measurement of its experiment (CI-sized jobs are smaller than
# the full ones measured); only a job of an experiment never measured asks for the fallback 1000 MB, 60 min.
COST_TABLE = "results/benchmarks.tsv"


def _measured():
    table = {}
    if Path(COST_TABLE).is_file():
        with open(COST_TABLE) as handle:
            next(handle)
            for line in handle:
                rule_name, wildcards, wall, rss = line.rstrip("\n").split("\t")[:4]
                if rss != "NA":
                    table[(rule_name, wildcards)] = (float(wall), float(rss))
    return table


MEASURED = _measured()


def _cost(rule_name, experiment, key):
    exact = MEASURED.get((rule_name, key))
    if exact:
        return exact
    same = [v for (r, w), v in MEASURED.items() if r == rule_name and w.split(".")[0] == experiment]
    return (max(v[0] for v in same), max(v[1] for v in same)) if same else None


# A job's measured wall time may be a cache load's; on a fresh node numba first compiles (bench/engine.py: 44-56 s
# for everything up to the first step, quiet machine), so the runtime limit adds 5 min for that and a loaded node.
COLD_COMPILE_S = 300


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



def experiment_snapshots(wildcards):
    return [results_path(f"sim/{wildcards.experiment}/{run}/snapshot.npz") for run in experiment_runs(wildcards.experiment)]


FIGURE_OF_EXPERIMENT = {"isolated_wave": "fig08", "colliding_flows": "fig09", "hydrostatic": "fig10", "blast_wave": "fig11"}
for _experiment in EXPERIMENTS:
    _fig = FIGURE_OF_EXPERIMENT[_experiment]
    FIGURE_DATA[_fig] = [_experiment]
    FIGURE_EXTRA_CODE[_fig] = ["experiments/snapshot.py"]
    FIGURE_FILES += figure_files(_fig)
    BENCHMARK_FILES += [results_path(f"benchmarks/figure/{_fig}.tsv"), results_path(f"benchmarks/analyse/{_experiment}.tsv")]
    BENCHMARK_FILES += [results_path(f"benchmarks/simulate/{_experiment}.{run}.tsv") for run in experiment_runs(_experiment)]
    if "settled" in _scene(_experiment).get("particles", {}):
        BENCHMARK_FILES += [results_path(f"benchmarks/settle/{_experiment}.{k}.tsv")
                            for k in sorted({run_kernel(_experiment, run) for run in experiment_runs(_experiment)})]


rule settle:
    input:
        scene=scene_file,
        code=ENGINE_CODE,
    output:
        results_path("sim/{experiment}/settled-{kernel}.npz"),
    message:
        "settle {wildcards.experiment} particles ({wildcards.kernel}) -> {output}"
    params:
        options=settle_options,
    threads: experiment_threads
    resources:
        mem_mb=measured_mem_mb("settle"),
        runtime=measured_runtime("settle"),
    log:
        results_path("logs/settle/{experiment}/{kernel}.log"),
    benchmark:
        results_path("benchmarks/settle/{experiment}.{kernel}.tsv")
    wildcard_constraints:
        experiment="|".join(EXPERIMENTS) or "none",
    conda:
        ENV
    shell:
        "spmrepro settle {input.scene} --output {output} {params.options} --threads {threads} 2> {log}"


rule simulate:
    input:
        unpack(run_inputs),
    output:
        snapshot=results_path("sim/{experiment}/{run}/snapshot.npz"),
        summary=results_path("sim/{experiment}/{run}/summary.json"),
    message:
        "simulate {wildcards.experiment} {wildcards.run} -> {output.snapshot} (progress: {log})"
    params:
        options=run_options,
        outdir=lambda wildcards, output: str(Path(output.snapshot).parent),
    threads: experiment_threads
    resources:
        mem_mb=measured_mem_mb("simulate"),
        runtime=measured_runtime("simulate"),
    log:
        results_path("logs/simulate/{experiment}/{run}.log"),
    benchmark:
        results_path("benchmarks/simulate/{experiment}.{run}.tsv")
    wildcard_constraints:
        experiment="|".join(EXPERIMENTS) or "none",
        run="[^/]+",
    conda:
        ENV
    shell:
        "spmrepro simulate {input.scene} --output {params.outdir} {params.options} --threads {threads} "
        "--resume-if-unchanged --no-progress 2> {log}"


rule analyse:
    input:
        snapshots=experiment_snapshots,
        code=analyse_code,
    output:
        results_path("data/{experiment}.npz"),
    # as soon as an experiment's runs are done, before further particle runs, so its figure follows
    priority: 20
    message:
        "analyse {wildcards.experiment} -> {output}"
    log:
        results_path("logs/analyse/{experiment}.log"),
    benchmark:
        results_path("benchmarks/analyse/{experiment}.tsv")
    wildcard_constraints:
        experiment="|".join(EXPERIMENTS) or "none",
    conda:
        ENV
    shell:
        "spmrepro pipeline analyse {wildcards.experiment} {input.snapshots} --output {output} 2> {log}"
