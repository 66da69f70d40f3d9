"""The claims measures of the colliding flows (§5.2, Fig 9) and the hydrostatic test (§5.3, Fig 10) against
resolution, and the default resolution they justify (`snakemake --cores 2 convergence`, workflow/rules/convergence.smk).

Each resolution's runs are analysed as the default ones (`spmrepro pipeline analyse`); from each data file this
module takes the numbers the claims rows decide with (spmrepro.checks.experiment_claims), each with the
tolerance that row resolves:

  colliding flows, every run (xi, beta)
    plateau   100 (plateau mean / rho_2 - 1) [%]; tolerance 2 %, the paper's number (SHOCK_TOL)
    front     the 5 % front's distance ahead of the exact shock, in upstream h (the rows decide it against
              4 h); for xi = 1, beta = 0.01, whose front is a wave train sent upstream, its speed relative to
              the inflow instead (a wave's distance in h grows as h shrinks; its speed converges).
              Tolerance: one upstream particle spacing, the front's granularity (it moves by whole
              particles), in h or, for the speed, spacing / t
  hydrostatic, every run (xi, beta)
    centre, tails  the median residual rho/rho_eq - 1 at |x| < 0.25 and 1 < |x| < 1.5 [%]; tolerance one
              line width of Fig 10's residual panel at that beta (the rows' tolerance)
  both, reported and not part of the rule: the momentum the xi term injected, max |p - p_start| / (M u) or
  / (M c) over the run (colliding_flows.py, hydrostatic.py).

The rule (`default_resolution`): for each experiment, the coarsest resolution at which every measure lies within
its tolerance *at the finest resolution* of the finest resolution's value, and so does every resolution between
it and the finest (a coarse one that agrees by chance while a finer one does not is not converged).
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
from .experiment_claims import SHOCK_TOL, _offset_h, _residual_line, _runs

EXPERIMENTS = ("colliding_flows", "hydrostatic")
UPSTREAM_RUN = (1.0, 0.01)   # (xi, beta) of the run whose front is a wave train sent upstream ([I15] §5.2)
COLUMNS = ("experiment", "measure", "run", "row", "unit", "in_rule", "settled_count", "mean_spacing",
           "particles", "value", "tolerance", "finest_value", "finest_tolerance", "within", "default")


def _tag(r):
    return f"xi{r['xi']:g}_beta{r['beta']:g}"


def _measure(name, r, row, unit, value, tolerance, in_rule=True):
    return {"measure": name, "run": _tag(r), "row": row, "unit": unit, "value": float(value),
            "tolerance": None if tolerance is None else float(tolerance), "in_rule": in_rule}


def _collide_row(r):
    if (r["xi"], r["beta"]) == UPSTREAM_RUN:
        return "collide-b0.01-xi1-upstream"
    return "collide-b0.1-both" if r["beta"] == 0.1 else "collide-b0.01-xi-half"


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


MEASURES = {"colliding_flows": colliding_flows_measures, "hydrostatic": hydrostatic_measures}
PANEL_ORDER = ("plateau", "front", "upstream speed", "centre", "tails", "momentum")


def level_measures(scan) -> list[dict]:
    """The measures of one resolution's data file, each with the run's resolution."""
    if scan.name not in MEASURES:
        raise InputError(f"data: {scan.name} is not one of {', '.join(EXPERIMENTS)}")
    runs = _runs(scan)
    if any(m not in r for r in runs for m in ("mean_spacing", "settled_count", "momentum_max")):
        raise InputError(f"data: {scan.name}.npz has no measure mean_spacing, settled_count or momentum_max; remake it with "
                         f"spmrepro pipeline analyse {scan.name}")
    counts = {json.dumps(r["settled_count"]) for r in runs}
    if len(counts) > 1:
        raise InputError(f"data: the runs of one {scan.name} data file have different resolutions ({', '.join(sorted(counts))})")
    first = runs[0]
    return [{"experiment": scan.name, "settled_count": first["settled_count"], "mean_spacing": first["mean_spacing"],
             "particles": first["particles"], **m} for m in MEASURES[scan.name](scan)]


def default_resolution(rows: list[dict]) -> dict:
    """{experiment: mean spacing of the default resolution} by the module docstring's rule; marks each row's
    `finest_value`, `finest_tolerance`, `within` and `default` in place."""
    chosen = {}
    for experiment in sorted({r["experiment"] for r in rows}):
        mine = [r for r in rows if r["experiment"] == experiment]
        spacings = sorted({r["mean_spacing"] for r in mine})
        finest = {(r["measure"], r["run"]): r for r in mine if r["mean_spacing"] == spacings[0]}
        ok = {}
        for r in mine:
            f = finest.get((r["measure"], r["run"]))
            if f is None:
                raise InputError(f"convergence: {experiment} has no {r['measure']} of run {r['run']} at the finest "
                                 f"resolution (mean spacing {spacings[0]:g}); every resolution needs the same runs")
            r["finest_value"], r["finest_tolerance"] = f["value"], f["tolerance"]
            r["within"] = abs(r["value"] - f["value"]) <= f["tolerance"] if r["in_rule"] else None
            if r["in_rule"]:
                ok[r["mean_spacing"]] = ok.get(r["mean_spacing"], True) and r["within"]
        pick = spacings[0]
        for s in spacings[1:]:
            if not ok[s]:
                break
            pick = s
        chosen[experiment] = pick
        for r in mine:
            r["default"] = r["mean_spacing"] == pick
    return chosen


def convergence_table(scans) -> dict:
    rows, seen = [], set()
    for scan in scans:
        level = level_measures(scan)
        key = (scan.name, level[0]["mean_spacing"])
        if key in seen:
            raise InputError(f"data: two {scan.name} data files at mean spacing {key[1]:g}; give each resolution once")
        seen.add(key)
        rows += level
    chosen = default_resolution(rows)
    defaults = {}
    for experiment, spacing in chosen.items():
        r = next(r for r in rows if r["experiment"] == experiment and r["mean_spacing"] == spacing)
        defaults[experiment] = {"mean_spacing": spacing, "settled_count": r["settled_count"], "particles": r["particles"],
                                "finest_mean_spacing": min(x["mean_spacing"] for x in rows if x["experiment"] == experiment)}
    rows.sort(key=lambda r: (r["experiment"], r["measure"], r["run"], -r["mean_spacing"]))
    return {"rule": "the coarsest resolution at which every measure in the rule lies within its tolerance at the finest "
                    "resolution of the finest resolution's value, as does every resolution finer than it",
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
    """One panel per (experiment, measure): each run's value against mean spacing, the finest resolution's
    tolerance band shaded around its value, the default resolution dashed."""
    import numpy as np

    from ..figures.style import figure, panel_letter

    from matplotlib.ticker import NullFormatter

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
            pts = sorted((r for r in mine if r["run"] == run), key=lambda r: r["mean_spacing"])
            dx = np.array([r["mean_spacing"] for r in pts])
            y = np.array([r["value"] for r in pts])
            line, = ax.plot(dx, y, "o-", ms=3, label=run.replace("_", " "))
            tol = pts[0]["finest_tolerance"]
            if tol is not None:
                ax.axhspan(y[0] - tol, y[0] + tol, color=line.get_color(), alpha=0.15, lw=0)
        ax.axvline(table["default"][experiment]["mean_spacing"], color="0.4", ls="--", lw=0.8, label="default")
        ax.set_xscale("log")
        spacings = sorted({r["mean_spacing"] for r in mine})
        ax.set_xticks(spacings, [f"{dx:.2g}" for dx in spacings])
        ax.xaxis.set_minor_formatter(NullFormatter())
        if measure == "momentum":
            ax.set_yscale("log")
        ax.set_xlabel("mean particle spacing")
        ax.set_ylabel(f"{measure} [{mine[0]['unit']}]")
        ax.legend(fontsize=6)
        panel_letter(ax, "abcdefghijkl"[n], experiment.replace("_", " "))
    return fig


@click.group("convergence", short_help="The particle experiments' claims measures against resolution.")
def convergence_group():
    """The colliding-flow and hydrostatic claims measures against resolution and the default resolution they
    justify: the steps of `snakemake --cores 2 convergence` after the runs."""


@convergence_group.command("table", short_help="Measures of every resolution and the default resolution.")
@click.argument("data", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Table to write (.csv or .json); repeat for both.")
def table_command(data, outputs):
    """The claims measures of each DATA file (one experiment at one resolution, from `spmrepro pipeline analyse`),
    each against the finest resolution's within its tolerance, and the default resolution by the rule."""
    from ..linear.scans import load_scan

    for out in outputs:
        if Path(out).suffix not in (".csv", ".json"):
            raise InputError(f"--output: {out} is not .csv or .json")
    write_table(convergence_table([load_scan(p) for p in data]), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)


@convergence_group.command("plot", short_help="Draw each measure against resolution.")
@click.argument("table", type=click.Path(dir_okay=False))
@click.option("--output", "-o", "outputs", multiple=True, required=True, type=click.Path(dir_okay=False),
              help="Figure file to write (.pdf, .png or .svg); repeat for several formats.")
def plot_command(table, outputs):
    """Draw every measure of the convergence TABLE (its .json) against mean particle spacing."""
    from ..figures.style import save

    save(plot(read_table(table)), outputs)
    click.echo(f"wrote {', '.join(outputs)}", err=True)
