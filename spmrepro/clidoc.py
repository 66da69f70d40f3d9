"""The command-line reference page, generated from the click commands themselves.

`python -m spmrepro.clidoc > docs/reference/cli.md` writes docs/reference/cli.md; tests/test_clidoc.py
fails when the committed page differs from what the commands say, so the page cannot go stale.
"""
from __future__ import annotations

import click

WIDTH = 100
HEADER = """# Command-line reference

Generated from the commands' own help by `python -m spmrepro.clidoc > docs/reference/cli.md`. The top-level
help lists the commands a user types, then the `pipeline` group: the steps the Snakemake rules call.

Conventions that hold for every command:

- `-h` and `--help` print the command's help; `spmrepro` alone prints the top-level help and exits 0;
  `spmrepro --version` prints the version.
- Every file a command writes is named with `-o/--output` (repeatable where one command writes several
  formats).
- `--json` is always a flag: print machine-readable JSON on stdout instead of the human-readable line.
- Progress and messages go to stderr; stdout holds only the result.
- Bad input ends the command with one line on stderr, `spmrepro: error: ...`, naming the option, key or
  value, and exit code 2, before anything is computed or written. The exit codes are in
  [exit-codes.md](exit-codes.md).
- `--threads N` (where a command has it) must lie between 1 and the number of cores numba can use;
  anything else is refused in one line before any compilation.
"""

def _walk(command: click.Command, ctx: click.Context):
    """Yield (context, command) for `command` and every subcommand below it, depth first, in listing order."""
    yield ctx, command
    if isinstance(command, click.Group):
        for name in command.list_commands(ctx):
            sub = command.get_command(ctx, name)
            yield from _walk(sub, sub.make_context(name, [], parent=ctx, resilient_parsing=True))


def _help(ctx: click.Context, command: click.Command) -> str:
    formatter = click.HelpFormatter(width=WIDTH, max_width=WIDTH)
    command.format_help(ctx, formatter)
    return formatter.getvalue().rstrip()


def cli_reference() -> str:
    """The whole page: one section per command, holding its `-h` text."""
    from .cli import cli

    root = cli.make_context("spmrepro", [], resilient_parsing=True, terminal_width=WIDTH, max_content_width=WIDTH)
    parts = [HEADER]
    for ctx, command in _walk(cli, root):
        parts.append(f"## `{ctx.command_path}`\n\n```text\n{_help(ctx, command)}\n```\n")
    return "\n".join(parts)


if __name__ == "__main__":
    print(cli_reference(), end="")
