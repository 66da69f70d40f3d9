"""`spmrepro draw SNAPSHOT.npz -o FILE.png`: a picture of one snapshot (snapshot.npz or snapshots/snapshot_*.npz).

Either the particles at their positions, coloured by a field, or (`--map`) the field's SPH interpolate
A(r) = sum_b m_b A_b / rho_b W(r - x_b, h_b) on a grid (at least one cell per mean particle spacing, up to four)
(physics §11.7; for rho the density sum_b m_b W, the map of the blast-wave figure). Magnitudes (speed, B) are
mapped as the magnitude of the interpolated vector.

Units are the scene's: lengths L (the box's), masses M (the density initial.density sets), times T (the
sound speed or pressure sets). B is Gaussian (B^2 / 8 pi is a pressure), psi Heaviside-Lorentz
(units of B / sqrt(4 pi) times a speed).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import click
import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Field:
    label: str        # the colour bar's text
    signed: bool      # takes both signs: a diverging colour map centred on 0
    components: str   # what to interpolate for --map: "value" (the field itself) or "vector" (|v| or |B|)


FIELDS = {
    "rho": Field(r"density $\rho$ [M L$^{-2}$]", False, "value"),
    "P": Field(r"pressure $P$ [M T$^{-2}$]", False, "value"),
    "u": Field(r"specific internal energy $u$ [L$^2$ T$^{-2}$]", False, "value"),
    "psi": Field(r"cleaning field $\psi$ [HL field $\times$ L T$^{-1}$]", True, "value"),
    "h": Field(r"smoothing length $h$ [L]", False, "value"),
    "vx": Field(r"velocity $v_x$ [L T$^{-1}$]", True, "value"),
    "vy": Field(r"velocity $v_y$ [L T$^{-1}$]", True, "value"),
    "speed": Field(r"speed $|\mathbf{v}|$ [L T$^{-1}$]", False, "vector"),
    "Bx": Field(r"field $B_x$ [Gaussian, M$^{1/2}$ T$^{-1}$]", True, "value"),
    "By": Field(r"field $B_y$ [Gaussian, M$^{1/2}$ T$^{-1}$]", True, "value"),
    "B": Field(r"field strength $|\mathbf{B}|$ [Gaussian, M$^{1/2}$ T$^{-1}$]", False, "vector"),
    "div_B_error": Field(r"divergence error $h|\nabla\cdot\mathbf{B}|/|\mathbf{B}|$", False, "value"),
}
MAP_CELLS = 256    # --map: cells along the box's longer axis, at most four per mean particle spacing
MAX_ASPECT = 4.0   # a box longer than this (x over y, or y over x) is drawn stretched, not to scale


def field_values(snap, name: str) -> np.ndarray:
    """Per-particle values of the field `name` (one of FIELDS); for speed and B the (N, 2) vector."""
    if name not in FIELDS:
        raise InputError(f"--field: {name!r} is not one of {', '.join(FIELDS)}")
    if name in ("vx", "vy"):
        return snap["v"][:, "xy".index(name[1])]
    if name in ("Bx", "By"):
        return snap["B"][:, "xy".index(name[1])]
    if name == "speed":
        return snap["v"]
    return snap[name]


def _magnitude(vectors: np.ndarray) -> np.ndarray:
    return np.hypot(vectors[:, 0], vectors[:, 1])


def _grid_shape(snap, length: np.ndarray) -> tuple[int, int]:
    """Cells about one mean particle spacing sqrt(area / N) wide, or finer (up to a quarter spacing) until the
    longer axis has MAP_CELLS of them."""
    spacing = math.sqrt(length[0] * length[1] / snap["m"].size)
    per_spacing = min(4, max(1, math.ceil(MAP_CELLS * spacing / max(length))))
    return tuple(max(1, int(round(per_spacing * L / spacing))) for L in length)


def field_map(snap, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grid x centres, grid y centres, A[i, j]) of the SPH-interpolated field `name`, i along x."""
    from .blast_wave import sph_map

    values = field_values(snap, name)
    shape = _grid_shape(snap, snap.box.length)
    if name == "rho":
        return sph_map(snap, None, shape)
    if FIELDS[name].components == "vector":
        gx, gy, a = sph_map(snap, values[:, 0], shape)
        _, _, b = sph_map(snap, values[:, 1], shape)
        return gx, gy, np.hypot(a, b)
    return sph_map(snap, values, shape)


