"""Fig 6: phase velocity versus |k| at theta = 0 (solid) and 0.05 (dashed), fast (blue) and slow (red),
(a) xi = 1 and (b) xi = 1/2 (sec 4.2); (c), (d) zoom on the mode exchange of (a), (b).

The exchange is where the two branches come closest (at theta = 0 they cross; at theta = 0.05 they
repel), refined with the solver (`exchange_k` of the data file) and marked by a dotted vertical line in
the zooms. A wide pale band under a curve marks the branch whose eigenvector has the larger projection on
k (the compressible one), so the band jumps from red to blue at the exchange. Gray dotted lines are the
exact long-wavelength speeds at theta = 0 (c_a and c). Unstable points are 'x' markers on the lower axis.
"""
from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from . import style

LINESTYLES = ("-", "--", ":", "-.")
ZOOM_HALF_WIDTH = 0.05   # |k| dx/pi either side of the exchange
ZOOM_GAPS = 3.0          # the zoom's half-height in units of the theta = 0.05 gap


def _curves(ax, scan, i, marks_unstable=True):
    k = scan["k"]
    unstable_seen = False
    for j in range(len(scan["theta"])):
        compressible_fast = scan["fast_projection"][i, j] >= scan["slow_projection"][i, j]
        for mode, band in (("fast", compressible_fast), ("slow", ~compressible_fast)):
            v = scan[f"{mode}_phase_velocity"][i, j]
            colour = style.MODE_COLOURS[mode]
            ax.plot(k, np.where(band, v, np.nan), color=colour, lw=6, alpha=0.15, solid_capstyle="butt")
            ax.plot(k, v, color=colour, ls=LINESTYLES[j % 4], lw=1.3)
            unstable = ~scan[f"{mode}_stable"][i, j]
            if marks_unstable and unstable.any():
                unstable_seen = True
                ax.plot(k[unstable], np.zeros(unstable.sum()), "x", color=colour, ms=4, clip_on=False)
    return unstable_seen


def _zoom(ax, scan, i):
    """Zoom on the exchange at the largest theta, with every theta's exchange marked."""
    k, jt = scan["k"], int(np.argmax(scan["theta"]))
    k_ex, gap = scan["exchange_k"][i, jt], scan["exchange_gap"][i, jt]
    if not np.isfinite(k_ex):  # the closest approach is at an end of the sampled |k| range
        k_ex, gap = k[int(np.nanargmin(scan["fast_phase_velocity"][i, jt] - scan["slow_phase_velocity"][i, jt]))], 0.1
    v_mid = 0.5 * (np.interp(k_ex, k, scan["fast_phase_velocity"][i, jt]) + np.interp(k_ex, k, scan["slow_phase_velocity"][i, jt]))
    half = ZOOM_GAPS * max(gap, 1e-3 * v_mid)
    # The window, rounded to what the eye can tell: the solver's values differ at ~1e-12 between machines
    # (BLAS kernels), and an unrounded window passes that into every tick position of the PDF.
    k_ex, v_mid, half = round(float(k_ex), 4), float(f"{v_mid:.4g}"), float(f"{half:.3g}")
    _curves(ax, scan, i, marks_unstable=False)
    lines = []
    for j, theta in enumerate(scan["theta"]):
        if np.isfinite(scan["exchange_k"][i, j]):
            ax.axvline(scan["exchange_k"][i, j], color="k", ls=":", lw=0.8)
        lines.append(rf"$\theta = {theta:g}$: {scan['exchange_k'][i, j]:.4f}")
    ax.set_xlim(k_ex - ZOOM_HALF_WIDTH, k_ex + ZOOM_HALF_WIDTH)
    ax.set_ylim(v_mid - half, v_mid + half)
    ax.text(0.03, 0.04, "exchange (closest approach)\n" + "\n".join(lines), transform=ax.transAxes, fontsize=7,
            va="bottom", bbox={"facecolor": "w", "edgecolor": "none", "alpha": 0.8})
    return k_ex, v_mid, half


def plot(scans):
    style.require_kind(scans, ("line",), "fig06")
    scan = scans[0]
    thetas, n = scan["theta"], len(scan["xi"])
    fig, axes = style.figure(2, n)
    any_unstable = False
    for i in range(n):
        ax, zoom = axes[0, i], axes[1, i]
        any_unstable |= _curves(ax, scan, i)
        for exact in (scan["fast_exact_phase_velocity"][i, 0, 0], scan["slow_exact_phase_velocity"][i, 0, 0]):
            ax.axhline(exact, color=style.EXACT_COLOUR, ls=":", lw=1)
        ax.set_xlim(0, 1)
        top = max(np.nanmax(scan["fast_phase_velocity"][i]), np.nanmax(scan["slow_phase_velocity"][i]))
        ax.set_ylim(0, float(f"{1.05 * top:.3g}"))  # matplotlib's 5 % margin, rounded (see _zoom)
        k_ex, v_mid, half = _zoom(zoom, scan, i)
        ax.add_patch(style.plt.Rectangle((k_ex - ZOOM_HALF_WIDTH, v_mid - half), 2 * ZOOM_HALF_WIDTH, 2 * half,
                                         fill=False, edgecolor="k", lw=0.8))
        label = style.xi_text(scan["xi"][i])
        style.panel_letter(ax, "ab"[i] if n == 2 else str(i), label)
        style.panel_letter(zoom, "cd"[i] if n == 2 else str(i), f"zoom on the box in ({'ab'[i] if n == 2 else i}), {label}")
        for a in (ax, zoom):
            a.set_xlabel(style.K_LABEL)
            a.set_ylabel(style.SPEED_LABEL)
    handles = [Line2D([], [], color=style.MODE_COLOURS["fast"], label="fast (larger $\\omega^2$)"),
               Line2D([], [], color=style.MODE_COLOURS["slow"], label="slow (smaller $\\omega^2$)")]
    handles += [Line2D([], [], color="k", ls=LINESTYLES[j % 4], label=rf"$\theta = {t:g}$") for j, t in enumerate(thetas)]
    handles += [Line2D([], [], color="k", lw=6, alpha=0.15, label="pale band: compressible branch (larger $|\\hat{k}\\cdot e|$)"),
                Line2D([], [], color=style.EXACT_COLOUR, ls=":", label=r"exact at $\theta=0$ ($c_a$, $c$)")]
    if any_unstable:
        handles.append(style.unstable_legend_handle())
    spec = scan.spec
    fig.suptitle(f"Dispersion relations: {spec['kernel']} kernel, $\\beta = {spec['beta']:g}$, $h = {style.h_text(spec['h_over_dx'])}$")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False)
    return fig
