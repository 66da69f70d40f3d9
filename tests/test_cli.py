"""The top-level command line: `spmrepro -h` is instant and whole (subcommands are imported only when
they run), the user's commands sit at the top and the pipeline's steps under `spmrepro pipeline`, `-h`
works on every command, bare `spmrepro` prints its help, `figure` refuses outside a checkout,
`--threads` out of range is refused before anything compiles, and a non-editable install works (the
config schema is package data)."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import click
import pytest
import yaml
from click.testing import CliRunner

from spmrepro.cli import COMMANDS, GROUPS, PIPELINE_COMMANDS, cli

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numba", "matplotlib", "scipy")
SPMREPRO = [sys.executable, "-m", "spmrepro.cli"]


def run(*args, **kwargs):
    return subprocess.run([*SPMREPRO, *map(str, args)], capture_output=True, text=True, **kwargs)


@pytest.mark.parametrize("flag", ["-h", "--help"])
def test_help_imports_no_numerics(flag):
    probe = (f"import sys, runpy; sys.argv = ['spmrepro', {flag!r}]\n"
             "try:\n    runpy.run_module('spmrepro.cli', run_name='__main__')\n"
             "except SystemExit:\n    pass\n"
             f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r}), file=sys.stderr)")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.strip() == "[]"
    assert "Commands:" in proc.stdout


def test_help_lists_the_users_commands_then_the_pipeline_group():
    proc = run("-h")
    assert proc.returncode == 0, proc.stderr
    commands, pipeline = proc.stdout.split("Commands:")[1].split("Pipeline steps:")
    listing = " ".join(commands.split())
    for name, (_, short_help) in COMMANDS.items():
        assert f"{name} {short_help}" in listing
    assert " ".join(pipeline.split()) == f"pipeline {GROUPS['pipeline'][1]}"
    assert "..." not in listing
    for step in PIPELINE_COMMANDS:
        assert f"\n  {step} " not in commands


def test_bare_spmrepro_prints_the_help_and_exits_0():
    proc = run()
    assert proc.returncode == 0 and proc.stderr == ""
    assert proc.stdout == run("--help").stdout and proc.stdout.startswith("Usage: spmrepro [OPTIONS] COMMAND")


def test_a_bare_group_prints_its_help():
    for group in ("pipeline", "linear", "reference"):
        result = CliRunner().invoke(cli, [group])
        assert result.exit_code == 0 and result.stdout.startswith(f"Usage: spmrepro {group} [OPTIONS] COMMAND")


def test_version():
    from importlib.metadata import version

    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"spmrepro, version {version('spmrepro')}"


def test_the_pipeline_group_lists_its_steps_as_what_the_rules_call():
    proc = run("pipeline", "-h")
    assert proc.returncode == 0, proc.stderr
    text = " ".join(proc.stdout.split())
    assert "the commands the Snakemake rules (workflow/rules/*.smk) call" in text
    steps = " ".join(proc.stdout.split("Steps:")[1].split())
    for name, (_, short_help) in PIPELINE_COMMANDS.items():
        assert f"{name} {short_help}" in steps
    assert [cli.get_command(click.Context(cli), name) for name in PIPELINE_COMMANDS] == [None] * len(PIPELINE_COMMANDS)


def _command_paths(group, ctx, prefix=()):
    """Every command path below `group` (as a tuple of names), groups included."""
    for name in group.list_commands(ctx):
        command = group.get_command(ctx, name)
        yield (*prefix, name)
        if isinstance(command, click.Group):
            yield from _command_paths(command, click.Context(command, parent=ctx, info_name=name), (*prefix, name))


COMMAND_PATHS = list(_command_paths(cli, click.Context(cli, info_name="spmrepro")))


def test_the_tree_holds_every_command():
    assert {("pipeline", "atlas", "linear"), ("linear", "points"), ("reference", "update-experiments"),
            ("pipeline", "scan"), ("simulate",), ("figure",)} <= set(COMMAND_PATHS)


@pytest.mark.parametrize("path", COMMAND_PATHS, ids=" ".join)
@pytest.mark.parametrize("flag", ["-h", "--help"])
def test_every_command_takes_h_and_help(path, flag):
    result = CliRunner().invoke(cli, [*path, flag])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith(f"Usage: spmrepro {' '.join(path)} ")
    assert "-h, --help" in result.stdout


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_listed_command_loads(name):
    command = cli.get_command(click.Context(cli), name)
    assert isinstance(command, click.Command) and command.name == name


def test_unknown_command_is_one_line():
    proc = run("nonsense")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "nonsense" in proc.stderr


@pytest.mark.parametrize("old", [["plot", "5"], ["claims"], ["analyse"], ["atlas"], ["linear", "scan", "lines"]])
def test_pipeline_steps_are_not_top_level_commands(old):
    result = CliRunner().invoke(cli, old)
    assert result.exit_code == 2 and "No such command" in result.stderr


def test_figure_refuses_outside_a_checkout(tmp_path):
    """Outside a checkout `spmrepro figure` neither runs snakemake here nor in the checkout the package
    came from: one line, exit 2, nothing written."""
    proc = run("figure", "5", cwd=tmp_path)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == (f"spmrepro: error: figure: not inside a spmrepro checkout (no Snakefile in {tmp_path} "
                           "or its parents); cd into the checkout first\n")
    assert list(tmp_path.iterdir()) == []


def test_figure_runs_snakemake_in_the_checkout_above_the_working_directory(tmp_path):
    """The nearest Snakefile upwards is the checkout: snakemake runs there, on target figNN."""
    (tmp_path / "Snakefile").write_text('rule fig05:\n    output: "fig05.done"\n    shell: "touch {output}"\n')
    below = tmp_path / "a" / "b"
    below.mkdir(parents=True)
    proc = run("figure", "fig05", "--cores", "1", "--quiet", cwd=below)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "fig05.done").is_file() and not (below / "fig05.done").exists()


THREADS_PROBE = """
import sys
from numba.core.dispatcher import Dispatcher
from spmrepro.cli import cli

