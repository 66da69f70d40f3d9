"""Shared body of Figs 1-3: phase velocity versus theta at |k| = 1e-3 pi/dx, four (beta, h) panels.

Each panel shows every kernel's numerical phase velocity (paper's colours) over the exact
magnetosonic speed (eq 31 with its factor 1/2 restored) in gray. The slow-mode axis starts at 0;
the fast-mode axis zooms on the curves (they span c_a to sqrt(c^2 + c_a^2)). Unstable angles (omega^2 < 0) are
drawn as 'x' markers on the lower axis edge in the kernel's colour, with a legend entry.
"""
from __future__ import annotations

import numpy as np

from . import style


def plot(scan, mode: str, title: str):
    theta = scan["theta"]
    kernels = scan.spec["kernels"]
    npanel = len(scan.spec["panels"])
    ncols = 2 if npanel > 1 else 1
    nrows = int(np.ceil(npanel / ncols))
    fig, axes = style.figure(nrows, ncols)
    for p, ax in enumerate(axes.flat):
        if p >= npanel:
            ax.set_visible(False)
            continue
        beta, h = scan["beta"][p], scan["h_over_dx"][p]
        exact = scan[f"{mode}_exact_phase_velocity"][p, 0]
        ax.plot(theta, exact, color=style.EXACT_COLOUR, lw=3.0, alpha=0.8, label="exact", zorder=1)
        any_unstable = False
        for q, kernel in enumerate(kernels):
            colour = style.KERNEL_COLOURS[kernel]
            ax.plot(theta, scan[f"{mode}_phase_velocity"][p, q], color=colour, lw=1.2,
                    label=style.KERNEL_LABELS[kernel], zorder=2)
            unstable = ~scan[f"{mode}_stable"][p, q]
            if unstable.any():
                any_unstable = True
                # one row of markers per kernel just above the lower axis, so kernels do not hide each other
                ax.plot(theta[unstable], np.full(unstable.sum(), 0.015 + 0.03 * q), "x", color=colour, ms=3.5,
                        mew=0.9, clip_on=False, zorder=3, transform=ax.get_xaxis_transform())
        ax.set_xlim(0, np.pi / 2)
        ax.set_xticks([0, np.pi / 8, np.pi / 4, 3 * np.pi / 8, np.pi / 2],
                      ["0", r"$\pi/8$", r"$\pi/4$", r"$3\pi/8$", r"$\pi/2$"])
        if mode == "slow":
            ax.set_ylim(bottom=0)
        else:
            ax.margins(y=0.15)
        ax.set_xlabel(style.THETA_LABEL)
        ax.set_ylabel(style.SPEED_LABEL)
        style.panel_letter(ax, "abcd"[p] if p < 4 else str(p), rf"$\beta = {beta:g}$, $h = {style.h_text(h)}$")
        handles, _ = ax.get_legend_handles_labels()
        if any_unstable:
            handles.append(style.unstable_legend_handle())
        ax.legend(handles=handles, loc="best", frameon=False)
    fig.suptitle(f"{title}, {style.xi_text(scan.spec['xi'])}, $|\\mathbf{{k}}| = {scan.spec['k']:g}\\,\\pi/\\Delta x$")
    fig.tight_layout()
    return fig
