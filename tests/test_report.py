"""`snakemake --report report.html all accuracy_cost` from the committed results, in a copy of the checkout that
has no snakemake metadata (a fresh clone's view: the report warns that the files carry no provenance record and
is made all the same, running no job). The report's HTML embeds every result as a JSON object whose files are
base64 data URIs and whose captions are HTML: decoded here, each figure is the committed PNG with a caption
quoting the numbers of results/claims.json and results/accuracy_cost.md, and both tables are the committed pages."""
import base64
import html
import json
import re
import runpy
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from test_pipeline import FIGURES, ROOT, copy_workflow, env_for

CLAIMS = json.loads((ROOT / "results" / "claims.json").read_text())["claims"]
# one number per figure that its caption quotes: (claim id, key of its values, format)
HEADLINE = {
    "fig01": ("fast-h1-within-1pc", "err_W_G", "%.2f"),
    "fig02": ("slow-h1-b01-cubic-low", "ratio", "%.3f"),
    "fig03": ("slow-xi-half-correct", "cubic0", "%.2f"),
    "fig04": ("fig4-xi-difference", "inner", "%.3f"),
    "fig05": ("fig5a-peak-value", "peak", "%.2f"),
    "fig06": ("fig6b-exchange-later", "k_0p5_0", "%.3f"),
    "fig07": ("fig7-ca-half", "v_max_0p01", "%.2f"),
    "fig08": ("pulse-xi-half-keeps-shape", "W_tG_x", "%.3f"),
    "fig09": ("collide-b0.01-xi1-upstream", "speed", "%.2f"),
    "fig10": ("hydro-b0.01-xi1-broadened", "centre", "%+.1f"),
    "fig11": ("blast-xi-similar", "diff", "%.1f"),
    "fig12": ("fig12-morris-like-fig5a", "mv", "%.2f"),
}
PAGES = {"claims": "Paper claims", "accuracy_cost": "Accuracy against cost"}  # the rules' `title` params


def make_report(workdir, *targets):
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--report", "report.html", *targets], cwd=workdir,
                          env=env_for(workdir), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return (workdir / "report.html").read_text(encoding="utf-8"), proc.stderr


def embedded(page: str, name: str):
    """The JSON the report's <script id=NAME> block assigns to its variable."""
    match = re.search(rf'<script id="{name}">\s*var \w+ = (.*?);\s*</script>', page, re.S)
    assert match, f"no <script id={name!r}> in the report"
    return json.loads(match.group(1))


def data(result) -> bytes:
    head, _, encoded = result["data_uri"].partition(";base64,")
    assert head.startswith(f"data:{result['mime_type']};")
    return base64.b64decode(encoded)


def text(caption_html: str) -> str:
    return html.unescape(re.sub(r"<[^>]+>", "", caption_html))


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    workdir = copy_workflow(tmp_path_factory.mktemp("report"))
    page, log = make_report(workdir, "all", "accuracy_cost")
    return SimpleNamespace(workdir=workdir, log=log, results=embedded(page, "results"),
                           categories=embedded(page, "categories"), description=embedded(page, "workflow-desc"))


def test_report_of_a_fresh_clone_runs_nothing(report):
    assert "Missing metadata" in report.log and "Report created." in report.log
    assert not (report.workdir / "results" / "data").exists()


def test_every_figure_with_its_caption(report):
    figures = report.categories["Figures"]["Other"]
    assert sorted(figures) == sorted([f"results/figures/{fig}.png" for fig in FIGURES]
                                     + ["results/figures/accuracy_cost.png", "results/figures/lattices.png"])
    for fig in FIGURES:
        result = report.results[f"results/figures/{fig}.png"]
        assert data(result) == (ROOT / "results" / "figures" / f"{fig}.png").read_bytes()
        caption = text(result["caption"])
        assert caption.startswith(f"Paper Fig {int(fig[3:])}:"), caption[:80]
        assert "Headline:" in caption and "not in claims.json" not in caption
        cid, key, fmt = HEADLINE[fig]
        values = next(c for c in CLAIMS if c["id"] == cid)["values"]
        assert fmt % values[key] in caption, (fig, fmt % values[key])
        about = [c for c in CLAIMS if int(fig[3:]) in {int(n) for n in re.findall(r"Fig (\d+)", c["section"])}]
        assert about, fig
        for claim in about:
            assert f"{claim['verdict']} {claim['id']} " in caption
            assert claim["ours"] in caption


