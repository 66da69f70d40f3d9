"""One Markdown file written by spmrepro (results/claims.md, results/accuracy_cost.md) as a standalone HTML page
for the Snakemake report. Run by rules claims_table and accuracy_cost_table via `script:`.

It reads the Markdown those commands write, no more: `#`/`##` headings, paragraphs, `- ` lists, pipe tables
(cells separated by " | ", so a bare |k| inside a cell stays in its cell; "\\|" is a literal bar), **bold**
and `code`; an HTML comment line is left out. The page is the same bytes for the same Markdown."""
import html
import os
import re

STYLE = """body { font-family: sans-serif; font-size: 14px; margin: 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.5em; vertical-align: top; text-align: left; }
th { background: #eee; position: sticky; top: 0; }
tr:nth-child(even) td { background: #f7f7f7; }
td strong { color: #a00; }
code { font-size: 90%; background: #f0f0f0; padding: 0 0.2em; }"""


def inline(text: str) -> str:
    text = html.escape(text.replace("\\|", "|"), quote=False)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", text)


def cells(line: str) -> list[str]:
    return [inline(cell.strip()) for cell in line.strip().removeprefix("|").removesuffix("|").split(" | ")]


def table(lines: list[str]) -> str:
    head, _, *body = lines
    rows = ["<tr>" + "".join(f"<th>{c}</th>" for c in cells(head)) + "</tr>"]
    rows += ["<tr>" + "".join(f"<td>{c}</td>" for c in cells(line)) + "</tr>" for line in body]
    return "<table>\n<thead>" + rows[0] + "</thead>\n<tbody>\n" + "\n".join(rows[1:]) + "\n</tbody>\n</table>"


def block(lines: list[str]) -> str:
    first = lines[0]
    if first.startswith("|"):
        return table(lines)
    if first.startswith("- "):
        return "<ul>\n" + "\n".join(f"<li>{inline(line[2:])}</li>" for line in lines) + "\n</ul>"
    level = len(first) - len(first.lstrip("#"))
    if 0 < level <= 6 and first[level:level + 1] == " ":
        return f"<h{level}>{inline(first[level + 1:])}</h{level}>"
    return f"<p>{inline(' '.join(lines))}</p>"


def page(markdown: str, title: str) -> str:
    """The HTML page; `title` is its <title>, and its heading where the Markdown has no `# ` heading."""
    blocks, current = [], []
    for line in markdown.splitlines() + [""]:
        if line.strip().startswith("<!--"):
            continue
        if line.strip():
            current.append(line)
        elif current:
            blocks.append(block(current))
            current = []
    if not any(line.startswith("# ") for line in markdown.splitlines()):
        blocks.insert(0, f"<h1>{html.escape(title)}</h1>")
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>{html.escape(title)}</title>\n'
            f"<style>\n{STYLE}\n</style>\n</head>\n<body>\n" + "\n".join(blocks) + "\n</body>\n</html>\n")


def write(markdown_path, html_path, title):
    with open(markdown_path, encoding="utf-8") as handle:
        text = page(handle.read(), title)
    tmp = f"{html_path}.tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        handle.write(text)
    os.replace(tmp, html_path)


write(snakemake.input.markdown, snakemake.output[0], snakemake.params.title)  # noqa: F821 (set by snakemake)
