# The accuracy-cost atlas: `snakemake --cores 2 accuracy_cost`. Not part of rule `all`: its
# table holds this machine's timings, so a default rebuild never rewrites the committed atlas files.
#
#   atlas_linear   <results>/atlas/linear.json            worst phase errors (spmrepro/atlas/linear.py)
#   atlas_probe    <results>/atlas/probe-{stress}.json    engine cost per (kernel, h) (spmrepro/atlas/probe.py)
#   atlas_probe_tolerance  <results>/atlas/probe-tolerance.json   engine cost per density tolerance, variable h
#                  (config accuracy_cost.density_tolerance; without that section the atlas has no such axis)
#   atlas_pulse    <results>/atlas/pulse/{run}/           one fixed-width pulse run (`spmrepro simulate`), the
#                  density-tolerance axis's runs among them
#   atlas_table    <results>/accuracy_cost.csv            everything joined (spmrepro/atlas/table.py)
#   atlas_figure   <results>/figures/accuracy_cost.png
#   atlas_report   <results>/accuracy_cost.md             the generated page: sentences, recommendation table
# and, for the report, rule accuracy_cost_table (report.smk): <results>/accuracy_cost.html.
from spmrepro.atlas.pulse import pulse_runs, tolerance_axis_runs
from spmrepro.atlas.treatment import TREATMENTS

ATLAS = config.get("accuracy_cost")
ATLAS_SPEC = json.dumps(ATLAS, sort_keys=True) if ATLAS else "{}"
ATLAS_RUNS = {**pulse_runs(ATLAS["pulse"]), **tolerance_axis_runs(ATLAS)} if ATLAS else {}
ATLAS_TOLERANCE_PROBE = [results_path("atlas/probe-tolerance.json")] if ATLAS and "density_tolerance" in ATLAS else []
ATLAS_CODE = code(*RUN_CODE, "config.schema.yaml", "atlas/__init__.py", "atlas/cli.py")


rule atlas_linear:
    input:
        code=ATLAS_CODE + code(*SOLVER_CODE, "atlas/linear.py"),
    output:
        results_path("atlas/linear.json"),
    message:
        "atlas: worst linear phase errors of every kernel, h, xi, beta -> {output}"
    params:
        spec=ATLAS_SPEC,
    log:
        results_path("logs/atlas_linear.log"),
    benchmark:
        results_path("benchmarks/atlas_linear/linear.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas linear --spec {params.spec:q} --output {output} 2> {log}"


rule atlas_probe:
    input:
        scene=ATLAS["probe"]["scene"] if ATLAS else [],
        code=ATLAS_CODE + ENGINE_CODE + code("atlas/probe.py", "atlas/treatment.py"),
    output:
        results_path("atlas/probe-{stress}.json"),
    message:
        "atlas: the engine's seconds per particle-step ({wildcards.stress} stress) -> {output}"
    params:
        spec=ATLAS_SPEC,
    wildcard_constraints:
        stress="|".join(TREATMENTS),
    log:
        results_path("logs/atlas_probe/{stress}.log"),
    benchmark:
        results_path("benchmarks/atlas_probe/{stress}.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas probe --spec {params.spec:q} --stress {wildcards.stress} --output {output} 2> {log}"


rule atlas_probe_tolerance:
    input:
        scene=ATLAS["probe"]["scene"] if ATLAS else [],
        code=ATLAS_CODE + ENGINE_CODE + code("atlas/probe.py", "atlas/treatment.py"),
    output:
        results_path("atlas/probe-tolerance.json"),
    message:
        "atlas: the engine's seconds per particle-step at each density tolerance (variable h) -> {output}"
    params:
        spec=ATLAS_SPEC,
    log:
        results_path("logs/atlas_probe/tolerance.log"),
    benchmark:
        results_path("benchmarks/atlas_probe/tolerance.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas probe-tolerance --spec {params.spec:q} --output {output} 2> {log}"


rule atlas_pulse:
    input:
        scene=ATLAS["pulse"]["scene"] if ATLAS else [],
        code=ENGINE_CODE,
    output:
        summary=results_path("atlas/pulse/{run}/summary.json"),
    message:
        "atlas: fixed-width pulse {wildcards.run}"
    params:
        options=atlas_run_options,
        outdir=lambda wildcards, output: str(Path(output.summary).parent),
    wildcard_constraints:
        run="|".join(ATLAS_RUNS) or "none",
    log:
        results_path("logs/atlas_pulse/{run}.log"),
    benchmark:
        results_path("benchmarks/atlas_pulse/{run}.tsv")
    conda:
        ENV
    shell:
        # exit 3: a guard stopped the run (it blew up: NaN, clumping, a collapsed step); its summary.json says
        # so and the table records the run as unstable. A snapshot.npz is written only by a finished run.
        "spmrepro simulate {input.scene} --output {params.outdir} {params.options} --threads 1 --no-progress 2> {log}"
        " || test $? -eq 3"


rule atlas_table:
    input:
        linear=results_path("atlas/linear.json"),
        probes=[results_path(f"atlas/probe-{s}.json") for s in (ATLAS["probe"]["stress"] if ATLAS else [])],
        tolerance_probe=ATLAS_TOLERANCE_PROBE,
        runs=[results_path(f"atlas/pulse/{run}/summary.json") for run in ATLAS_RUNS],
        benchmarks=[results_path(f"benchmarks/atlas_pulse/{run}.tsv") for run in ATLAS_RUNS],
        code=ATLAS_CODE + code("atlas/table.py", "atlas/pulse.py", "atlas/treatment.py", "atlas/linear.py",
                               "experiments/isolated_wave.py", "experiments/snapshot.py"),
    output:
        results_path("accuracy_cost.csv"),
    message:
        "atlas: the accuracy-cost table -> {output}"
    params:
        options=atlas_table_options,
    log:
        results_path("logs/atlas_table.log"),
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas table --linear {input.linear} {params.options} --output {output} 2> {log}"


rule atlas_figure:
    input:
        table=results_path("accuracy_cost.csv"),
        code=ATLAS_CODE + code("atlas/figure.py", "atlas/pareto.py", "atlas/table.py", "figures/style.py"),
    output:
        report(results_path("figures/accuracy_cost.png"), category="Figures", caption="../report/accuracy_cost.rst"),
    message:
        "atlas: error against cost, Pareto fronts, convergence -> {output}"
    params:
        spec=ATLAS_SPEC,
        pulse=atlas_pulse_sentences,  # for the report's caption (workflow/rules/report.smk)
    log:
        results_path("logs/atlas_figure.log"),
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas plot {input.table} --spec {params.spec:q} --output {output} 2> {log}"


rule atlas_report:
    input:
        table=results_path("accuracy_cost.csv"),
        code=ATLAS_CODE + code("atlas/report.py", "atlas/table.py", "atlas/treatment.py"),
    output:
        results_path("accuracy_cost.md"),
    message:
        "atlas: the accuracy-cost page from the table -> {output}"
    params:
        spec=ATLAS_SPEC,
    log:
        results_path("logs/atlas_report.log"),
    conda:
        ENV
    shell:
        "spmrepro pipeline atlas report {input.table} --spec {params.spec:q} --output {output} 2> {log}"


rule accuracy_cost:
    message:
        "the accuracy-cost atlas is up to date"
    input:
        results_path("accuracy_cost.csv"),
        results_path("figures/accuracy_cost.png"),
        results_path("accuracy_cost.md"),
        results_path("accuracy_cost.html"),
