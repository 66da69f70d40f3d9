"""results/figures/accuracy_cost.png: what accuracy costs, from accuracy_cost.csv.

(a)-(d)  Linear analysis: the worst slow-mode phase error of every (kernel, h, xi) against the engine's
         measured seconds per particle-step (central stress), at beta = 0.1 (a, b) and 0.01 (c, d), for
         long wavelengths (a, c) and for |k| dx/pi <= 0.25 (b, d); unstable configurations (omega^2 < 0)
         drawn as crosses on the top edge, not as errors. Each draws its Pareto front (no configuration
         is both cheaper and more accurate) and labels the configurations on it.
(e)      The fixed-width pulse: relative L1 error against the wall seconds of the step loop, one marker
         per run (configuration x resolution); the marker's shape is the stress treatment. The runs on
         its Pareto front are numbered, and the key beside the panel names them.
(f)      Convergence: E against dx per configuration, its measured order p in the key beside the panel;
         colour = kernel, solid xi = 1, dashed xi = 1/2, the marker the stress treatment.
(g), (h) With a density-tolerance axis in the table (tolerance rows, variable h), a third row: (g) the
         probe's and the pulse run's seconds per particle-step and the density evaluations per step against
         physics.density_tolerance; (h) the pulse's E against it. Without such rows the figure has two rows.
"""
from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, LogFormatterSciNotation, LogLocator, NullFormatter

from ..figures.style import KERNEL_COLOURS, KERNEL_LABELS, figure, panel_letter, save, unstable_legend_handle
from .pareto import pareto_front

XI_MARKERS = {1.0: "o", 0.5: "s"}
STRESS_MARKERS = {"central": None, "artificial": "^", "artificial-switch": "v", "riemann": "D"}
KEY_FONT = 6.5
# where a front label may sit beside its point: offset in points and alignment, tried in this order
LABEL_PLACES = [((3, 2), "left", "bottom"), ((3, -2), "left", "top"), ((-3, 2), "right", "bottom"),
                ((-3, -2), "right", "top"), ((3, 9), "left", "bottom"), ((3, -9), "left", "top")]


def _label(r):
    return f"{r['kernel']} {r['h_over_dx']:g} xi{r['xi']:g}"


def _configuration(kernel, h_over_dx, xi, stress, beta):
    return rf"{KERNEL_LABELS[kernel]} $h = {h_over_dx:g}\Delta x$, $\xi = {xi:g}$, {stress}, $\beta = {beta:g}$"


