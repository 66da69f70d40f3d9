"""The Fig 5 and Fig 6 analogues per lattice (docs/explanation/lattices.md): one row per lattice (square,
hexagonal; sc, bcc, fcc on the plane k_z = 0), B0 along x, Fig 5's parameters.

Columns 1-2: the slow mode's c_s,num/c_s(theta) over the plane for each xi (Fig 5a, 5b), on one colour scale
per row (up to its CLIP percentile), gray where unstable, white outside the first Brillouin zone, whose
boundary is the black line. The square row is Fig 5 itself, on the same nodes.
Columns 3-4: phase velocities along B0 (solid) and at theta = 0.05 (dashed) from B0 in that plane, up to the
zone boundary along x, fast blue, slow red, in 3D the Alfven-like branch green (Fig 6a, 6b); gray dotted the
exact c_a and c; 'x' on the lower axis where a branch is unstable.
"""
from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.lines import Line2D

from ..errors import InputError
from . import style

LINESTYLES = ("-", "--", ":", "-.")
CLIP = 99.5  # percentile of a row's ratios at the top of its colour bar: near theta = pi/2 the exact slow
# speed goes to 0 and a few cells beside the k_y axis reach several times the rest (brighter: the bar's arrow)
BRANCHES = (("fast", style.MODE_COLOURS["fast"]), ("slow", style.MODE_COLOURS["slow"]), ("alfven", "tab:green"))


def _edges(axis):
    step = axis[1] - axis[0]
    return np.concatenate([axis - step / 2, [axis[-1] + step / 2]])


def plot(scans):
    scan = scans[0]
    if scan.name != "lattices":
        raise InputError(f"data: the lattices figure needs the lattices data file, not {scan.name!r}")
    maps = scan.spec["maps"]
    names, xis = maps["lattices"], maps["xi"]
    cmap = matplotlib.colormaps[style.MAP_CMAP].with_extremes(bad=style.UNSTABLE_COLOUR)
    fig, axes = style.figure(len(names), 2 * len(xis), layout="constrained")
    ca = np.sqrt(2.0 / maps["beta"])
    any_unstable = False
    for row, name in enumerate(names):
        axis, inside = scan[f"map_{name}_axis"], scan[f"map_{name}_inside"]
        ratio = np.where(scan[f"map_{name}_stable"], scan[f"map_{name}_ratio"], np.nan)
        finite = ratio[np.isfinite(ratio)]
        vmin, vmax = (float(finite.min()), float(np.percentile(finite, CLIP))) if finite.size else (0.0, 1.0)
        for col, xi in enumerate(xis):
            ax = axes[row, col]
            shown = np.where(inside, ratio[col], np.nan)
            masked = np.ma.masked_invalid(shown)
            unstable = inside & ~scan[f"map_{name}_stable"][col]
            mesh = ax.pcolormesh(_edges(axis), _edges(axis), masked.T, cmap=cmap, vmin=vmin, vmax=vmax,
                                 shading="flat", rasterized=True)
            outside = np.ma.masked_where(inside, np.ones_like(shown))
            ax.pcolormesh(_edges(axis), _edges(axis), outside.T, cmap=matplotlib.colors.ListedColormap(["white"]),
                          shading="flat", rasterized=True)
            ax.contour(axis, axis, inside.T.astype(float), levels=[0.5], colors="k", linewidths=0.8)
            ax.set_aspect("equal")
            ax.set_xlabel(style.K_LABEL_X)
            ax.set_ylabel(style.K_LABEL_Y)
            note = f"\nunstable (gray): {100 * unstable.sum() / inside.sum():.1f} % of the cells" if unstable.any() else ""
            ax.set_title(f"{name}, slow mode, {style.xi_text(xi)}{note}", fontsize=8)
            if col == len(xis) - 1:
                bar = fig.colorbar(mesh, ax=axes[row, : len(xis)].tolist(), shrink=0.85, extend="max")
                bar.set_label(r"$c_{\rm s,num}/c_{\rm s}(\theta)$", fontsize=8)
        k = scan[f"line_{name}_k"]
        velocity = scan[f"line_{name}_velocity"]  # (xi, theta, branch, k)
        for col, xi in enumerate(xis):
            ax = axes[row, len(xis) + col]
            for j in range(velocity.shape[1]):
                for b, (branch, colour) in enumerate(BRANCHES):
                    v = velocity[col, j, b]
                    if np.isnan(v).all() and branch == "alfven":
                        continue
                    ax.plot(k, v, color=colour, ls=LINESTYLES[j % 4], lw=1.2)
                    bad = np.isnan(v)
                    if j == 0 and bad.any() and not (branch == "alfven" and np.isnan(v).all()):
                        any_unstable = True
                        ax.plot(k[bad], np.zeros(bad.sum()), "x", color=colour, ms=3, clip_on=False)
            for exact in (ca, 1.0):
                ax.axhline(exact, color=style.EXACT_COLOUR, ls=":", lw=1)
            top = np.nanmax(velocity[col])
            ax.set_xlim(0, float(k[-1]))
            ax.set_ylim(0, float(f"{1.05 * max(top, ca):.3g}"))
            ax.set_xlabel(r"$k_x \Delta x/\pi$ (up to the zone boundary)")
            ax.set_ylabel(style.SPEED_LABEL)
            ax.set_title(f"{name}, along $\\mathbf{{B}}_0$, {style.xi_text(xi)}", fontsize=8)
    handles = [Line2D([], [], color=c, label={"fast": "fast", "slow": "slow", "alfven": "Alfven-like (3D)"}[b])
               for b, c in BRANCHES]
    handles += [Line2D([], [], color="k", ls=LINESTYLES[j % 4], label=rf"$\theta = {t:g}$")
                for j, t in enumerate(maps["theta"])]
    handles += [Line2D([], [], color=style.EXACT_COLOUR, ls=":", label=r"exact $c_a$, $c$"),
                Line2D([], [], color="k", lw=0.8, label="first Brillouin zone (maps)"),
                style.unstable_legend_handle(marker=False)]
    if any_unstable:
        handles.append(style.unstable_legend_handle())
    fig.suptitle(f"Fig 5 and Fig 6 per lattice: {maps['kernel']} kernel, $\\beta = {maps['beta']:g}$, "
                 f"$h = {style.h_text(maps['h_over_dx'])}$, $\\mathbf{{B}}_0$ along $x$ (3D: the plane $k_z = 0$)")
    fig.legend(handles=handles, loc="outside lower center", ncol=4, frameon=False)
    return fig
