"""`spmrepro pipeline analyse EXPERIMENT SNAPSHOT...`: reduce the runs of one experiment to its figure-data file."""
from __future__ import annotations

import click

from . import EXPERIMENTS, experiment_module


@click.command("analyse", short_help="Reduce an experiment's snapshots to figure data.",
               epilog=f"EXPERIMENT is one of {', '.join(EXPERIMENTS)}.")
@click.argument("experiment", metavar="EXPERIMENT")
@click.argument("snapshots", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--output", "-o", required=True, type=click.Path(dir_okay=False), help="The .npz figure-data file to write.")
def analyse_command(experiment, snapshots, output):
    """Measure EXPERIMENT's runs (their snapshot.npz files) against the exact solution; write figure data."""
    from ..linear.scans import save_scan
    from .snapshot import load_snapshot, measures_array

    module = experiment_module(experiment)
    spec, arrays, measures = module.reduce([load_snapshot(p) for p in snapshots])
    save_scan(output, experiment, spec, {**arrays, "measures": measures_array(measures)})
    click.echo(f"wrote {output}", err=True)
