# One figure per job: data files -> results/figures/figNN.pdf and .png (the PNG goes in the report).
# `snakemake --cores 2 fig05` and `snakemake --cores 2 results/figures/fig05.png` both rebuild Fig 5.


rule figure:
    input:
        data=figure_data,
        code=figure_code,
    output:
        pdf="results/figures/{fig}.pdf",
        png=report("results/figures/{fig}.png", category="Figures", caption="../report/figure.rst"),
    log:
        "results/logs/figure/{fig}.log",
    benchmark:
        "results/benchmarks/figure/{fig}.tsv"
    wildcard_constraints:
        fig="|".join(FIGURE_DATA),
    conda:
        ENV
    shell:
        "spmrepro plot {wildcards.fig} {input.data} --output {output.pdf} --output {output.png} 2> {log}"


rule fig01:
    input:
        "results/figures/fig01.pdf",
        "results/figures/fig01.png",


rule fig02:
    input:
        "results/figures/fig02.pdf",
        "results/figures/fig02.png",


rule fig03:
    input:
        "results/figures/fig03.pdf",
        "results/figures/fig03.png",


rule fig04:
    input:
        "results/figures/fig04.pdf",
        "results/figures/fig04.png",


rule fig05:
    input:
        "results/figures/fig05.pdf",
        "results/figures/fig05.png",


rule fig06:
    input:
        "results/figures/fig06.pdf",
        "results/figures/fig06.png",


rule fig07:
    input:
        "results/figures/fig07.pdf",
        "results/figures/fig07.png",


rule fig12:
    input:
        "results/figures/fig12.pdf",
        "results/figures/fig12.png",
