"""Fig 4: fast-mode c_f,num/c_f over the (kx, ky) plane, (a) xi = 1, (b) xi = 1/2; Gaussian, beta = 0.1, h = 1.2 dx."""
from . import kmap_panels, style


def plot(scans):
    style.require_kind(scans, ("map",), "fig04")
    return kmap_panels.plot(scans[0], "fast", "Fast mode")
