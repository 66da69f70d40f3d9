# The particle experiments at several resolutions, and at several h-iteration tolerances: `snakemake --cores 2
# convergence` and `snakemake --cores 2 density_tolerance`, not part of rule `all` (at full size their runs take
# hours). Both are studies {study} of spmrepro/checks/convergence.py, one axis each (STUDY_AXIS, common.smk).
#
# convergence: config `convergence.<experiment>`: counts, the particles.settled.count of each resolution
# (wildcard {level} = "<nx>x<ny>"), and optionally sweep (default: simulate.<experiment>'s). Every run is the
# experiment's run of simulate.smk (scene, `set` overrides, sweep values) with the count set.
#   convergence_settle    <results>/convergence/<experiment>/<level>/settled-<kernel>.npz   (`spmrepro settle`)
#   convergence_simulate  <results>/convergence/<experiment>/<level>/<run>/snapshot.npz     (`spmrepro simulate`)
# density_tolerance: config `density_tolerance.<experiment>`: tolerances, the physics.density_tolerance of each
# level (wildcard {level} = "tol<value>"), and optionally sweep (default: simulate.<experiment>'s; variable h only).
# Every run is the experiment's run of simulate.smk with the tolerance set, started from the same settled
# particles (rule settle's), so its measures differ from one tolerance to the next by the tolerance alone.
#   tolerance_simulate    <results>/density_tolerance/<experiment>/<level>/<run>/snapshot.npz
# Both:
#   convergence_analyse   <results>/<study>/<experiment>/<level>.npz                        (`spmrepro pipeline analyse`)
#   convergence_table     <results>/<study>.csv, <study>.json   (spmrepro/checks/convergence.py: the claims
#                         measures per level and the default level by the rule)
#   convergence_figure    <results>/figures/<study>.png, .pdf
CONVERGENCE_CODE = code(*RUN_CODE, *EXPERIMENT_READ_CODE, "linear/scans.py", "checks/convergence.py",
                        "checks/experiment_claims.py", "checks/claims.py")


check_convergence_scenes()
check_tolerance_scenes()
CONVERGENCE_PRIORITY = spmrepro.job_order.particle_priorities(convergence_costs())


rule convergence_settle:
    input:
        scene=scene_file,
        code=ENGINE_CODE,
    output:
        results_path("convergence/{experiment}/{level}/settled-{kernel}.npz"),
    message:
        "settle {wildcards.experiment} particles ({wildcards.kernel}, count {wildcards.level}) -> {output}"
    params:
        options=lambda w: set_options(_level_sets(w.experiment, w.level, {"kernel": w.kernel})),
    priority: job_priority(CONVERGENCE_PRIORITY, settle=True, group=level_group)
    threads: experiment_threads
    log:
        results_path("logs/convergence_settle/{experiment}/{level}/{kernel}.log"),
    benchmark:
        results_path("benchmarks/convergence_settle/{experiment}.{level}.{kernel}.tsv")
    wildcard_constraints:
        experiment="|".join(CONVERGENCE) or "none",
        level=r"\d+x\d+",
    conda:
        ENV
    shell:
        "spmrepro settle {input.scene} --output {output} {params.options} --threads {threads} 2> {log}"


rule convergence_simulate:
    input:
        scene=scene_file,
        code=ENGINE_CODE,
        particles=_level_settled,
    output:
        snapshot=results_path("convergence/{experiment}/{level}/{run}/snapshot.npz"),
        summary=results_path("convergence/{experiment}/{level}/{run}/summary.json"),
    message:
        "simulate {wildcards.experiment} {wildcards.run} (count {wildcards.level}) -> {output.snapshot}"
    params:
        options=lambda w: set_options(_level_sets(w.experiment, w.level, convergence_runs(w.experiment)[w.run])),
        outdir=lambda wildcards, output: str(Path(output.snapshot).parent),
    priority: job_priority(CONVERGENCE_PRIORITY, settle=False, group=level_group)
    threads: experiment_threads
    resources:
        mem_mb=convergence_mem_mb,
        runtime=convergence_runtime,
    log:
        results_path("logs/convergence_simulate/{experiment}/{level}/{run}.log"),
    benchmark:
        results_path("benchmarks/convergence_simulate/{experiment}.{level}.{run}.tsv")
    wildcard_constraints:
        experiment="|".join(CONVERGENCE) or "none",
        level=r"\d+x\d+",
        run="[^/]+",
    conda:
        ENV
    shell:
        "spmrepro simulate {input.scene} --output {params.outdir} {params.options} --particles {input.particles} "
        "--threads {threads} --resume-if-unchanged --no-progress 2> {log}"


