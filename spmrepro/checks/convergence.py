"""The claims measures of the particle experiments against resolution or against the h iteration's tolerance,
and the default each justifies: `snakemake --cores 2 convergence` (the colliding flows, §5.2, Fig 9, and the
hydrostatic test, §5.3, Fig 10, against mean particle spacing) and `snakemake --cores 2 density_tolerance` (the
variable-h isolated wave, §5.1, Fig 8, the colliding flows and the hydrostatic test against
physics.density_tolerance, the |dh|/h at which each particle's smoothing-length iteration stops, eq 6);
workflow/rules/convergence.smk.

Each level's runs (one resolution, or one density tolerance) are analysed as the default ones (`spmrepro
pipeline analyse`); from each data file this module takes the numbers the claims rows decide with
(spmrepro.checks.experiment_claims), each with the tolerance that row resolves:

  isolated wave, every run (xi, kernel; the study runs the variable-h ones: with constant h the iteration
  does not run)
    xi = 1/2  peak position, peak height, width (full width at half maximum) of the right-moving pulse;
              tolerance three line widths of Fig 8b along x (position, width) and along dv_x (height), the row's
    xi = 1    front: how far the 5 % level runs ahead of the exact pulse's; tolerance one lattice spacing, the
              front's granularity (the profile is a column mean, so the front moves by whole columns)
  colliding flows, every run (xi, beta)
    plateau   100 (plateau mean / rho_2 - 1) [%]; tolerance 2 %, the paper's number (SHOCK_TOL)
    front     the 5 % front's distance ahead of the exact shock, in upstream h (the rows decide it against
              4 h); for xi = 1, beta = 0.01, whose front is a wave train sent upstream, its speed relative to
              the inflow instead (a wave's distance in h grows as h shrinks; its speed converges).
              Tolerance: one upstream particle spacing, the front's granularity (it moves by whole
              particles), in h or, for the speed, spacing / t
  hydrostatic, every run (xi, beta)
    centre, tails  the median residual rho/rho_eq - 1 at |x| < 0.25 and at |x| > 1 outside the wall layer
              (hydrostatic.wall_layer) [%]; tolerance one
              line width of Fig 10's residual panel at that beta (the rows' tolerance)
  reported and not part of the rule: the momentum the xi term injected, max |p - p_start| / (M u) or / (M c)
  over the run (colliding_flows.py, hydrostatic.py); the isolated wave's peak height against its own linear
  prediction, 100 (peak / linear peak - 1) [%] (row pulse-linear-prediction).

The rule (`default_level`): along the study's axis (AXES: mean spacing or density tolerance, smaller is finer),
for each experiment, the coarsest level at which every measure lies within its tolerance *at the finest level*
of the finest level's value, and so does every level between it and the finest (a coarse one that agrees by
chance while a finer one does not is not converged).
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import click

from ..config import atomic_path
from ..errors import InputError
from ..experiments.snapshot import read_measures
from .claims import SEEN_LINES
from .experiment_claims import SHOCK_TOL, _fig8_lines, _offset_h, _residual_line, _runs

EXPERIMENTS = ("isolated_wave", "colliding_flows", "hydrostatic")
# the axis of a study: the run measure it varies (smaller is finer) and its words on the table and figure
AXES = {"mean_spacing": "mean particle spacing", "density_tolerance": "density tolerance |dh|/h"}
UPSTREAM_RUN = (1.0, 0.01)   # (xi, beta) of the run whose front is a wave train sent upstream ([I15] §5.2)
COLUMNS = ("experiment", "measure", "run", "row", "unit", "in_rule", "settled_count", "mean_spacing",
           "particles", "density_tolerance", "value", "tolerance", "finest_value", "finest_tolerance", "within",
           "default")


def _tag(r):
    return f"xi{r['xi']:g}_beta{r['beta']:g}"


def _pulse_tag(r):
    return f"xi{r['xi']:g}_{r['kernel']}" + ("_variable-h" if r["variable_h"] else "")


def _measure(name, r, row, unit, value, tolerance, in_rule=True, tag=_tag):
    return {"measure": name, "run": tag(r), "row": row, "unit": unit, "value": float(value),
            "tolerance": None if tolerance is None else float(tolerance), "in_rule": in_rule}


def _collide_row(r):
    if (r["xi"], r["beta"]) == UPSTREAM_RUN:
        return "collide-b0.01-xi1-upstream"
    return "collide-b0.1-both" if r["beta"] == 0.1 else "collide-b0.01-xi-half"


def isolated_wave_measures(scan) -> list[dict]:
    lx, lv = _fig8_lines(scan)
    out = []
    for r in _runs(scan):
        suffix = "-variable-h" if r["variable_h"] else ""
        if r["xi"] == 0.5:
            row = "pulse-xi-half-keeps-shape" + suffix
            out.append(_measure("peak position", r, row, "x", r["peak_x"], SEEN_LINES * lx, tag=_pulse_tag))
            out.append(_measure("peak height", r, row, "dv_x", r["peak_v"], SEEN_LINES * lv, tag=_pulse_tag))
            out.append(_measure("width", r, row, "x", r["fwhm"], SEEN_LINES * lx, tag=_pulse_tag))
        else:
            out.append(_measure("front", r, "pulse-xi1-breaks-up", "x", r["reach_ahead"], r["dx"], tag=_pulse_tag))
        out.append(_measure("peak vs linear", r, "pulse-linear-prediction", "%",
                            100 * (r["peak_v"] / r["peak_v_linear"] - 1), None, False, tag=_pulse_tag))
    return out


def colliding_flows_measures(scan) -> list[dict]:
    out = []
    for r in _runs(scan):
        row = _collide_row(r)
        out.append(_measure("plateau", r, row, "%", 100 * (r["plateau_mean"] / r["plateau_exact"] - 1), 100 * SHOCK_TOL))
        if (r["xi"], r["beta"]) == UPSTREAM_RUN:
            out.append(_measure("upstream speed", r, row, "c", r["disturbance_speed"], r["mean_spacing"] / r["t"]))
        else:
            out.append(_measure("front", r, row, "h", _offset_h(r), r["mean_spacing"] / r["h_upstream"]))
        out.append(_measure("momentum", r, "collide-xi-momentum", "M u", r["momentum_max"], None, False))
    return out


def hydrostatic_measures(scan) -> list[dict]:
    out = []
    for r in _runs(scan):
        lw = 100 * _residual_line(scan, r["beta"])
        row = "hydro-xi-half-correct" if r["xi"] == 0.5 else f"hydro-b{r['beta']:g}-xi1-broadened"
        out.append(_measure("centre", r, row, "%", 100 * r["median_residual_centre"], lw))
        out.append(_measure("tails", r, row, "%", 100 * r["median_residual_tails"], lw))
        out.append(_measure("momentum", r, "hydro-xi-momentum", "M c", r["momentum_max"], None, False))
    return out


MEASURES = {"isolated_wave": isolated_wave_measures, "colliding_flows": colliding_flows_measures,
            "hydrostatic": hydrostatic_measures}
NEEDED = {"isolated_wave": ("variable_h", "peak_v_linear"),
          "colliding_flows": ("mean_spacing", "settled_count", "momentum_max"),
          "hydrostatic": ("mean_spacing", "settled_count", "momentum_max")}
PANEL_ORDER = ("peak position", "peak height", "width", "front", "peak vs linear", "plateau", "upstream speed",
               "centre", "tails", "momentum")


def _level(r) -> dict:
    """The run's place on both axes: resolution (a lattice's spacing for the isolated wave) and density tolerance."""
    return {"settled_count": r.get("settled_count"), "mean_spacing": r.get("mean_spacing", r.get("dx")),
            "particles": r["particles"], "density_tolerance": r.get("density_tolerance")}


def level_measures(scan, axis="mean_spacing") -> list[dict]:
    """The measures of one level's data file (one value of `axis` for every run), each with the run's level."""
    if scan.name not in MEASURES:
        raise InputError(f"data: {scan.name} is not one of {', '.join(EXPERIMENTS)}")
    runs = _runs(scan)
    needed = NEEDED[scan.name] + (() if axis == "mean_spacing" else (axis,))
    missing = sorted({m for r in runs for m in needed if m not in r})
    if missing:
        raise InputError(f"data: {scan.name}.npz has no measure {', '.join(missing)}; remake it with "
                         f"spmrepro pipeline analyse {scan.name}")
    levels = {json.dumps(_level(r)[axis]) for r in runs}
    if len(levels) > 1:
        raise InputError(f"data: the runs of one {scan.name} data file have different {AXES[axis]} "
                         f"({', '.join(sorted(levels))})")
    return [{"experiment": scan.name, **_level(runs[0]), **m} for m in MEASURES[scan.name](scan)]


def default_level(rows: list[dict], axis="mean_spacing") -> dict:
    """{experiment: the default value of `axis`} by the module docstring's rule; marks each row's
    `finest_value`, `finest_tolerance`, `within` and `default` in place."""
    chosen = {}
    for experiment in sorted({r["experiment"] for r in rows}):
        mine = [r for r in rows if r["experiment"] == experiment]
        levels = sorted({r[axis] for r in mine})
        finest = {(r["measure"], r["run"]): r for r in mine if r[axis] == levels[0]}
        ok = {}
        for r in mine:
            f = finest.get((r["measure"], r["run"]))
            if f is None:
                raise InputError(f"convergence: {experiment} has no {r['measure']} of run {r['run']} at the finest "
                                 f"{AXES[axis]} ({levels[0]:g}); every level needs the same runs")
            r["finest_value"], r["finest_tolerance"] = f["value"], f["tolerance"]
            r["within"] = abs(r["value"] - f["value"]) <= f["tolerance"] if r["in_rule"] else None
            if r["in_rule"]:
                ok[r[axis]] = ok.get(r[axis], True) and r["within"]
        pick = levels[0]
        for level in levels[1:]:
            if not ok[level]:
                break
            pick = level
        chosen[experiment] = pick
        for r in mine:
            r["default"] = r[axis] == pick
    return chosen


def default_resolution(rows: list[dict]) -> dict:
    """{experiment: mean spacing of the default resolution}: `default_level` along the mean spacing."""
    return default_level(rows, "mean_spacing")


def convergence_table(scans, axis="mean_spacing") -> dict:
    if axis not in AXES:
        raise InputError(f"--axis: {axis!r} is not one of {', '.join(AXES)}")
    rows, seen = [], set()
    for scan in scans:
        level = level_measures(scan, axis)
        key = (scan.name, level[0][axis])
        if key in seen:
            raise InputError(f"data: two {scan.name} data files at {AXES[axis]} {key[1]:g}; give each level once")
        seen.add(key)
        rows += level
    chosen = default_level(rows, axis)
    defaults = {}
    for experiment, value in chosen.items():
        r = next(r for r in rows if r["experiment"] == experiment and r[axis] == value)
        defaults[experiment] = {axis: value, "settled_count": r["settled_count"], "particles": r["particles"],
                                f"finest_{axis}": min(x[axis] for x in rows if x["experiment"] == experiment)}
        if axis != "mean_spacing":
            defaults[experiment]["mean_spacing"] = r["mean_spacing"]
    rows.sort(key=lambda r: (r["experiment"], r["measure"], r["run"], -r[axis]))
    words = AXES[axis]
    return {"axis": axis,
            "rule": f"the coarsest {words} at which every measure in the rule lies within its tolerance at the finest "
                    f"{words} of the finest one's value, as does every {words} finer than it",
            "default": defaults, "rows": rows}


def write_table(table: dict, outputs) -> None:
    for out in map(Path, outputs):
        with atomic_path(out) as tmp:
            if out.suffix == ".json":
                tmp.write_text(json.dumps(table, indent=1, allow_nan=False) + "\n")
            elif out.suffix == ".csv":
                with open(tmp, "w", newline="") as handle:
                    writer = csv.DictWriter(handle, COLUMNS, lineterminator="\n")
                    writer.writeheader()
                    for r in table["rows"]:
                        writer.writerow({**r, "settled_count": "x".join(map(str, r["settled_count"] or []))})
            else:
                raise InputError(f"--output: {out} is not .csv or .json")


def read_table(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"convergence: file not found: {path}")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise InputError(f"convergence: {path} is not JSON ({err.msg})") from None


def plot(table: dict):
    """One panel per (experiment, measure): each run's value against the table's axis (mean spacing or density
    tolerance), the finest level's tolerance band shaded around its value, the default level dashed."""
    import numpy as np

    from ..figures.style import figure, panel_letter

    from matplotlib.ticker import NullFormatter

    axis = table.get("axis", "mean_spacing")
    panels = sorted({(r["experiment"], r["measure"]) for r in table["rows"]},
                    key=lambda p: (EXPERIMENTS.index(p[0]), PANEL_ORDER.index(p[1])))
    ncols = 3
    fig, axes = figure(math.ceil(len(panels) / ncols), ncols)
    fig.subplots_adjust(hspace=0.45, wspace=0.35)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for n, ((experiment, measure), ax) in enumerate(zip(panels, axes.flat)):
        mine = [r for r in table["rows"] if (r["experiment"], r["measure"]) == (experiment, measure)]
        for i, run in enumerate(sorted({r["run"] for r in mine})):
            pts = sorted((r for r in mine if r["run"] == run), key=lambda r: r[axis])
            x = np.array([r[axis] for r in pts])
            y = np.array([r["value"] for r in pts])
            line, = ax.plot(x, y, "o-", ms=3, label=run.replace("_", " "))
            tol = pts[0]["finest_tolerance"]
            if tol is not None:
                ax.axhspan(y[0] - tol, y[0] + tol, color=line.get_color(), alpha=0.15, lw=0)
        ax.axvline(table["default"][experiment][axis], color="0.4", ls="--", lw=0.8, label="default")
        ax.set_xscale("log")
        levels = sorted({r[axis] for r in mine})
        powers = np.log10(levels)
        ax.set_xticks(levels, [f"$10^{{{round(e)}}}$" for e in powers] if np.allclose(powers, np.round(powers))
                      else [f"{x:.2g}" for x in levels])
        ax.xaxis.set_minor_formatter(NullFormatter())
        if measure == "momentum":
            ax.set_yscale("log")
        ax.set_xlabel(AXES[axis])
        ax.set_ylabel(f"{measure} [{mine[0]['unit']}]")
        ax.legend(fontsize=6, framealpha=0.5)
        panel_letter(ax, "abcdefghijklmnopqr"[n], experiment.replace("_", " "))
    return fig


