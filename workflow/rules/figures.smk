# One figure per job: data files -> results/figures/figNN.pdf and .png (the PNG goes in the report).
# `snakemake --cores 2 fig05` and `snakemake --cores 2 results/figures/fig05.png` both rebuild Fig 5
# (paths under results_path(): results/quick/figures/... with config/quick.yaml).


rule figure:
    input:
        data=figure_data,
        code=figure_code,
    output:
        pdf=results_path("figures/{fig}.pdf"),
        png=report(results_path("figures/{fig}.png"), category="Figures", caption="../report/figure.rst"),
    params:
        claims=figure_claims,  # for the report's caption (workflow/rules/report.smk)
    # the highest: a figure is plotted as soon as its data exist, before any other ready job
    priority: 30
    log:
        results_path("logs/figure/{fig}.log"),
    benchmark:
        results_path("benchmarks/figure/{fig}.tsv")
    message:
        "figure {wildcards.fig} -> {output}"
    wildcard_constraints:
        fig="|".join(FIGURE_DATA),
    conda:
        ENV
    shell:
        "spmrepro pipeline plot {wildcards.fig} {input.data} --output {output.pdf} --output {output.png} 2> {log}"


# One target rule per figure (fig01 ... fig12), as `spmrepro figure N` asks for them.
for fig in FIGURE_DATA:

    rule:
        name:
            fig
        input:
            figure_files(fig),
        message:
            f"{fig} is up to date"
