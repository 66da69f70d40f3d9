# The particle experiments at several resolutions: `snakemake --cores 2 convergence`, not part of rule `all`
# (at full size its runs take hours). Config `convergence.<experiment>`: counts, the particles.settled.count
# of each resolution (wildcard {level} = "<nx>x<ny>"), and optionally sweep (default: simulate.<experiment>'s).
# Every run is the experiment's run of simulate.smk (scene, `set` overrides, sweep values) with the count set.
#
#   convergence_settle    <results>/convergence/<experiment>/<level>/settled-<kernel>.npz   (`spmrepro settle`)
#   convergence_simulate  <results>/convergence/<experiment>/<level>/<run>/snapshot.npz     (`spmrepro simulate`)
#   convergence_analyse   <results>/convergence/<experiment>/<level>.npz                    (`spmrepro pipeline analyse`)
#   convergence_table     <results>/convergence.csv, convergence.json   (spmrepro/checks/convergence.py: the
#                         claims measures per resolution and the default resolution by the rule)
#   convergence_figure    <results>/figures/convergence.png, .pdf
CONVERGENCE_CODE = code(*RUN_CODE, *EXPERIMENT_READ_CODE, "linear/scans.py", "checks/convergence.py",
                        "checks/experiment_claims.py", "checks/claims.py")


check_convergence_scenes()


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


rule convergence_analyse:
    input:
        snapshots=lambda w: [results_path(f"convergence/{w.experiment}/{w.level}/{run}/snapshot.npz")
                             for run in convergence_runs(w.experiment)],
        code=analyse_code,
    output:
        results_path("convergence/{experiment}/{level}.npz"),
    message:
        "analyse {wildcards.experiment} (count {wildcards.level}) -> {output}"
    log:
        results_path("logs/convergence_analyse/{experiment}/{level}.log"),
    wildcard_constraints:
        experiment="|".join(CONVERGENCE) or "none",
        level=r"\d+x\d+",
    conda:
        ENV
    shell:
        "spmrepro pipeline analyse {wildcards.experiment} {input.snapshots} --output {output} 2> {log}"


rule convergence_table:
    input:
        data=convergence_data(),
        code=CONVERGENCE_CODE,
    output:
        csv=results_path("convergence.csv"),
        json=results_path("convergence.json"),
    message:
        "convergence: the claims measures against resolution, the default resolution -> {output}"
    log:
        results_path("logs/convergence_table.log"),
    conda:
        ENV
    shell:
        "spmrepro pipeline convergence table {input.data} --output {output.csv} --output {output.json} 2> {log}"


rule convergence_figure:
    input:
        table=results_path("convergence.json"),
        code=CONVERGENCE_CODE + code("figures/style.py"),
    output:
        pdf=results_path("figures/convergence.pdf"),
        png=results_path("figures/convergence.png"),
    message:
        "convergence: each measure against mean particle spacing -> {output}"
    log:
        results_path("logs/convergence_figure.log"),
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