@click.group("convergence", short_help="The particle experiments' claims measures against resolution or density tolerance.")
def convergence_group():
    """The particle experiments' claims measures against resolution or against the h iteration's tolerance, and
    the default each justifies: the steps of `snakemake --cores 2 convergence` and `snakemake --cores 2
    density_tolerance` after the runs."""


@convergence_group.command("table", short_help="Measures of every level and the default level.")
@click.argument("data", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--axis", default="mean_spacing", show_default=True, type=click.Choice(list(AXES)),
              help="What the levels vary: the resolution or physics.density_tolerance.")
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Table to write (.csv or .json); repeat for both.")
def table_command(data, axis, outputs):
    """The claims measures of each DATA file (one experiment at one level of AXIS, from `spmrepro pipeline
    analyse`), each against the finest level's within its tolerance, and the default level by the rule."""
    from ..linear.scans import load_scan

    for out in outputs:
        if Path(out).suffix not in (".csv", ".json"):
            raise InputError(f"--output: {out} is not .csv or .json")
    write_table(convergence_table([load_scan(p) for p in data], axis), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)


@convergence_group.command("plot", short_help="Draw each measure against the table's axis.")
@click.argument("table", type=click.Path(dir_okay=False))
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Figure file to write (.pdf, .png or .svg); repeat for several formats.")
def plot_command(table, outputs):
    """Draw every measure of the convergence TABLE (its .json) against its axis (mean particle spacing or
    density tolerance)."""
    from ..figures.style import save

    save(plot(read_table(table)), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)