def test_lattices_figure_with_its_caption(report):
    result = report.results["results/figures/lattices.png"]
    assert data(result) == (ROOT / "results" / "figures" / "lattices.png").read_bytes()
    caption = text(result["caption"])
    assert caption.startswith("Beyond the paper's square lattice") and "results/lattices.md" in caption


def test_accuracy_cost_figure_with_its_caption(report):
    result = report.results["results/figures/accuracy_cost.png"]
    assert data(result) == (ROOT / "results" / "figures" / "accuracy_cost.png").read_bytes()
    caption = text(result["caption"])
    assert caption.startswith("What accuracy costs")
    sentences = [line for line in (ROOT / "results" / "accuracy_cost.md").read_text().splitlines()
                 if line.startswith("At beta = ")]
    assert sentences and all(sentence in caption for sentence in sentences)


def test_claims_table(report):
    assert sorted(report.categories["Tables"]["Other"]) == ["results/accuracy_cost.html", "results/claims.html"]
    result = report.results["results/claims.html"]
    assert result["mime_type"] == "text/html"
    page = data(result).decode()
    assert page.encode() == (ROOT / "results" / "claims.html").read_bytes()
    rows = re.findall(r"<tr>(.*?)</tr>", page, re.S)
    assert len(rows) == len(CLAIMS) + 2                      # a header row in each of the two tables
    for claim in CLAIMS:
        assert f"<td>{html.escape(claim['id'], quote=False)}</td>" in page
        assert html.escape(claim["ours"].removeprefix("corrected: "), quote=False) in page
    summary = json.loads((ROOT / "results" / "claims.json").read_text())["summary"]
    assert (f"{summary['agrees']} agree, {summary['disagrees']} disagree, {summary['not stated']} not stated"
            in text(result["caption"]))


def test_accuracy_cost_table(report):
    result = report.results["results/accuracy_cost.html"]
    assert result["mime_type"] == "text/html"
    page = data(result).decode()
    assert page.encode() == (ROOT / "results" / "accuracy_cost.html").read_bytes()
    markdown_rows = [line for line in (ROOT / "results" / "accuracy_cost.md").read_text().splitlines()
                     if line.startswith("| ") and not line.startswith("|---")]
    assert len(re.findall(r"<tr>", page)) == len(markdown_rows)
    for line in markdown_rows:
        first = html.escape(line.split(" | ")[0].removeprefix("| "), quote=False)
        assert re.search(rf"<t[hd]>{re.escape(first)}</t[hd]>", page), first
    assert "cheapest configuration" in text(result["caption"])


def test_workflow_description(report):
    description = text(report.description)
    for words in ("reproduction of K. Iwasaki", "How to read it", "snakemake --report report.html all accuracy_cost",
                  "spmrepro figure N", "config/quick.yaml"):
        assert words in description
    assert "made without the target accuracy_cost" not in description


def test_report_without_the_atlas_says_how_to_include_it(report):
    page, _ = make_report(report.workdir)
    assert "results/figures/accuracy_cost.png" not in embedded(page, "results")
    assert "made without the target accuracy_cost" in text(embedded(page, "workflow-desc"))


@pytest.mark.parametrize("name", PAGES)
def test_committed_pages_are_the_committed_markdown(tmp_path, name):
    out = tmp_path / f"{name}.html"
    io = SimpleNamespace(input=SimpleNamespace(markdown=str(ROOT / "results" / f"{name}.md")), output=[str(out)],
                         params=SimpleNamespace(title=PAGES[name]))
    runpy.run_path(str(ROOT / "workflow" / "scripts" / "markdown_page.py"), init_globals={"snakemake": io})
    assert out.read_bytes() == (ROOT / "results" / f"{name}.html").read_bytes()