def draw(snapshot, output, field: str = "rho", map: bool = False) -> Path:
    """Draw the snapshot file `snapshot` to `output` (.png, .pdf or .svg): its particles coloured by
    `field` (one of FIELDS), or with `map` the field's SPH interpolate on a grid. Returns the output path."""
    from .snapshot import load_snapshot
    from ..figures import style

    output = Path(output)
    if output.suffix not in (".png", ".pdf", ".svg"):
        raise InputError(f"--output: unsupported figure format {output.suffix!r} in {output} (use .png, .pdf or .svg)")
    if field not in FIELDS:
        raise InputError(f"--field: {field!r} is not one of {', '.join(FIELDS)}")
    snap = load_snapshot(snapshot)
    spec = FIELDS[field]
    box = snap.box
    lo, length = np.array(box.lo, float), box.length
    ratio = length[0] / length[1]
    to_scale = 1.0 / MAX_ASPECT <= ratio <= MAX_ASPECT
    shown = min(max(ratio, 1.0 / MAX_ASPECT), MAX_ASPECT)
    width = 6.0 if shown >= 1 else 3.0 + 3.0 * shown
    fig, ax = style.plt.subplots(figsize=(width + 1.4, max(2.0, width / shown)))
    extent = [lo[0], lo[0] + length[0], lo[1], lo[1] + length[1]]

    if map:
        gx, gy, values = field_map(snap, field)
        limits = _limits(values, spec.signed)
        image = ax.imshow(values.T, origin="lower", extent=extent, cmap=_cmap(spec), interpolation="nearest",
                          aspect="equal" if to_scale else "auto", **limits)
        how = f"SPH interpolate on {gx.size} x {gy.size} cells"
    else:
        values = field_values(snap, field)
        values = _magnitude(values) if values.ndim == 2 else values
        order = np.argsort(values) if not spec.signed else np.argsort(np.abs(values))  # extremes drawn on top
        x = np.mod(snap["x"] - lo, length) + lo
        limits = _limits(values, spec.signed)
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
        ax.set_aspect("equal" if to_scale else "auto")
        image = ax.scatter(x[order, 0], x[order, 1], c=values[order], s=_marker_area(fig, ax, snap, length),
                           cmap=_cmap(spec), linewidths=0, **limits)
        how = f"{snap['m'].size} particles"
    stretched = "" if to_scale else " (stretched)"
    ax.set_xlabel(r"$x$ [L]" + (stretched if ratio < 1 else ""))
    ax.set_ylabel(r"$y$ [L]" + (stretched if ratio > 1 else ""))
    ax.set_title(f"{snap.setting('name', Path(snap.path).parent.name)}: $t = {snap.t:.5g}$, step {snap.steps}, {how}")
    fig.colorbar(image, ax=ax, label=spec.label, shrink=0.9 if to_scale else 1.0)
    style.save(fig, [output])
    return output


def _cmap(spec: Field) -> str:
    return "RdBu_r" if spec.signed else "viridis"


def _limits(values: np.ndarray, signed: bool) -> dict:
    """Colour limits: symmetric about 0 for a signed field; a constant field gets a small range around itself."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return {}
    lo, hi = float(finite.min()), float(finite.max())
    if signed:
        top = max(abs(lo), abs(hi)) or 1.0
        return {"vmin": -top, "vmax": top}
    if hi - lo <= 1e-12 * max(abs(hi), 1e-300):
        pad = 0.5 * abs(hi) if hi else 1.0
        return {"vmin": lo - pad, "vmax": hi + pad}
    return {"vmin": lo, "vmax": hi}


def _marker_area(fig, ax, snap, length) -> float:
    """Marker area (points^2) of a dot about one mean particle spacing across, at the axes' drawn size."""
    fig.canvas.draw()
    box = ax.get_window_extent()
    points_per_length = min(box.width / length[0], box.height / length[1]) * 72.0 / fig.dpi
    spacing = math.sqrt(length[0] * length[1] / snap["m"].size)
    return max(1.0, (0.9 * spacing * points_per_length) ** 2)


@click.command("draw")
@click.argument("snapshot", metavar="SNAPSHOT.npz", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--output", "-o", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="Picture to write (.png, .pdf or .svg).")
@click.option("--field", default="rho", show_default=True, metavar="NAME",
              help=f"What to colour by: {', '.join(FIELDS)} (speed = |v|, B = |B|).")
@click.option("--map", "as_map", is_flag=True,
              help="Draw the field's SPH interpolate on a grid instead of the particles.")
def draw_command(snapshot, output, field, as_map):
    """Draw SNAPSHOT.npz (a run's snapshot.npz or snapshots/snapshot_<step>.npz): the particles coloured by a
    field, or with --map the field SPH-interpolated on a grid. Exit 2 on a bad field name or file."""
    try:
        written = draw(snapshot, output, field=field, map=as_map)
    except InputError as err:
        click.echo(f"spmrepro: error: {err}", err=True)
        raise SystemExit(2) from None
    click.echo(str(written))
