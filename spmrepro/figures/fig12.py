"""Fig 12: slow-mode c_s,num/c_s of the Morris formulation (eq 36) over the (kx, ky) plane (sec 6.2)."""
from . import kmap_panels, style


def plot(scans):
    style.require_kind(scans, ("map",), "fig12")
    return kmap_panels.plot(scans[0], "slow", "Slow mode, Morris formulation", panels=[0])