rule tolerance_simulate:
    input:
        unpack(tolerance_run_inputs),
    output:
        snapshot=results_path("density_tolerance/{experiment}/{level}/{run}/snapshot.npz"),
        summary=results_path("density_tolerance/{experiment}/{level}/{run}/summary.json"),
    message:
        "simulate {wildcards.experiment} {wildcards.run} (density tolerance {wildcards.level}) -> {output.snapshot}"
    params:
        options=tolerance_run_options,
        outdir=lambda wildcards, output: str(Path(output.snapshot).parent),
    threads: experiment_threads
    resources:
        mem_mb=measured_mem_mb("simulate"),
        runtime=measured_runtime("simulate"),
    log:
        results_path("logs/tolerance_simulate/{experiment}/{level}/{run}.log"),
    benchmark:
        results_path("benchmarks/tolerance_simulate/{experiment}.{level}.{run}.tsv")
    wildcard_constraints:
        experiment="|".join(DENSITY_TOLERANCE) or "none",
        level=r"tol[^/]+",
        run="[^/]+",
    conda:
        ENV
    shell:
        "spmrepro simulate {input.scene} --output {params.outdir} {params.options} --threads {threads} "
        "--resume-if-unchanged --no-progress 2> {log}"


rule convergence_analyse:
    input:
        snapshots=study_snapshots,
        code=analyse_code,
    output:
        results_path("{study}/{experiment}/{level}.npz"),
    message:
        "analyse {wildcards.experiment} ({wildcards.study} level {wildcards.level}) -> {output}"
    log:
        results_path("logs/{study}_analyse/{experiment}/{level}.log"),
    wildcard_constraints:
        study="|".join(STUDY_AXIS),
        experiment="|".join({**CONVERGENCE, **DENSITY_TOLERANCE}) or "none",
        level=r"[^/]+",
    conda:
        ENV
    shell:
        "spmrepro pipeline analyse {wildcards.experiment} {input.snapshots} --output {output} 2> {log}"


rule convergence_table:
    input:
        data=study_data,
        code=CONVERGENCE_CODE,
    output:
        csv=results_path("{study}.csv"),
        json=results_path("{study}.json"),
    message:
        "{wildcards.study}: the claims measures against each level, the default level -> {output}"
    params:
        axis=lambda wildcards: STUDY_AXIS[wildcards.study],
    log:
        results_path("logs/{study}_table.log"),
    wildcard_constraints:
        study="|".join(STUDY_AXIS),
    conda:
        ENV
    shell:
        "spmrepro pipeline convergence table --axis {params.axis} {input.data} --output {output.csv} "
        "--output {output.json} 2> {log}"


rule convergence_figure:
    input:
        table=results_path("{study}.json"),
        code=CONVERGENCE_CODE + code("figures/style.py"),
    output:
        pdf=results_path("figures/{study}.pdf"),
        png=results_path("figures/{study}.png"),
    message:
        "{wildcards.study}: each measure against its level -> {output}"
    log:
        results_path("logs/{study}_figure.log"),
    wildcard_constraints:
        study="|".join(STUDY_AXIS),
    conda:
        ENV
    shell:
        "spmrepro pipeline convergence plot {input.table} --output {output.pdf} --output {output.png} 2> {log}"


rule convergence:
    message:
        "the convergence study is up to date"
    input:
        results_path("convergence.csv"),
        results_path("convergence.json"),
        results_path("figures/convergence.png"),


rule density_tolerance:
    message:
        "the density-tolerance study is up to date"
    input:
        results_path("density_tolerance.csv"),
        results_path("density_tolerance.json"),
        results_path("figures/density_tolerance.png"),
