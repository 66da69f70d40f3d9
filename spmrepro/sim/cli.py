"""`spmrepro simulate SCENE.yaml` and `spmrepro settle SCENE.yaml` (see spmrepro.sim.scene for the keys)."""
from __future__ import annotations

import json
import shlex
import sys
import time
from pathlib import Path

import click

from .engine import GuardError
from .guards import xi_warning
from .run import CHECKPOINT, RunInterrupted, checkpoint_matches, prepare_output, resume_key, run_scene
from .scene import apply_overrides, build_scene, read_scene_yaml, settled_spec

GUARD_EXIT = 3

_set_option = click.option(
    "--set", "overrides", multiple=True, metavar="KEY=VALUE",
    help="Override a scene key, e.g. --set physics.xi=0.5 (value parsed as YAML; repeatable).")
_threads_option = click.option("--threads", type=click.IntRange(min=1), default=None, help="numba threads [all cores].")
_progress_option = click.option("--progress/--no-progress", default=None,
                                help="Progress bar [on when stderr is a terminal; otherwise a log line every ~10 s].")


def _set_threads(threads):
    import numba

    if threads is not None:
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    return numba.get_num_threads()


def _settle_command(scene_file, output, overrides) -> str:
    """The command that writes the settled positions this scene (with these overrides) needs."""
    words = ["spmrepro", "settle", str(scene_file), "--output", str(output or "FILE")]
    for assignment in overrides:
        words += ["--set", assignment]
    return shlex.join(words)


@click.command("simulate")
@click.argument("scene_file", metavar="SCENE.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--output", "-o", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Output directory [results/sim/<scene name>].")
@click.option("--particles", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Settled positions from `spmrepro settle` (scenes with particles.settled).")
@click.option("--resume", is_flag=True,
              help="Continue from OUTPUT/checkpoint.npz. The scene may change only its run section: a longer "
                   "run.t_end continues bit for bit as a run started with that t_end (a run that ended at t_end "
                   "keeps the checkpoint from before its last, shortened, step).")
@click.option("--resume-if-unchanged", is_flag=True,
              help="Continue from OUTPUT/checkpoint.npz if a run of the same scene, initial state and engine "
                   "source wrote it, else start afresh (the pipeline's rerun of a killed job).")
@_threads_option
@_progress_option
@_set_option
def simulate(scene_file, output, particles, resume, resume_if_unchanged, threads, progress, overrides):
    """Run SCENE.yaml to its end; write snapshot.npz, summary.json, status.json and checkpoints.

    Exit 0 when finished; 2 on bad input (one line naming the key or file, nothing written); 3 when a guard
    stops the run (a NaN or non-positive density/h/energy, a collapsed time step, or the tensile instability:
    particles clumping), status.json then says what and where and the last good checkpoint stays; 128 + N when
    signal N ends it (143 SIGTERM, 130 SIGINT, 129 SIGHUP: a checkpoint at the end of the step in progress,
    status.json "interrupted" with the checkpoint to --resume from). A directory a live run holds is refused."""
    cfg = apply_overrides(read_scene_yaml(scene_file), overrides)
    positions = None
    if particles is not None or settled_spec(cfg) is not None:
        from .settle import read_settled

        positions = read_settled(particles, cfg, _settle_command(scene_file, particles, overrides))
    scene = build_scene(cfg, positions)
    warning = xi_warning(scene)
    if warning:
        click.echo(f"spmrepro: warning: {warning}", err=True)
    _set_threads(threads)
    output = output or Path("results") / "sim" / scene.name
    key = resume_key(scene)
    if resume_if_unchanged and not resume:
        resume = checkpoint_matches(output / CHECKPOINT, key)
        if resume:
            click.echo(f"spmrepro: resuming from {output / CHECKPOINT} (same scene, start and engine)", err=True)
    try:
        summary = run_scene(scene, output, resume=resume, progress=progress, key=key)
    except GuardError as err:
        click.echo(f"spmrepro: simulation stopped: {err}", err=True)
        sys.exit(GUARD_EXIT)
    except RunInterrupted as err:
        click.echo(f"spmrepro: simulation interrupted: {output}: {err}", err=True)
        sys.exit(err.exit_code)
    last = summary["last"]
    click.echo(json.dumps({"output": str(output), "end": summary["end"], "steps": summary["steps"], "t": summary["t"],
                           "e_total": last["e_total"], "div_B_max": last["div_B_max"]}))


@click.command("settle")
@click.argument("scene_file", metavar="SCENE.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--output", "-o", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Positions file (.npz); its diagnostics also go to the same name with suffix .json.")
@_threads_option
@_progress_option
@_set_option
def settle_command(scene_file, output, threads, progress, overrides):
    """Relax random particles into the settled distribution a particles.settled scene needs (spec §10)."""
    from .settle import settle, write_settled

    cfg = apply_overrides(read_scene_yaml(scene_file), overrides)
    prepare_output(output.parent)
    n_threads = _set_threads(threads)
    start, cpu = time.perf_counter(), time.process_time()
    try:
        x, diagnostics = settle(cfg, progress=progress)
    except GuardError as err:
        click.echo(f"spmrepro: settling stopped: {err}", err=True)
        sys.exit(GUARD_EXIT)
    summary = write_settled(output, x, diagnostics, time.perf_counter() - start, time.process_time() - cpu, n_threads)
    click.echo(json.dumps({"output": str(output), **{k: summary[k] for k in
                                                      ("particles", "end", "steps", "rms_density_error", "max_speed")}}))
