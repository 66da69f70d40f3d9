"""Fig 7: maximum phase velocity of the compressible mode over |k| at theta = 0, xi = 1, versus beta,
with c_a/2 = 1/sqrt(2 beta) dashed (sec 4.2). The sound speed c = 1 is dotted for reference."""
from __future__ import annotations

import numpy as np

from . import style


def plot(scans):
    style.require_kind(scans, ("beta",), "fig07")
    scan = scans[0]
    beta = scan["beta"]
    fig, axes = style.figure(1, 1)
    ax = axes[0, 0]
    ax.loglog(beta, scan["max_compressible_phase_velocity"], "o-", color="k", ms=3, lw=1.2,
              label="max over $|\\mathbf{k}|$ of compressible mode")
    ax.loglog(beta, scan["alfven_speed"] / 2, "--", color="tab:red", lw=1.2, label=r"$c_a/2$")
    ax.axhline(1.0, color=style.EXACT_COLOUR, ls=":", lw=1, label=r"sound speed $c$")
    missing = ~np.isfinite(scan["max_compressible_phase_velocity"])
    if missing.any():
        ax.plot(beta[missing], np.full(missing.sum(), ax.get_ylim()[0]), "x", color="k", clip_on=False,
                label="no stable compressible mode")
    ax.set_xlabel(r"plasma $\beta = 8\pi P_0/B_0^2$")
    ax.set_ylabel(r"max phase velocity [$c$]")
    spec = scan.spec
    ax.set_title(f"{spec['kernel']}, $h = {style.h_text(spec['h_over_dx'])}$, {style.xi_text(spec['xi'])}, $\\theta = {spec['theta']:g}$")
    ax.legend(frameon=False)
    fig.tight_layout()
    return fig
