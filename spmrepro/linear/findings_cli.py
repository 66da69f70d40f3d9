"""`spmrepro pipeline lattices ...`: the linear analysis beyond the square lattice, one subcommand per step of
workflow/rules/lattices.smk (`scan` the findings and maps -> .npz, `table` -> .md/.csv/.json, `plot` -> figure)."""
from __future__ import annotations

import click

from ..errors import InputError


def _spec(text) -> dict:
    from ..config import section_spec
    from .bravais import LATTICES

    spec = section_spec(text, "lattices")
    for name, fields in spec["lattices"].items():
        for field in fields:
            if len(field) != LATTICES[name].dim or not any(field):
                raise InputError(f"lattices.lattices.{name}: the field {field!r} needs {LATTICES[name].dim} "
                                 "components, not all zero")
    return spec


def _outputs(what):
    return click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
                        help=f"{what} to write, its format by the suffix; repeat for several.")


@click.group("lattices", short_help="Beyond the square lattice: xi thresholds, instabilities, optimal xi, maps.")
def lattices():
    """The linear analysis on the hexagonal, sc, bcc and fcc lattices beside the square one
    (docs/explanation/lattices.md): the steps of workflow/rules/lattices.smk."""


@lattices.command("scan", short_help="Compute the findings and the Fig 5, 6 analogues into a data file.")
@click.option("--spec", required=True, help="The config section `lattices` as JSON.")
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False), help="The .npz data file to write.")
def scan_command(spec, output):
    """xi thresholds over each lattice's zone and at its points, the instabilities no xi cures, the optimal xi,
    and the maps and lines of the figure, for every configuration of the section `lattices`."""
    from .findings import lattice_findings
    from .scans import save_scan

    section = _spec(spec)
    save_scan(output, "lattices", section, lattice_findings(section))
    click.echo(f"wrote {output}", err=True)


@lattices.command("table", short_help="Write the findings table (.md, .csv, .json) from the data file.")
@click.argument("data", type=click.Path(dir_okay=False))
@_outputs("Table file (.md, .csv, .json)")
def table_command(data, outputs):
    """The findings of DATA (`lattices scan`'s output) as a Markdown page, a CSV of the configurations and a
    JSON of every row."""
    from .findings_table import write_tables
    from .scans import load_scan

    write_tables(load_scan(data), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)


@lattices.command("plot", short_help="Draw the Fig 5, 6 analogues per lattice from the data file.")
@click.argument("data", type=click.Path(dir_okay=False))
@_outputs("Figure file (.pdf, .png, .svg)")
def plot_command(data, outputs):
    """The slow mode's c_num/c over the plane k_z = 0 and the phase velocities along B0, per lattice."""
    from ..figures import lattices as figure
    from ..figures import style
    from .scans import load_scan

    style.save(figure.plot([load_scan(data)]), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)
