"""The `spmrepro` command line: a thin click layer over the package.

The commands a user types sit at the top level; the steps the Snakemake rules run sit under
`spmrepro pipeline`. Bad input of any kind ends in one line on stderr naming the parameter and value,
and exit code 2.
"""
from __future__ import annotations

import importlib
import sys

import click

from .errors import InputError

CONTEXT_SETTINGS = {"help_option_names": ["-h", "--help"]}


class SpmreproGroup(click.Group):
    """A click group whose errors are one line on stderr, never a traceback."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        try:
            return super().main(args=args, prog_name=prog_name or "spmrepro", complete_var=complete_var,
                                standalone_mode=False, **extra)
        except InputError as err:
            click.echo(f"spmrepro: error: {err}", err=True)
            sys.exit(2)
        except click.exceptions.NoArgsIsHelpError as err:
            click.echo(err.ctx.get_help())
            sys.exit(0)
        except click.exceptions.Exit as err:
            sys.exit(err.exit_code)
        except click.ClickException as err:
            click.echo(f"spmrepro: error: {err.format_message()}", err=True)
            sys.exit(err.exit_code)
        except click.Abort:
            click.echo("spmrepro: aborted", err=True)
            sys.exit(1)
        except FileNotFoundError as err:
            click.echo(f"spmrepro: error: file not found: {err.filename}", err=True)
            sys.exit(2)


class LazyGroup(SpmreproGroup):
    """A group whose subcommands' modules are imported only when that subcommand runs: its help lists
    the short helps of its table without importing any of them (no numba, matplotlib or scipy), so
    `spmrepro -h` is instant. `sections` is a list of (heading, {name: (loader, short help)})."""

    def __init__(self, *args, sections=(), **kwargs):
        super().__init__(*args, **kwargs)
        self.sections = list(sections)

    def _table(self):
        return {name: entry for _, table in self.sections for name, entry in table.items()}

    def list_commands(self, ctx):
        return list(self._table())

    def get_command(self, ctx, name):
        entry = self._table().get(name)
        return entry[0]() if entry else None

    def format_commands(self, ctx, formatter):
        width = max(map(len, self._table()))   # one column for every section
        for heading, table in self.sections:
            with formatter.section(heading):
                formatter.write_dl([(name.ljust(width), short_help) for name, (_, short_help) in table.items()])


def _command(module: str, name: str):
    """A loader for the click command `name` of `module` (relative to this package)."""
    return lambda: getattr(importlib.import_module(module, __package__), name)


# name -> (loader, the one-line help the group's listing shows)
PIPELINE_COMMANDS = {
    "scan": (_command(".linear.scans", "scan_command"), "Run one linear job of the config; write its data file."),
    "plot": (_command(".figures.cli", "plot_command"), "Draw one paper figure from its data files."),
    "claims": (_command(".checks.cli", "claims_command"), "Build the paper-claims table from the data files."),
    "analyse": (_command(".experiments.cli", "analyse_command"), "Reduce an experiment's snapshots to figure data."),
    "atlas": (_command(".atlas.cli", "atlas"), "The accuracy-cost atlas: errors, costs, table, figure."),
    "lattices": (_command(".linear.findings_cli", "lattices"),
                 "Beyond the square lattice: xi thresholds, instabilities, optimal xi, maps."),
    "convergence": (_command(".checks.convergence", "convergence_group"),
                    "The particle experiments' claims measures against resolution."),
}


@click.group("pipeline", cls=LazyGroup, sections=[("Steps", PIPELINE_COMMANDS)],
             short_help="The pipeline's own steps, the commands the Snakemake rules call.")
def pipeline():
    """The pipeline's own steps: the commands the Snakemake rules (workflow/rules/*.smk) call.

    Each reads data files, or a config section as JSON (--spec, what the rules pass), and writes the files
    named by -o. To rebuild a figure and what it needs, run `spmrepro figure N` (or snakemake) rather than
    these by hand."""


COMMANDS = {
    "linear": (_command(".linear.cli", "linear"), "The dispersion relation at one or many wavevectors."),
    "simulate": (_command(".sim.cli", "simulate"), "Run a particle scene (snapshots, checkpoints, resume)."),
    "settle": (_command(".sim.cli", "settle_command"), "Make the settled random particles a scene needs."),
    "draw": (_command(".experiments.draw", "draw_command"), "Draw a snapshot to a PNG: particles or the SPH map."),
    "figure": (_command(".figures.cli", "figure_command"), "Rebuild one paper figure and what it needs (snakemake)."),
    "check": (_command(".checks.cli", "check_command"), "Recompute the stored reference numbers; list each miss."),
    "reference": (_command(".checks.cli", "reference_group"), "Rewrite the stored reference numbers."),
}
GROUPS = {"pipeline": (lambda: pipeline, pipeline.short_help)}


@click.group("spmrepro", cls=LazyGroup, context_settings=CONTEXT_SETTINGS,
             sections=[("Commands", COMMANDS), ("Pipeline steps", GROUPS)])
@click.version_option(package_name="spmrepro")
def cli():
    """Reproduce Iwasaki's SPMHD dispersion analysis and particle experiments.

    Run `spmrepro COMMAND -h` for a command's options."""


def main():
    cli.main()


if __name__ == "__main__":
    main()
