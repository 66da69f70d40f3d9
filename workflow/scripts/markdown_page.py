"""One Markdown file written by spmrepro (results/claims.md, results/accuracy_cost.md) as a standalone HTML page
for the Snakemake report. Run by rules claims_table and accuracy_cost_table via `script:`.

Python-Markdown with its tables extension renders it (a bar inside a table cell is written "\\|"); the page
is the same bytes for the same Markdown and the same version of Python-Markdown."""
import html
import os

import markdown

STYLE = """body { font-family: sans-serif; font-size: 14px; margin: 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.5em; vertical-align: top; text-align: left; }
th { background: #eee; position: sticky; top: 0; }
tr:nth-child(even) td { background: #f7f7f7; }
td strong { color: #a00; }
code { font-size: 90%; background: #f0f0f0; padding: 0 0.2em; }"""


def page(text: str, title: str) -> str:
    """The HTML page; `title` is its <title>, and its heading where the Markdown has no `# ` heading."""
    body = markdown.markdown(text, extensions=["tables"], output_format="html")
    if not any(line.startswith("# ") for line in text.splitlines()):
        body = f"<h1>{html.escape(title)}</h1>\n" + body
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>{html.escape(title)}</title>\n'
            f"<style>\n{STYLE}\n</style>\n</head>\n<body>\n{body}\n</body>\n</html>\n")


def write(markdown_path, html_path, title):
    with open(markdown_path, encoding="utf-8") as handle:
        text = page(handle.read(), title)
    tmp = f"{html_path}.tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        handle.write(text)
    os.replace(tmp, html_path)


write(snakemake.input.markdown, snakemake.output[0], snakemake.params.title)  # noqa: F821 (set by snakemake)
