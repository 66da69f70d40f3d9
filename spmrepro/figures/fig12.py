"""Fig 12: slow-mode c_s,num/c_s of the Morris formulation (eq 36) over the (kx, ky) plane (sec 6.2).

On the unperturbed lattice eq 36 is eq 20 at xi = 1 (docs/explanation/linear-derivation.md), so this is Fig 5a; the
figure says so, with the differences the data file measured against SPM_corr at xi = 1 on the same grid.
"""
from . import kmap_panels, style


def plot(scans):
    style.require_kind(scans, ("map",), "fig12")
    scan = scans[0]
    note = ""
    if "slow_ratio_vs_standard_xi1" in scan:
        note = (r"identical to Fig 5a (SPM$_{\rm corr}$, $\xi = 1$): over the map max $|\Delta\omega^2|/\max|\omega^2|$ = "
                f"{max(scan['slow_omega2_vs_standard_xi1'][0], scan['fast_omega2_vs_standard_xi1'][0]):.1e}, "
                r"max $|\Delta(c_{\rm s,num}/c_{\rm s})|$ = " f"{scan['slow_ratio_vs_standard_xi1'][0]:.1e}")
    return kmap_panels.plot(scan, "slow", "Slow mode, Morris formulation", panels=[0], note=note)
