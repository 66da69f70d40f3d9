"""The `spmrepro` command line: a thin click layer over the package, one subcommand group per stage.

Bad input of any kind ends in one line on stderr naming the parameter and value, and exit code 2.
"""
from __future__ import annotations

import importlib
import sys

import click

from .errors import InputError


class SpmreproGroup(click.Group):
    """A click group whose errors are one line on stderr, never a traceback."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        try:
            return super().main(args=args, prog_name=prog_name or "spmrepro", complete_var=complete_var,
                                standalone_mode=False, **extra)
        except InputError as err:
            click.echo(f"spmrepro: error: {err}", err=True)
            sys.exit(2)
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
    """The top-level group: each subcommand's module is imported only when that subcommand runs, and
    `spmrepro --help` lists the short helps of COMMANDS without importing any of them (no numba,
    matplotlib or scipy), so help is instant."""

    def list_commands(self, ctx):
        return list(COMMANDS)

    def get_command(self, ctx, name):
        if name not in COMMANDS:
            return None
        return COMMANDS[name][0]()

    def format_commands(self, ctx, formatter):
        with formatter.section("Commands"):
            formatter.write_dl([(name, short_help) for name, (_, short_help) in COMMANDS.items()])


def _command(module: str, name: str):
    """A loader for the click command `name` of `module` (relative to this package)."""
    return lambda: getattr(importlib.import_module(module, __package__), name)


def _linear_group():
    from .linear.cli import linear
    from .linear.scans import scan_command

    linear.add_command(scan_command)
    return linear


# name -> (loader, the one-line help `spmrepro --help` shows)
COMMANDS = {
    "linear": (_linear_group, "The dispersion solver: point, points, and pipeline scans."),
    "plot": (_command(".figures.cli", "plot_command"), "Draw one paper figure from data files."),
    "figure": (_command(".figures.cli", "figure_command"), "Rebuild one paper figure and what it needs (snakemake)."),
    "claims": (_command(".checks.cli", "claims_command"), "Build the paper-claims table from data files."),
    "check": (_command(".checks.cli", "check_command"), "Recompute the stored reference numbers; list each miss."),
    "reference": (_command(".checks.cli", "reference_group"), "Rewrite the stored reference numbers (reference update)."),
    "simulate": (_command(".sim.cli", "simulate"), "Run a particle scene (snapshots, checkpoints, resume)."),
    "settle": (_command(".sim.cli", "settle_command"), "Make the settled random particles a scene needs."),
    "analyse": (_command(".experiments.cli", "analyse_command"), "Reduce an experiment's snapshots to figure data."),
    "atlas": (_command(".atlas.cli", "atlas"), "The accuracy-cost atlas: linear errors, engine costs, pulse runs."),
}


@click.group(cls=LazyGroup)
@click.version_option(package_name="spmrepro")
def cli():
    """Reproduce Iwasaki's SPMHD dispersion analysis and particle experiments."""


def main():
    cli.main()


if __name__ == "__main__":
    main()
