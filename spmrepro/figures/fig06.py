"""Fig 6: phase velocity versus |k| at theta = 0 (solid) and 0.05 (dashed), fast (blue) and slow (red),
(a) xi = 1 and (b) xi = 1/2 (sec 4.2).

A wide pale band under a curve marks where that branch's eigenvector is compressible (displacement
mostly along k), which shows the mode exchange near |k| dx/pi ~ 0.4. Gray dotted lines are the exact
long-wavelength speeds at theta = 0 (c_a and c). Unstable points are 'x' markers on the lower axis.
"""
from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from . import style

LINESTYLES = ("-", "--", ":", "-.")


def plot(scans):
    style.require_kind(scans, ("line",), "fig06")
    scan = scans[0]
    k, thetas = scan["k"], scan["theta"]
    fig, axes = style.figure(1, len(scan["xi"]))
    any_unstable = False
    for i, ax in enumerate(axes.flat):
        for j, theta in enumerate(thetas):
            for mode in ("fast", "slow"):
                v = scan[f"{mode}_phase_velocity"][i, j]
                colour = style.MODE_COLOURS[mode]
                comp = scan[f"{mode}_compressible"][i, j]
                ax.plot(k, np.where(comp, v, np.nan), color=colour, lw=6, alpha=0.15, solid_capstyle="butt")
                ax.plot(k, v, color=colour, ls=LINESTYLES[j % 4], lw=1.3)
                unstable = ~scan[f"{mode}_stable"][i, j]
                if unstable.any():
                    any_unstable = True
                    ax.plot(k[unstable], np.zeros(unstable.sum()), "x", color=colour, ms=4, clip_on=False)
        for exact in (scan["fast_exact_phase_velocity"][i, 0, 0], scan["slow_exact_phase_velocity"][i, 0, 0]):
            ax.axhline(exact, color=style.EXACT_COLOUR, ls=":", lw=1)
        ax.set_xlim(0, 1)
        ax.set_ylim(bottom=0)
        ax.set_xlabel(style.K_LABEL)
        ax.set_ylabel(style.SPEED_LABEL)
        style.panel_letter(ax, "ab"[i] if i < 2 else str(i), style.xi_text(scan["xi"][i]))
    handles = [Line2D([], [], color=style.MODE_COLOURS["fast"], label="fast (larger $\\omega^2$)"),
               Line2D([], [], color=style.MODE_COLOURS["slow"], label="slow (smaller $\\omega^2$)")]
    handles += [Line2D([], [], color="k", ls=LINESTYLES[j % 4], label=rf"$\theta = {t:g}$") for j, t in enumerate(thetas)]
    handles += [Line2D([], [], color="k", lw=6, alpha=0.15, label="pale band: compressible eigenvector"),
                Line2D([], [], color=style.EXACT_COLOUR, ls=":", label=r"exact at $\theta=0$ ($c_a$, $c$)")]
    if any_unstable:
        handles.append(style.unstable_legend_handle())
    spec = scan.spec
    fig.suptitle(f"Dispersion relations: {spec['kernel']} kernel, $\\beta = {spec['beta']:g}$, $h = {style.h_text(spec['h_over_dx'])}$")
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False)
    return fig
