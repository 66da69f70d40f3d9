"""`spmrepro pipeline atlas ...`: the accuracy-cost atlas, one subcommand per step of
workflow/rules/atlas.smk (`snakemake --cores 2 accuracy_cost` runs them all).

Every subcommand takes the config section `accuracy_cost` as JSON (--spec, what the pipeline passes),
validated against spmrepro/config.schema.yaml.
"""
from __future__ import annotations

import json
from pathlib import Path

import click

from ..errors import InputError
from .treatment import TREATMENTS


def _spec(text) -> dict:
    from ..config import section_spec

    return section_spec(text, "accuracy_cost")


def _write_json(path, data) -> None:
    from ..config import atomic_path

    with atomic_path(Path(path)) as tmp:
        tmp.write_text(json.dumps(data, indent=1) + "\n")


_spec_option = click.option("--spec", required=True, help="The config section accuracy_cost as JSON.")
_output_option = click.option("--output", "-o", required=True, type=click.Path(dir_okay=False), help="File to write.")


@click.group("atlas", short_help="The accuracy-cost atlas: linear errors, engine costs, table, figure.")
def atlas():
    """The accuracy-cost atlas: what each gain in accuracy costs in time. The steps of
    `snakemake --cores 2 accuracy_cost`; the pulse runs in between are `spmrepro simulate`."""


@atlas.command("linear", short_help="Worst linear phase errors of every kernel, h, xi, beta.")
@_spec_option
@_output_option
def linear_command(spec, output):
    """Worst slow/fast phase errors of every (kernel, h, xi, beta) of accuracy_cost.linear -> JSON."""
    from .linear import linear_rows

    _write_json(output, linear_rows(_spec(spec)["linear"]))
    click.echo(f"wrote {output}", err=True)


@atlas.command("probe", short_help="The engine's measured cost of every kernel and h.")
@_spec_option
@click.option("--stress", required=True, type=click.Choice(list(TREATMENTS)),
              help="The engine's stress treatment to time (artificial-switch: artificial with the viscosity switch).")
@_output_option
def probe_command(spec, stress, output):
    """Measured neighbours and seconds per particle-step of every (kernel, h) of accuracy_cost.probe (1 thread)."""
    import numba

    from .probe import probe_rows

    section = _spec(spec)["probe"]
    numba.set_num_threads(1)
    _write_json(output, probe_rows(section, stress))
    click.echo(f"wrote {output}", err=True)


@atlas.command("probe-tolerance", short_help="The engine's measured cost at every density tolerance (variable h).")
@_spec_option
@_output_option
def probe_tolerance_command(spec, output):
    """Measured seconds per particle-step and density evaluations of accuracy_cost.density_tolerance's
    configuration with variable h at each of its tolerances (1 thread)."""
    import numba

    from .probe import tolerance_probe_rows

    atlas_spec = _spec(spec)
    if "density_tolerance" not in atlas_spec:
        raise InputError("--spec: has no density_tolerance section (accuracy_cost.density_tolerance)")
    numba.set_num_threads(1)
    _write_json(output, tolerance_probe_rows(atlas_spec))
    click.echo(f"wrote {output}", err=True)


@atlas.command("table", short_help="Join errors, costs and pulse runs into one table.")
@click.option("--linear", "linear_file", required=True, type=click.Path(dir_okay=False, exists=True),
              help="The linear errors (`atlas linear`'s output).")
@click.option("--probe", "probe_files", multiple=True, type=click.Path(dir_okay=False, exists=True),
              help="A probe's costs (`atlas probe`'s output; repeatable).")
@click.option("--tolerance-probe", "tolerance_probe", type=click.Path(dir_okay=False, exists=True),
              help="The density-tolerance probe's costs (`atlas probe-tolerance`'s output).")
@click.option("--run", "runs", multiple=True, nargs=2, type=click.Path(exists=True),
              help="A pulse run: its directory (summary.json, and snapshot.npz if it finished) and its benchmark file.")
@_output_option
def table_command(linear_file, probe_files, tolerance_probe, runs, output):
    """Join the linear errors, the probes and the pulse runs into accuracy_cost.csv."""
    from .table import linear_table, order_rows, pulse_row, tolerance_probe_table, write_table

    probes = [p for f in probe_files for p in json.loads(Path(f).read_text())]
    rows = linear_table(json.loads(Path(linear_file).read_text()), probes)
    pulses = [pulse_row(run_dir, benchmark) for run_dir, benchmark in runs]
    tolerance = tolerance_probe_table(json.loads(Path(tolerance_probe).read_text())) if tolerance_probe else []
    write_table(output, rows + pulses + order_rows(pulses) + tolerance)
    click.echo(f"wrote {output}", err=True)


@atlas.command("plot", short_help="Draw the accuracy-cost figure from the table.")
@click.argument("table", type=click.Path(dir_okay=False, exists=True))
@_spec_option
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Figure file to write (.png or .pdf); repeat for several formats.")
def plot_command(table, spec, outputs):
    """Draw accuracy_cost.png (and/or .pdf) from the table."""
    from .figure import draw
    from .table import read_table

    draw(read_table(table), outputs, _spec(spec)["report"]["threshold"])
    click.echo(f"wrote {', '.join(outputs)}", err=True)


@atlas.command("report", short_help="Write the accuracy-cost page (results/accuracy_cost.md) from the table.")
@click.argument("table", type=click.Path(dir_okay=False, exists=True))
@_spec_option
@_output_option
def report_command(table, spec, output):
    """The accuracy-cost page (sentences, recommendation table) generated from the table."""
    from ..config import atomic_path
    from .report import section
    from .table import read_table

    report = _spec(spec)["report"]
    text = section(read_table(table), report["comparisons"], report["threshold"])
    with atomic_path(Path(output)) as tmp:
        tmp.write_text(text)
    click.echo(f"wrote {output}", err=True)
