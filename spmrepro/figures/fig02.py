"""Fig 2: slow-mode phase velocity versus theta at |k| = 1e-3 pi/dx, xi = 1, four kernels (sec 4.1.2)."""
from . import angle_panels, style


def plot(scans):
    style.require_kind(scans, ("angle",), "fig02")
    return angle_panels.plot(scans[0], "slow", "Slow mode")
