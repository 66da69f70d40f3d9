"""`spmrepro simulate SCENE.yaml` and `spmrepro settle SCENE.yaml` (see spmrepro.sim.scene for the keys)."""
from __future__ import annotations

import json
import shlex
import sys
import time
from pathlib import Path

import click

from ..errors import InputError
from .engine import GuardError
from .guards import xi_warning
from .run import CHECKPOINT, RunInterrupted, checkpoint_matches, prepare_output, resume_key, run_scene
from .scene import apply_overrides, build_scene, read_scene_yaml, scene_name, settled_spec

GUARD_EXIT = 3

_set_option = click.option(
    "--set", "overrides", multiple=True, metavar="KEY=VALUE",
    help="Override a scene key, e.g. --set physics.xi=0.5 (value parsed as YAML; repeatable).")


def _check_threads(ctx, param, value):
    """--threads N for 1 <= N <= the threads numba can use here (NUMBA_NUM_THREADS, by default the cores),
    refused before anything compiles."""
    if value is None:
        return None
    import numba

    most = numba.config.NUMBA_NUM_THREADS
    if not 1 <= value <= most:
        raise InputError(f"--threads: {value} is not in 1..{most}, the threads numba can use here "
                         f"(NUMBA_NUM_THREADS={most})")
    return value


threads_option = click.option("--threads", type=int, default=None, callback=_check_threads, metavar="N",
                              help="Number of numba threads, 1 to the cores numba can use [all of them].")
_progress_option = click.option("--progress/--no-progress", default=None,
                                help="Progress bar [on when stderr is a terminal; otherwise a log line every ~10 s].")
_json_option = click.option("--json", "as_json", is_flag=True,
                            help="Print the JSON summary on stdout instead of one readable line.")


def _set_threads(threads):
    import numba

    if threads is not None:
        numba.set_num_threads(threads)
    return numba.get_num_threads()


def _settle_command(scene_file, output, overrides) -> str:
    """The command that writes the settled positions this scene (with these overrides) needs."""
    words = ["spmrepro", "settle", str(scene_file), "-o", str(output or "FILE")]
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
@threads_option
@_progress_option
@_set_option
@_json_option
def simulate(scene_file, output, particles, resume, resume_if_unchanged, threads, progress, overrides, as_json):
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
    if as_json:
        click.echo(json.dumps({"output": str(output), "end": summary["end"], "steps": summary["steps"],
                               "t": summary["t"], "e_total": last["e_total"], "div_B_max": last["div_B_max"]}))
    else:
        click.echo(f"{scene.name}: {summary['steps']} steps to t = {summary['t']:.6g} (end: {summary['end']}), "
                   f"E_total = {last['e_total']:.6g}, max h|div B|/|B| = {last['div_B_max']:.3g} -> {output}")


@click.command("settle")
@click.argument("scene_file", metavar="SCENE.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--output", "-o", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Positions file (.npz) [results/sim/<scene name>/settled.npz]; its diagnostics go beside it, "
                   "same name with suffix .json.")
@threads_option
@_progress_option
@_set_option
@_json_option
def settle_command(scene_file, output, threads, progress, overrides, as_json):
    """Relax random particles into the settled distribution a scene with particles.settled needs
    (physics §10); pass the file to `spmrepro simulate --particles`."""
    from .settle import settle, write_settled

    cfg = apply_overrides(read_scene_yaml(scene_file), overrides)
    output = output or Path("results") / "sim" / scene_name(cfg) / "settled.npz"
    prepare_output(output.parent)
    n_threads = _set_threads(threads)
    start, cpu = time.perf_counter(), time.process_time()
    try:
        x, diagnostics = settle(cfg, progress=progress)
    except GuardError as err:
        click.echo(f"spmrepro: settling stopped: {err}", err=True)
        sys.exit(GUARD_EXIT)
    summary = write_settled(output, x, diagnostics, time.perf_counter() - start, time.process_time() - cpu, n_threads)
    if as_json:
        click.echo(json.dumps({"output": str(output), **{k: summary[k] for k in
                                                          ("particles", "end", "steps", "rms_density_error", "max_speed")}}))
    else:
        click.echo(f"{summary['particles']} particles settled in {summary['steps']} steps (end: {summary['end']}), "
                   f"rms(rho/rho0 - 1) = {summary['rms_density_error']:.3g}, max |v| = {summary['max_speed']:.3g} "
                   f"-> {output}")
