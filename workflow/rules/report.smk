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
import re


class FigureClaims(dict):
    """Every claim of a claims file by id; in `about` the ids of those whose paper section names the figure
    (e.g. "4.2 / Fig 5a" for fig05), in `verdicts` how many of those agree and disagree. The report lists it
    among the job's parameters by its source only."""

    def __init__(self, path, fig):
        claims = {}
        if Path(path).is_file():
            with open(path) as handle:
                claims = {claim["id"]: claim for claim in json.load(handle)["claims"]}
        super().__init__(claims)
        number = int(fig.removeprefix("fig"))
        self.source = path
        self.about = [cid for cid, claim in claims.items()
                      if number in {int(n) for n in re.findall(r"Fig (\d+)", claim["section"])}]
        self.verdicts = {verdict: sum(claims[cid]["verdict"] == verdict for cid in self.about)
                         for verdict in ("agrees", "disagrees")}

    def __str__(self):
        return f"{self.source} ({len(self.about)} claims about this figure)"


def figure_claims(wildcards, input):
    """The claims table's claims, for the caption of figure `wildcards.fig` ({} before claims.json exists)."""
    return FigureClaims(results_path("claims.json"), wildcards.fig)


def claims_summary(wildcards, input):
    """The verdict counts of the claims table, for its caption ({} while claims.json is still to be made)."""
    if not Path(input.json).is_file():
        return {}
    with open(input.json) as handle:
        return json.load(handle)["summary"]


def atlas_pulse_sentences(wildcards, input):
    """The accuracy-cost section's sentences on the cheapest accurate pulse runs, from the table, for a caption
    ([] while the table is still to be made)."""
    from spmrepro.atlas.report import pulse_lines
    from spmrepro.atlas.table import read_table

    if not Path(input.table).is_file():
        return []
    return [line for line in pulse_lines(read_table(input.table), ATLAS["report"]["threshold"])
            if line.startswith("At beta = ")]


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
    conda:
        ENV
    script:
        "../scripts/markdown_page.py"
