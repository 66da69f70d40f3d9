# spmrepro pipeline: YAML config -> linear jobs (results/data) -> figures -> checks.
# `snakemake --cores 2` builds everything below from config/config.yaml;
# `snakemake --cores 2 --configfile config/quick.yaml` is the same pipeline at CI size, written to
# results/quick/ (every output path goes through results_path() in workflow/rules/common.smk);
# `snakemake --cores 2 fig05` (or `spmrepro figure 5`) rebuilds one figure and only what it needs;
# `snakemake --report report.html all accuracy_cost` writes the HTML report of the results as they are
# (every figure with its caption, the claims and accuracy-cost tables; nothing is rerun).
# No science here: every computing rule calls the `spmrepro` CLI (the report pages and the timing merge
# are scripts in workflow/scripts/); helpers live in workflow/rules/common.smk.

configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
# The report's pages and caption numbers: before the rules whose params use them.
include: "workflow/rules/report.smk"
include: "workflow/rules/linear.smk"
# The particle half (Figs 8-11): its data files join FIGURE_DATA, FIGURE_FILES and BENCHMARK_FILES
# (common.smk), so it comes before the figure rule, rule `all` and the benchmark merge read them.
include: "workflow/rules/simulate.smk"
include: "workflow/rules/figures.smk"
# The lattices beyond the square one: its data file joins the claims table's inputs (checks.smk).
include: "workflow/rules/lattices.smk"
include: "workflow/rules/checks.smk"
# Every rule has a one-line `message:` (the console shows it instead of the rule's file lists).
# Rule `all` writes no tracked file that a rebuild would change (timings go to the git-ignored
# results/benchmarks/); `snakemake --cores 2 cost_table` writes the committed cost table on purpose.
include: "workflow/rules/bench.smk"
# The accuracy-cost atlas: its own target `accuracy_cost`, not part of `all`.
include: "workflow/rules/atlas.smk"
# The particle experiments at several resolutions: its own target `convergence`, not part of `all`.
include: "workflow/rules/convergence.smk"


rule all:
    default_target: True
    message:
        "all figures, the claims table and the reference check are up to date"
    input:
        FIGURE_FILES,
        LATTICE_TABLES,
        LATTICE_FIGURES,
        results_path("claims.md"),
        results_path("claims.json"),
        results_path("claims.html"),
        results_path("reference/check.json"),
        results_path("benchmarks/all.tsv"),
