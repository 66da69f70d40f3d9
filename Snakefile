# spmrepro pipeline: YAML config -> linear jobs (results/data) -> figures -> checks.
# `snakemake --cores 2` builds everything below from config/config.yaml;
# `snakemake --cores 2 --configfile config/quick.yaml` is the same pipeline at CI size, written to
# results/quick/ (every output path goes through results_path() in workflow/rules/common.smk);
# `snakemake --cores 2 fig05` (or `spmrepro figure 5`) rebuilds one figure and only what it needs.
# No science here: every rule calls the `spmrepro` CLI; helpers live in workflow/rules/common.smk.

configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/linear.smk"
# The particle half (Figs 8-11): its data files join FIGURE_DATA, FIGURE_FILES and BENCHMARK_FILES
# (common.smk), so it comes before the figure rule, rule `all` and the benchmark merge read them.
include: "workflow/rules/simulate.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/checks.smk"
# Every rule has a one-line `message:` (the console shows it instead of the rule's file lists).
# Rule `all` writes no tracked file that a rebuild would change (timings go to the git-ignored
# results/benchmarks/); `snakemake --cores 2 cost_table` writes the committed cost table on purpose.
include: "workflow/rules/bench.smk"
# The accuracy-cost atlas (issue 11): its own target `accuracy_cost`, not part of `all`.
include: "workflow/rules/atlas.smk"


rule all:
    default_target: True
    message:
        "all figures, the claims table and the reference check are up to date"
    input:
        FIGURE_FILES,
        results_path("claims.md"),
        results_path("claims.json"),
        results_path("reference/check.json"),
        results_path("benchmarks/all.tsv"),