try:
    cli.main(sys.argv[1:])
except SystemExit as stop:
    code = stop.code
jitted = [f for m in list(sys.modules.values()) if getattr(m, "__name__", "").startswith("spmrepro")
          for f in vars(m).values() if isinstance(f, Dispatcher)]
print(code, len(jitted), sum(bool(f.signatures) for f in jitted))
"""


@pytest.mark.parametrize("command", ["simulate", "settle"])
@pytest.mark.parametrize("threads", ["999", "3", "0", "-1"])
def test_threads_out_of_range_is_refused_before_anything_compiles(tmp_path, command, threads):
    """With numba allowed 2 threads, --threads outside 1..2 is one line and exit 2; no jitted function of
    the package has been compiled (or loaded from the cache) and nothing is written."""
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({"name": "box", "particles": {"lattice": [8, 8]}, "run": {"t_end": 0.1}}))
    proc = subprocess.run([sys.executable, "-c", THREADS_PROBE, command, str(scene), "-o", str(tmp_path / "out"),
                           "--threads", threads], capture_output=True, text=True,
                          env={**os.environ, "NUMBA_NUM_THREADS": "2"})
    code, jitted, compiled = proc.stdout.split()
    assert (code, compiled) == ("2", "0") and int(jitted) > 10
    assert proc.stderr == (f"spmrepro: error: --threads: {threads} is not in 1..2, the threads numba can use here "
                           "(NUMBA_NUM_THREADS=2)\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]


@pytest.mark.slow
def test_non_editable_install_finds_its_schema(tmp_path):
    """`pip install .` (not editable): the schema is package data, so validation works from site-packages."""
    source = tmp_path / "source"
    source.mkdir()
    shutil.copy(ROOT / "pyproject.toml", source)
    shutil.copytree(ROOT / "spmrepro", source / "spmrepro",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    target = tmp_path / "site"
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(source)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    env = {**os.environ, "PYTHONPATH": str(target)}
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()

    def run_there(*args):
        return run(*args, cwd=elsewhere, env=env)

    where = subprocess.run([sys.executable, "-c", "import spmrepro; print(spmrepro.__file__)"], cwd=elsewhere, env=env,
                           capture_output=True, text=True)
    assert Path(where.stdout.strip()).is_relative_to(target)
    assert run_there("--help").returncode == 0
    lines = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["linear"]["lines"]
    bad = run_there("pipeline", "scan", "lines", "--spec", json.dumps({**lines, "kernel": "sinc"}), "--output", "lines.npz")
    assert bad.returncode == 2
    assert bad.stderr.strip().startswith("spmrepro: error: linear.lines.kernel: 'sinc' is not one of")
    assert not (elsewhere / "lines.npz").exists()
    assert run_there("figure", "5").stderr.startswith("spmrepro: error: figure: not inside a spmrepro checkout")
