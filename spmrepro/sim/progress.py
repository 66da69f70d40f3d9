"""What a user watching a run sees: a click progress bar on a terminal, a status line every ~10 s in a log.

`Progress(label, show)` is driven by `update(fraction, status)`: `fraction` in [0, 1] of the way to
the end, `status()` the text of a log line (simulated time, step, dt, ETA), called only when a line
is due. `compiling(make)` prints, when numba has no cache of the particle kernels yet, a line saying
so with the cold-cache compile time measured by `bench/engine.py`, and afterwards the time it took.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import click

LOG_INTERVAL = 10.0  # seconds between log lines when stderr is not a terminal
BENCH = Path(__file__).resolve().parents[2] / "bench" / "results" / "engine.json"


def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


def _measured_compile_seconds() -> float | None:
    """The cold-cache compile time bench/engine.py measured (the slowest scene's, first Engine + step)."""
    try:
        measured = json.loads(BENCH.read_text())["compile_seconds_cold_cache"]
    except (OSError, ValueError, KeyError):
        return None
    if isinstance(measured, dict):
        return max(entry["everything"] for entry in measured.values())
    return float(measured)


def compile_notice(physics) -> str | None:
    """A line to print if this run's kernels will be compiled: its generated pair loop (one per effect
    set, spmrepro.sim.pairloop) or the density solve has no numba cache yet in this environment."""
    from . import density, numba_cache
    from .pairloop import module_path

    path = module_path(physics.effects)
    cached = path.exists() and any(path.parent.glob(f"__pycache__/{path.stem}.*.nbi"))
    try:
        cached = cached and numba_cache.has_any_entry(density._rows_and_density)
    except (numba_cache.CacheAPIChanged, OSError):  # judge by the pair loop alone
        pass
    if cached:
        return None
    seconds = _measured_compile_seconds()
    how_long = "about a minute" if seconds is None else f"about {_duration(seconds)} on 2 cores (bench/engine.py)"
    return (f"numba: compiling the particle kernels of '{physics.effects.name}' for the first time in this "
            f"environment (no cache yet); this takes {how_long}, later runs reuse the cache")


class Progress:
    """A progress bar when `show` is true (default: stderr is a terminal), else a log line every LOG_INTERVAL s.

    Use as a context manager; `finish(text)` prints the closing line of a run that ended normally.
    `eta=False` for a run whose end is not a known fraction away (settling: density first, then a plateau).
    """

    def __init__(self, label: str, show: bool | None = None, resolution: int = 1000, eta: bool = True):
        self.label = label
        self.show_eta = eta
        self.terminal = sys.stderr.isatty() if show is None else show
        self.resolution = resolution
        self.start = self.last_line = time.perf_counter()
        self.start_fraction = None
        self._done = 0
        self._bar = None

    def __enter__(self):
        if self.terminal:
            self._bar = click.progressbar(length=self.resolution, label=self.label, file=sys.stderr,
                                          show_eta=self.show_eta)
            self._bar.__enter__()
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.__exit__(*exc)
            self._bar = None
        return False

    def eta(self, fraction: float) -> str:
        """Remaining wall time, extrapolated linearly in `fraction` from `start_fraction`, where this process started."""
        gained = fraction - self.start_fraction
        if gained <= 0:
            return "unknown"
        return _duration((time.perf_counter() - self.start) * (1.0 - fraction) / gained)

    def update(self, fraction: float, status) -> None:
        fraction = min(max(fraction, 0.0), 1.0)
        if self.start_fraction is None:
            self.start_fraction = fraction
        if self._bar is not None:
            now = int(self.resolution * fraction)
            self._bar.update(now - self._done)
            self._done = now
        elif time.perf_counter() - self.last_line >= LOG_INTERVAL:
            self.last_line = time.perf_counter()
            eta = f", ETA {self.eta(fraction)}" if self.show_eta else ""
            click.echo(f"{self.label}: {status()}{eta}", err=True)

    def finish(self, text: str) -> None:
        self.__exit__(None, None, None)
        click.echo(f"{self.label}: {text}, wall {_duration(time.perf_counter() - self.start)}", err=True)


def compiling(physics, make):
    """`make()` (the first Engine, which compiles the kernels if there is no cache), with a line before and after."""
    notice = compile_notice(physics)
    if notice:
        click.echo(notice, err=True)
    start = time.perf_counter()
    made = make()
    if notice:
        click.echo(f"numba: compiled and cached in {_duration(time.perf_counter() - start)}", err=True)
    return made
