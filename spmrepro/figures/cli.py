"""CLI for figures: `spmrepro figure N` asks snakemake to rebuild figure N and only what it needs;
`spmrepro pipeline plot` draws one figure from its data files (what the pipeline's figure rule runs)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import click

from ..errors import InputError
from . import FIGURES, figure_module


def _figure_number(value: str) -> int:
    text = str(value).lower().removeprefix("fig")
    if not text.isdigit() or int(text) not in FIGURES:
        raise InputError(f"figure: no figure {value!r} (choose from {', '.join(map(str, FIGURES))})")
    return int(text)


@click.command("plot")
@click.argument("number")
@click.argument("data", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Figure file to write (.pdf, .png or .svg); repeat for several formats.")
def plot_command(number, data, outputs):
    """Draw paper figure NUMBER (e.g. 5 or fig05) from its DATA files (results/data/*.npz) into each
    --output; the format follows each file's suffix."""
    from ..linear.scans import load_scan
    from . import style

    module = figure_module(_figure_number(number))
    fig = module.plot([load_scan(path) for path in data])
    style.save(fig, outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)


def repository_root() -> Path:
    """The spmrepro checkout the working directory is in: the nearest of it and its parents that holds a
    Snakefile. Never the checkout the package was installed from: a rebuild happens where the user is."""
    for folder in (Path.cwd(), *Path.cwd().parents):
        if (folder / "Snakefile").is_file():
            return folder
    raise InputError(f"figure: not inside a spmrepro checkout (no Snakefile in {Path.cwd()} or its parents); "
                     "cd into the checkout first")


@click.command("figure", context_settings={"ignore_unknown_options": True})
@click.argument("number")
@click.option("--cores", default=2, show_default=True, type=click.IntRange(min=1), metavar="C",
              help="Cores snakemake may use.")
@click.argument("snakemake_args", nargs=-1, type=click.UNPROCESSED)
def figure_command(number, cores, snakemake_args):
    """Rebuild paper figure NUMBER (e.g. 5 or fig05) and only what it needs, with snakemake, in the
    spmrepro checkout the working directory is in.

    Extra arguments go to snakemake, e.g. `spmrepro figure 5 --configfile config/quick.yaml`.
    """
    target = f"fig{_figure_number(number):02d}"
    command = [sys.executable, "-m", "snakemake", "--cores", str(cores), target, *snakemake_args]
    sys.exit(subprocess.call(command, cwd=repository_root()))
