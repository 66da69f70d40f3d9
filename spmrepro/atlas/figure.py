"""results/figures/accuracy_cost.png: what accuracy costs, from accuracy_cost.csv.

(a), (b) Linear analysis: the worst slow-mode phase error (long wavelengths; |k| dx/pi <= 0.25) of every
         (kernel, h, xi) against the engine's measured seconds per particle-step, one panel column per beta
         region pair; unstable configurations (omega^2 < 0) drawn as crosses on the top edge, not as errors.
(c)      The fixed-width pulse: relative L1 error against the wall seconds of the step loop, one marker
         per run (configuration x resolution); the marker's shape is the stress treatment.
(d)      Convergence: E against dx per configuration, with the measured order in the legend.
Each scatter panel draws its Pareto front (no configuration is both cheaper and more accurate) and
labels the configurations on it.
"""
from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import NullFormatter

from ..figures.style import KERNEL_COLOURS, KERNEL_LABELS, figure, panel_letter, save, unstable_legend_handle
from .pareto import pareto_front

XI_MARKERS = {1.0: "o", 0.5: "s"}
STRESS_MARKERS = {"central": None, "artificial": "^", "artificial-switch": "v", "riemann": "D"}


def _label(r, with_stress=False):
    text = f"{r['kernel']} {r['h_over_dx']:g} xi{r['xi']:g}"
    return text + (f" {r['stress']} b{r['beta']:g} n{r['columns']}" if with_stress else "")


def _logs(ax):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())


def _scatter(ax, points, cost_key, with_stress=False):
    """points: rows with cost_key, value (None when unstable) and unstable."""
    cost = np.array([p[cost_key] for p in points], dtype=float)
    err = np.array([np.nan if p["value"] is None else p["value"] for p in points], dtype=float)
    finite = err[np.isfinite(err)]
    top = 2 * finite.max() if finite.size else 1.0
    for p, c, e in zip(points, cost, err):
        marker = STRESS_MARKERS.get(p.get("stress")) if with_stress else None
        marker = marker or XI_MARKERS.get(p["xi"], "o")
        colour = KERNEL_COLOURS[p["kernel"]]
        if np.isfinite(e):
            ax.plot(c, e, marker, color=colour, ms=4, alpha=0.8, mfc="none" if p["xi"] == 1.0 else colour)
        else:
            ax.plot(c, top, "x", color=colour, ms=4, alpha=0.8, clip_on=False)
    front = pareto_front(cost, err)
    if front.size:
        ax.plot(cost[front], err[front], "-", color="0.3", lw=0.8, zorder=0, label="Pareto front")
        for i in front:
            ax.annotate(_label(points[i], with_stress), (cost[i], err[i]), fontsize=5.5, xytext=(3, 2),
                        textcoords="offset points")
    _logs(ax)


def draw(rows, outputs, threshold=0.01):
    linear = [r for r in rows if r["part"] == "linear" and r["mode"] == "slow"]
    pulses = [r for r in rows if r["part"] == "pulse"]
    orders = {(r["kernel"], r["h_over_dx"], r["xi"], r["stress"], r["beta"]): r["value"]
              for r in rows if r["part"] == "order"}
    betas = sorted({r["beta"] for r in linear}, reverse=True)
    fig, axes = figure(2, len(betas) + 1, layout="constrained")
    fig.set_size_inches(4.6 * (len(betas) + 1), 7.6)
    for j, beta in enumerate(betas):
        for i, region in enumerate(["long", "k<=0.25"]):
            ax = axes[i, j]
            pts = [r for r in linear if r["beta"] == beta and r["region"] == region]
            _scatter(ax, pts, "seconds_per_particle_step")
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
    ax = axes[0, -1]
    if pulses:
        _scatter(ax, pulses, "step_seconds", with_stress=True)
    ax.set_xlabel("wall seconds of the step loop")
    ax.set_ylabel("relative L1 error E")
    panel_letter(ax, "e", "fixed-width pulse, one marker per run")
    ax = axes[1, -1]
    groups = {}
    for r in pulses:
        groups.setdefault((r["kernel"], r["h_over_dx"], r["xi"], r["stress"], r["beta"]), []).append(r)
    for key, runs in groups.items():
        runs = sorted([r for r in runs if r["value"] is not None], key=lambda r: r["dx"])
        order = orders.get(key)
        ls = "-" if key[2] == 1.0 else "--"
        ax.plot([r["dx"] for r in runs], [r["value"] for r in runs], ls, marker=STRESS_MARKERS[key[3]] or ".",
                color=KERNEL_COLOURS[key[0]], ms=3, lw=0.8,
                label=f"{KERNEL_LABELS[key[0]]} {key[1]:g} xi{key[2]:g} {key[3]} b{key[4]:g}: p = "
                      + ("n/a" if order is None else f"{order:.2f}"))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Delta x$")
    ax.set_ylabel("relative L1 error E")
    if groups:
        ax.legend(fontsize=4.5, ncol=1, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    panel_letter(ax, "f", "convergence of the pulse, measured order p")
    fig.suptitle("What accuracy costs: open markers xi = 1, filled xi = 1/2, colour = kernel; "
                 "pulse: triangles artificial stress (pointing down: with the viscosity switch), diamonds riemann; "
                 "x = unstable (omega^2 < 0)", fontsize=8)
    save(fig, outputs)
