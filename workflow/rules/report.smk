# What `snakemake --report report.html all accuracy_cost` shows besides the figures: the claims table and
# the accuracy-cost table as HTML pages (category "Tables"), and the numbers the captions quote.
#
#   claims_table          <results>/claims.html           from claims.md (rule `all`)
#   accuracy_cost_table   <results>/accuracy_cost.html    from accuracy_cost.md (rule `accuracy_cost`)
#
# Both pages are committed next to the Markdown they render, so a report of the committed results runs no
# job. The captions (workflow/report/*.rst) quote the numbers of the results files as they are when the
# report is made: the params that carry them (rules figure, atlas_figure, claims_table) are functions of the
# job's input, which snakemake leaves out of its params rerun trigger, so a new claims.json reruns no figure.
# To rewrite only the two pages from the Markdown as it is (nothing upstream rerun):
#   snakemake --cores 1 --allowed-rules claims_table accuracy_cost_table --forcerun claims_table \
#       accuracy_cost_table -- results/claims.html results/accuracy_cost.html
# The params' functions (FigureClaims, claims_summary, atlas_pulse_sentences) are in common.smk.


rule claims_table:
    input:
        markdown=results_path("claims.md"),
        json=results_path("claims.json"),
    output:
        report(results_path("claims.html"), category="Tables", caption="../report/claims.rst"),
    message:
        "claims table as a report page -> {output}"
    params:
        title="Paper claims",
        summary=claims_summary,
    log:
        results_path("logs/claims_table.log"),
    conda:
        ENV
    script:
        "../scripts/markdown_page.py"


rule accuracy_cost_table:
    input:
        markdown=results_path("accuracy_cost.md"),
    output:
        report(results_path("accuracy_cost.html"), category="Tables", caption="../report/accuracy_cost_table.rst"),
    message:
        "accuracy-cost table as a report page -> {output}"
    params:
        title="Accuracy against cost",
    log:
        results_path("logs/accuracy_cost_table.log"),
    conda:
        ENV
    script:
        "../scripts/markdown_page.py"
