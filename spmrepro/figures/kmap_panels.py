"""Shared body of Figs 4, 5 and 12: c_num / c_exact(theta) over the (kx, ky) plane, one panel per xi.

Colour is the numerical phase velocity divided by the exact one at the same angle; cells where the
mode is unstable (omega^2 < 0) are gray, with a legend entry. The maximum of each panel is marked
with a white '+' and its value written in the corner (the off-centre peak of Figs 5a and 12).
"""
from __future__ import annotations

import matplotlib
import numpy as np

from . import style


def _edges(axis):
    step = axis[1] - axis[0]
    return np.concatenate([axis - step / 2, [axis[-1] + step / 2]])


def plot(scan, mode: str, title: str, panels=None):
    """Plot `mode` of a map scan; `panels` selects xi indices (default: all)."""
    panels = range(len(scan["xi"])) if panels is None else panels
    kx, ky = scan["kx"], scan["ky"]
    ratios = [np.where(scan[f"{mode}_stable"][i], scan[f"{mode}_ratio"][i], np.nan) for i in panels]
    finite = np.concatenate([r[np.isfinite(r)] for r in ratios])
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    fig, axes = style.figure(1, len(ratios))
    cmap = matplotlib.colormaps[style.MAP_CMAP].with_extremes(bad=style.UNSTABLE_COLOUR)
    for n, (i, ratio) in enumerate(zip(panels, ratios)):
        ax = axes[0, n]
        unstable = ~scan[f"{mode}_stable"][i]
        mesh = ax.pcolormesh(_edges(kx), _edges(ky), np.ma.masked_invalid(ratio).T, cmap=cmap,
                             vmin=vmin, vmax=vmax, shading="flat", rasterized=True)
        if np.isfinite(ratio).any():
            peak = np.unravel_index(np.nanargmax(ratio), ratio.shape)
            ax.plot(kx[peak[0]], ky[peak[1]], "+", color="w", ms=8, mew=1.5)
            k_peak = np.hypot(kx[peak[0]], ky[peak[1]])
            ax.text(0.03, 0.03, f"max {ratio[peak]:.2f} at $|k|\\Delta x/\\pi$ = {k_peak:.2f}",
                    transform=ax.transAxes, color="w", fontsize=7, va="bottom")
        ax.set_aspect("equal")
        ax.set_xlabel(style.K_LABEL_X)
        ax.set_ylabel(style.K_LABEL_Y)
        label = style.xi_text(scan["xi"][i]) if scan.spec.get("formulation", "standard") == "standard" else "Morris (eq 36)"
        if len(ratios) > 1:
            style.panel_letter(ax, "abcd"[n], label)
        else:
            ax.set_title(label, loc="left")
        if unstable.any():
            ax.legend(handles=[style.unstable_legend_handle(marker=False)], loc="upper right", fontsize=7)
        bar = fig.colorbar(mesh, ax=ax, shrink=0.85)
        bar.set_label(rf"$c_{{\rm {mode[0]},num}}/c_{{\rm {mode[0]}}}(\theta)$")
    spec = scan.spec
    fig.suptitle(f"{title}: {spec['kernel']} kernel, $\\beta = {spec['beta']:g}$, $h = {style.h_text(spec['h_over_dx'])}$")
    fig.tight_layout()
    return fig