def _logs(ax):
    """Log axes; the y-axis labels minor ticks only when it spans less than a decade (matplotlib's rule)."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())


def _cost_ticks(ax):
    """Ticks at 1, 2, 3 and 5 times the powers of ten: the costs span less than a decade."""
    ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 3.0, 5.0)))
    ax.xaxis.set_major_formatter(LogFormatterSciNotation(labelOnlyBase=False))


def _place_labels(fig, ax, texts, points, fontsize):
    """Label each point beside it, at the first of LABEL_PLACES where the label stays inside the panel and
    overlaps no label placed before (the last place if none is free)."""
    renderer = fig.canvas.get_renderer()
    inside, taken = ax.get_window_extent(renderer), []
    for text, xy in zip(texts, points):
        for offset, ha, va in LABEL_PLACES:
            label = ax.annotate(text, xy, fontsize=fontsize, xytext=offset, textcoords="offset points", ha=ha, va=va)
            box = label.get_window_extent(renderer)
            free = not any(box.overlaps(other) for other in taken)
            if free and inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1:
                break
            if (offset, ha, va) != LABEL_PLACES[-1]:
                label.remove()
        taken.append(box)


def _marker(p, with_stress):
    return (STRESS_MARKERS.get(p.get("stress")) if with_stress else None) or XI_MARKERS.get(p["xi"], "o")


def _scatter(ax, points, cost_key, with_stress=False):
    """points: rows with cost_key, value (None when unstable) and unstable. Draws them and their Pareto
    front; returns the indices of the front, cheapest first."""
    cost = np.array([p[cost_key] for p in points], dtype=float)
    err = np.array([np.nan if p["value"] is None else p["value"] for p in points], dtype=float)
    finite = err[np.isfinite(err)]
    top = 2 * finite.max() if finite.size else 1.0
    for p, c, e in zip(points, cost, err):
        colour = KERNEL_COLOURS[p["kernel"]]
        if np.isfinite(e):
            ax.plot(c, e, _marker(p, with_stress), color=colour, ms=4, alpha=0.8,
                    mfc="none" if p["xi"] == 1.0 else colour)
        else:
            ax.plot(c, top, "x", color=colour, ms=4, alpha=0.8, clip_on=False)
    front = pareto_front(cost, err)
    if front.size:
        ax.plot(cost[front], err[front], "-", color="0.3", lw=0.8, zorder=0, label="Pareto front")
    _logs(ax)
    return front, cost, err


def _key(ax, handles, title):
    """A legend filling the (axis-less) cell ax."""
    ax.axis("off")
    ax.legend(handles=handles, loc="upper left", fontsize=KEY_FONT, title=title, title_fontsize=KEY_FONT + 0.5,
              alignment="left", frameon=False, borderaxespad=0.0, handlelength=2.2, labelspacing=0.35)


def _tolerance_panels(axes, tolerance):
    """(g) cost and density evaluations, (h) the pulse's E, against the density tolerance (module doc)."""
    probes = sorted((r for r in tolerance if r["measure"] == "probe_cost"), key=lambda r: r["density_tolerance"])
    runs = sorted((r for r in tolerance if r["measure"] == "l1_relative"), key=lambda r: r["density_tolerance"])
    ax = axes[0]
    for pts, label, marker in ((probes, "probe", "o"), (runs, "pulse run", "s")):
        if pts:
            ax.plot([r["density_tolerance"] for r in pts], [r["seconds_per_particle_step"] for r in pts],
                    marker + "-", color="k", ms=4, lw=0.8, mfc="none" if marker == "o" else "k", label=label)
    ax.set_xscale("log")
    ax.set_ylim(bottom=0)
    ax.set_xlabel(r"physics.density_tolerance ($|\Delta h|/h$)")
    ax.set_ylabel("seconds per particle-step")
    twin = ax.twinx()
    for pts, marker in ((probes, "o"), (runs, "s")):
        ok = [r for r in pts if r["density_iterations"] is not None]
        twin.plot([r["density_tolerance"] for r in ok], [r["density_iterations"] for r in ok], marker + ":",
                  color="C3", ms=3, lw=0.8, mfc="none" if marker == "o" else "C3")
    twin.set_ylabel("density evaluations per step (largest)", color="C3")
    ax.legend(fontsize=KEY_FONT, loc="upper right")
    first = (probes or runs)[0]
    panel_letter(ax, "g", f"cost against density tolerance, {KERNEL_LABELS[first['kernel']]} "
                          f"h = {first['h_over_dx']:g} dx, variable h")
    ax = axes[1]
    ok = [r for r in runs if r["value"] is not None]
    ax.plot([r["density_tolerance"] for r in ok], [r["value"] for r in ok], "s-", color=KERNEL_COLOURS[runs[0]["kernel"]]
            if runs else "k", ms=4, lw=0.8)
    for r in runs:
        if r["value"] is None:
            ax.plot(r["density_tolerance"], 1.0, "x", color="k", ms=4, transform=ax.get_xaxis_transform(), clip_on=False)
    ax.set_xscale("log")
    ax.set_xlabel(r"physics.density_tolerance ($|\Delta h|/h$)")
    ax.set_ylabel("relative L1 error E")
    ax.ticklabel_format(axis="y", useOffset=False)
    title = (rf"fixed-width pulse, $\xi = {runs[0]['xi']:g}$, {runs[0]['stress']}, $\beta = {runs[0]['beta']:g}$, "
             f"{runs[0]['columns']} columns") if runs else "fixed-width pulse"
    panel_letter(ax, "h", title)


