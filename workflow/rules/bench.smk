# Costs: every rule writes a benchmark file under <results>/benchmarks/ (git-ignored); rule
# merge_benchmarks merges them into <results>/benchmarks/all.tsv on every run. The committed cost table
# <results>/benchmarks.tsv is written only on purpose, `snakemake --cores 2 cost_table`, so a rebuild
# never rewrites a tracked file with new timings.


rule merge_benchmarks:
    input:
        BENCHMARK_FILES,
    output:
        results_path("benchmarks/all.tsv"),
    log:
        results_path("logs/merge_benchmarks.log"),
    message:
        "timings of every job -> {output}"
    conda:
        ENV
    script:
        "../scripts/merge_benchmarks.py"


rule cost_table:
    input:
        results_path("benchmarks/all.tsv"),
    output:
        results_path("benchmarks.tsv"),
    message:
        "cost table (the timings of the last run of each job) -> {output}"
    log:
        results_path("logs/cost_table.log"),
    conda:
        ENV
    shell:
        "cp {input} {output} 2> {log}"
