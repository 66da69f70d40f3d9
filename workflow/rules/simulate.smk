# The particle half (paper §5, §6.1; Figs 8-11): scene -> (settled particles) -> run -> figure data.
#
#   config `simulate.<experiment>`: scene (a file under config/scenes/), sweep (lists of xi, beta, kernel,
#   variable_h: one run per combination; a run with variable_h true is named ..._variable-h), set (overrides for every run and for the settling, e.g. resolution in
#   config/quick.yaml), threads.
#   settle    <results>/sim/<experiment>/settled-<kernel>.npz   (`spmrepro settle`; scenes with
#             particles.settled only; shared by every run of that kernel)
#   simulate  <results>/sim/<experiment>/<run>/snapshot.npz     (`spmrepro simulate --set ...`; a rerun after
#             a killed job resumes from <run>/checkpoint.npz when the scene is unchanged)
#   analyse   <results>/data/<experiment>.npz                   (`spmrepro pipeline analyse`: exact solutions, measures)
# The figure rule (figures.smk) draws Figs 8-11 from those data files like any other figure.
SWEEP_KEYS = {"xi": "physics.xi", "beta": "initial.magnetic_field.beta", "kernel": "kernel", "variable_h": "variable_h"}
# the command's dispatch and config reader, and the engine's source as the package lists it
ENGINE_CODE = code(*RUN_CODE, *spmrepro.sim.sources.files(spmrepro.sim.sources.ENGINE))
EXPERIMENT_READ_CODE = ["experiments/__init__.py", "experiments/snapshot.py", "sim/run.py"]
# the analysis reads each snapshot's scene resolved against the schema (spmrepro.sim.scene.fill_defaults)
ANALYSE_CODE = [*RUN_CODE, *EXPERIMENT_READ_CODE, "experiments/cli.py", "kernels.py", "linear/scans.py",
                "sim/scene.py", "sim/scene.schema.yaml"]
# the isolated wave's analysis adds each run's linear prediction (spmrepro.linear.pulse)
ANALYSE_EXTRA_CODE = {"isolated_wave": [*SOLVER_CODE, "linear/pulse.py"]}
EXPERIMENT_CODE = code(*EXPERIMENT_READ_CODE, "checks/experiment_claims.py")
EXPERIMENTS = list(config.get("simulate", {}))
EXPERIMENTS_REFERENCE_FILE = "results/reference/experiments.json"
EXPERIMENT_REFERENCE_CODE = code(*EXPERIMENT_READ_CODE, "checks/experiment_reference.py")
# Checked against the stored values if there are any (`spmrepro reference update-experiments` writes them);
# without them, the reference check covers the linear numbers only.
EXPERIMENTS_CHECKED = EXPERIMENTS if Path(EXPERIMENTS_REFERENCE_FILE).is_file() else []
# Every run's scene, resolved by the package (overrides and defaults applied, checked) before any job runs.
check_run_scenes(EXPERIMENTS)
# Resources from measurement, not guesses: the committed cost table (results/benchmarks.tsv, written on
# purpose by `snakemake --cores 2 cost_table` after a full rebuild) holds each job's wall time and peak
# memory. A job asks for 1.5x its measured memory (+100 MB) and 2x its measured wall time (+6 min); a job
# the table does not hold takes the largest measurement of its experiment (CI-sized jobs are smaller than
# the full ones measured); only a job of an experiment never measured asks for the fallback 1000 MB, 60 min.
COST_TABLE = "results/benchmarks.tsv"
MEASURED = measured_costs(COST_TABLE)
# The order the particle jobs start in, from their measured CPU seconds (spmrepro/job_order.py): the longest
# chain of particle jobs first; `python bench/schedule.py` replays it with the measured costs.
PARTICLE_PRIORITY = spmrepro.job_order.particle_priorities(particle_costs(EXPERIMENTS))
# A job's measured wall time may be a cache load's; on a fresh node numba first compiles (bench/engine.py: 44-56 s
# for everything up to the first step, quiet machine), so the runtime limit adds 5 min for that and a loaded node.
COLD_COMPILE_S = 300

FIGURE_OF_EXPERIMENT = {"isolated_wave": "fig08", "colliding_flows": "fig09", "hydrostatic": "fig10", "blast_wave": "fig11"}
for _experiment in EXPERIMENTS:
    _fig = FIGURE_OF_EXPERIMENT[_experiment]
    FIGURE_DATA[_fig] = [_experiment]
    FIGURE_EXTRA_CODE[_fig] = ["experiments/snapshot.py"]
    FIGURE_FILES += figure_files(_fig)
    BENCHMARK_FILES += [results_path(f"benchmarks/figure/{_fig}.tsv"), results_path(f"benchmarks/analyse/{_experiment}.tsv")]
    BENCHMARK_FILES += [results_path(f"benchmarks/simulate/{_experiment}.{run}.tsv") for run in experiment_runs(_experiment)]
    BENCHMARK_FILES += [results_path(f"benchmarks/settle/{_experiment}.{k}.tsv") for k in settled_kernels(_experiment)]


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
    priority: job_priority(PARTICLE_PRIORITY, settle=True)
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
    priority: job_priority(PARTICLE_PRIORITY, settle=False)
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