def draw(rows, outputs, threshold=0.01):
    linear = [r for r in rows if r["part"] == "linear" and r["mode"] == "slow"]
    pulses = [r for r in rows if r["part"] == "pulse"]
    tolerance = [r for r in rows if r["part"] == "tolerance"]
    orders = {(r["kernel"], r["h_over_dx"], r["xi"], r["stress"], r["beta"]): r["value"]
              for r in rows if r["part"] == "order"}
    betas = sorted({r["beta"] for r in linear}, reverse=True)
    ncol = len(betas) + 1
    nrow = 3 if tolerance else 2
    fig, axes = figure(nrow, ncol + 1, layout="constrained", gridspec_kw={"width_ratios": [1.0] * ncol + [0.62]})
    fig.set_size_inches(4.6 * ncol + 3.0, 4.0 * nrow)
    fronts = []
    for j, beta in enumerate(betas):
        for i, region in enumerate(["long", "k<=0.25"]):
            ax = axes[i, j]
            pts = [r for r in linear if r["beta"] == beta and r["region"] == region]
            front, cost, err = _scatter(ax, pts, "seconds_per_particle_step")
            _cost_ticks(ax)
            fronts.append((ax, [_label(pts[n]) for n in front], [(cost[n], err[n]) for n in front], 5.5))
            ax.axhline(threshold, color="0.6", ls=":", lw=0.8)
            ax.set_xlabel("seconds per particle-step (engine, central)")
            ax.set_ylabel(r"worst slow-mode $|c_{\rm num}/c_{\rm exact} - 1|$")
            panel_letter(ax, "abcd"[2 * j + i], f"linear, beta = {beta:g}, {region}")
    handles = [Line2D([], [], color="k", marker=m, ls="none", mfc="none" if xi == 1.0 else "k", label=f"xi = {xi:g}")
               for xi, m in XI_MARKERS.items()]
    handles += [Line2D([], [], color=c, marker="s", ls="none", label=KERNEL_LABELS[k]) for k, c in KERNEL_COLOURS.items()]
    handles += [unstable_legend_handle(), Line2D([], [], color="0.3", lw=0.8, label="Pareto front"),
                Line2D([], [], color="0.6", ls=":", lw=0.8, label=f"{100 * threshold:g} %")]
    axes[0, 0].legend(handles=handles, fontsize=5.5, loc="lower left", ncol=2)

    ax = axes[0, -2]
    front_key = []
    if pulses:
        front, cost, err = _scatter(ax, pulses, "step_seconds", with_stress=True)
        fronts.append((ax, [str(number) for number in range(1, len(front) + 1)], [(cost[n], err[n]) for n in front], 7))
        for number, n in enumerate(front, start=1):
            p = pulses[n]
            colour = KERNEL_COLOURS[p["kernel"]]
            label = (f"{number}: {_configuration(p['kernel'], p['h_over_dx'], p['xi'], p['stress'], p['beta'])}, "
                     f"{p['columns']} columns")
            front_key.append(Line2D([], [], color=colour, marker=_marker(p, True), ls="none",
                                    mfc="none" if p["xi"] == 1.0 else colour, label=label))
    ax.set_xlabel("wall seconds of the step loop")
    ax.set_ylabel("relative L1 error E")
    panel_letter(ax, "e", "fixed-width pulse, one marker per run")
    _key(axes[0, -1], front_key, "(e) the Pareto front, cheapest first")

    ax = axes[1, -2]
    groups = {}
    for r in pulses:
        groups.setdefault((r["kernel"], r["h_over_dx"], r["xi"], r["stress"], r["beta"]), []).append(r)
    lines = []
    for key, runs in groups.items():
        runs = sorted([r for r in runs if r["value"] is not None], key=lambda r: r["dx"])
        order = orders.get(key)
        (line,) = ax.plot([r["dx"] for r in runs], [r["value"] for r in runs], "-" if key[2] == 1.0 else "--",
                          marker=STRESS_MARKERS[key[3]] or ".", color=KERNEL_COLOURS[key[0]], ms=3, lw=0.8,
                          label=_configuration(*key) + ": p = " + ("n/a" if order is None else f"{order:.2f}"))
        lines.append(line)
    _logs(ax)
    spacings = sorted({r["dx"] for r in pulses})
    ax.xaxis.set_major_locator(FixedLocator(spacings))
    ax.set_xticklabels([f"{dx:g}" for dx in spacings])
    ax.set_xlabel(r"$\Delta x$")
    ax.set_ylabel("relative L1 error E")
    panel_letter(ax, "f", "convergence of the pulse, measured order p")
    _key(axes[1, -1], lines, "(f) configurations and their order p")
    if tolerance:
        _tolerance_panels(axes[2], tolerance)
        for ax in axes[2, 2:]:
            ax.axis("off")
    fig.suptitle("What accuracy costs: open markers xi = 1, filled xi = 1/2, colour = kernel; "
                 "pulse: triangles artificial stress (pointing down: with the viscosity switch), diamonds riemann; "
                 "x = unstable (omega^2 < 0)", fontsize=8)
    fig.canvas.draw()
    for ax, texts, points, fontsize in fronts:
        _place_labels(fig, ax, texts, points, fontsize)
    save(fig, outputs)
