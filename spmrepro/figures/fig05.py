"""Fig 5: slow-mode c_s,num/c_s over the (kx, ky) plane, (a) xi = 1, (b) xi = 1/2; Gaussian, beta = 0.1, h = 1.2 dx."""
from . import kmap_panels, style


def plot(scans):
    style.require_kind(scans, ("map",), "fig05")
    return kmap_panels.plot(scans[0], "slow", "Slow mode")
