"""`spmrepro linear`: the dispersion solver at single wavevectors, for people and for other tools.

`linear point ... --json` prints one JSON object, `linear points REQUESTS.json --json` a JSON list in the
order of the requests. kx, ky (kz) are in units of pi/Delta x; units rho0 = 1, c = 1, B0 along x (physics §1).
On the square lattice with B0 along x (no `lattice`, `field` or `kz`) the square lattice's factorised solver
answers (`spmrepro.linear.dispersion`); with another lattice or field the general one
(`spmrepro.linear.general`), whose results also carry `lattice`, `kz` (3D) and `field`, and in 3D an
`alfven` mode.
"""
from __future__ import annotations

import json
import math
import sys
from collections import defaultdict

import click
import numpy as np

from ..errors import InputError
from .bravais import LATTICES
from .dispersion import FORMULATIONS, H_MODES, XI_FORMS, dispersion, validate_parameters
from .general import field_direction, lattice_dispersion, validate_lattice_parameters

NORM_CHOICES = ("sph", "dx2", "cell")  # dx2 and cell: m0/rho0 = dx^d, the volume per particle
REQUIRED_KEYS = ("kernel", "h_over_dx", "beta", "xi", "kx", "ky")
OPTIONAL_KEYS = {"formulation": "standard", "norm": "sph", "h_mode": "constant", "xi_form": "symmetric"}
LATTICE_KEYS = {"lattice": "square", "kz": None, "field": None}
GROUP_KEYS = ("kernel", "h_over_dx", "beta", "xi", *OPTIONAL_KEYS, "lattice", "field")


def _finite_or_none(value):
    value = float(value)
    return value if math.isfinite(value) else None


def _mode_record(mode, i):
    return {
        "omega2": float(mode.omega2[i]),
        "phase_velocity": _finite_or_none(mode.phase_velocity[i]),
        "exact_phase_velocity": float(mode.exact_phase_velocity[i]),
        "ratio": _finite_or_none(mode.ratio[i]),
        "stable": bool(mode.stable[i]),
        "compressible": bool(mode.compressible[i]),
    }


def _parse_field(value, where):
    """A field direction from a list of numbers or a string "x,y[,z]"; InputError naming `field` otherwise."""
    if isinstance(value, str):
        try:
            value = [float(part) for part in value.split(",")]
        except ValueError:
            raise InputError(f"{where}field: expected comma-separated numbers such as 1,0,0, got {value!r}") from None
    if not isinstance(value, (list, tuple)) or any(isinstance(v, bool) or not isinstance(v, (int, float))
                                                    for v in value):
        raise InputError(f"{where}field: expected a list of numbers, got {value!r}")
    return tuple(float(v) for v in value)


def _is_general(req):
    return req["lattice"] != "square" or req["field"] is not None or req["kz"] is not None


def _checked_request(raw, where):
    """A request dict with defaults filled in, or an InputError naming `where` and the bad key."""
    if not isinstance(raw, dict):
        raise InputError(f"{where}: expected an object with keys {', '.join(REQUIRED_KEYS)}, got {raw!r}")
    missing = [key for key in REQUIRED_KEYS if key not in raw]
    if missing:
        raise InputError(f"{where}: missing key {missing[0]!r}")
    unknown = sorted(set(raw) - set(REQUIRED_KEYS) - set(OPTIONAL_KEYS) - set(LATTICE_KEYS))
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r}")
    req = {**OPTIONAL_KEYS, **LATTICE_KEYS, **raw}
    req.update({key: default for key, default in LATTICE_KEYS.items() if req[key] is None})
    numbers = ["h_over_dx", "beta", "xi", "kx", "ky"] + (["kz"] if req["kz"] is not None else [])
    for key in numbers:
        if isinstance(req[key], bool) or not isinstance(req[key], (int, float)):
            raise InputError(f"{where}: {key} must be a number, got {req[key]!r}")
    for key in ("kernel", "formulation", "norm", "h_mode", "xi_form", "lattice"):
        if not isinstance(req[key], str):
            raise InputError(f"{where}: {key} must be a string, got {req[key]!r}")
    prefix = "" if where == "options" else f"{where}: "
    if req["lattice"] not in LATTICES:
        raise InputError(f"{prefix}lattice: unknown lattice {req['lattice']!r} (choose from {', '.join(LATTICES)})")
    if req["norm"] not in NORM_CHOICES:
        raise InputError(f"{prefix}norm: unknown normalisation {req['norm']!r} (choose from {', '.join(NORM_CHOICES)})")
    if req["field"] is not None:
        req["field"] = _parse_field(req["field"], prefix)
    lattice = LATTICES[req["lattice"]]
    try:
        if _is_general(req):
            if lattice.dim == 2 and req["kz"] is not None:
                raise InputError(f"kz: the {lattice.name} lattice is two-dimensional; give kx, ky only")
            req["norm"] = "cell" if req["norm"] == "dx2" else req["norm"]
            k = [req["kx"], req["ky"]] + ([float(req["kz"] or 0.0)] if lattice.dim == 3 else [])
            validate_lattice_parameters(lattice, req["kernel"], req["h_over_dx"], req["beta"], req["xi"], k,
                                        req["formulation"], req["norm"], req["h_mode"], req["xi_form"])
            field_direction(req["field"], lattice.dim)
            if lattice.dim == 3:
                req["kz"] = float(req["kz"] or 0.0)
        else:
            req["norm"] = "dx2" if req["norm"] == "cell" else req["norm"]
            validate_parameters(req["kernel"], req["h_over_dx"], req["beta"], req["xi"], req["kx"], req["ky"],
                                req["formulation"], req["norm"], req["h_mode"], req["xi_form"])
    except InputError as err:
        raise InputError(f"{prefix}{err}") from None
    if req["kx"] == 0 and req["ky"] == 0 and not req["kz"]:
        raise InputError(f"{prefix}kx, ky: k = 0 has no phase velocity; give |k| > 0")
    return req


def _solve_group(params, members, requests):
    """One vectorised solve for the requests `members` that share `params`: (result, mode names)."""
    kx = np.array([requests[i]["kx"] for i in members], dtype=float)
    ky = np.array([requests[i]["ky"] for i in members], dtype=float)
    options = dict(formulation=params["formulation"], norm=params["norm"], h_mode=params["h_mode"],
                   xi_form=params["xi_form"])
    if not _is_general({**params, "kz": requests[members[0]]["kz"]}):
        res = dispersion(params["kernel"], params["h_over_dx"], params["beta"], params["xi"], kx, ky, **options)
        return res, ("fast", "slow")
    lattice = LATTICES[params["lattice"]]
    k = [kx, ky] + ([np.array([requests[i]["kz"] for i in members], dtype=float)] if lattice.dim == 3 else [])
    res = lattice_dispersion(lattice, params["kernel"], params["h_over_dx"], params["beta"], params["xi"],
                             np.stack(k, axis=-1), field=params["field"], **options)
    return res, tuple(res.modes)


def solve_requests(requests):
    """Results for a list of checked requests, in order; one vectorised solve per parameter set."""
    groups = defaultdict(list)
    for i, req in enumerate(requests):
        groups[tuple(req[name] for name in GROUP_KEYS) + (req["kz"] is not None,)].append(i)
    results = [None] * len(requests)
    for key, members in groups.items():
        params = dict(zip(GROUP_KEYS, key))
        res, names = _solve_group(params, members, requests)
        general = hasattr(res, "lattice")
        for j, i in enumerate(members):
            req = requests[i]
            record = {
                "kernel": params["kernel"], "h_over_dx": params["h_over_dx"], "beta": params["beta"],
                "xi": params["xi"], "kx": req["kx"], "ky": req["ky"], "formulation": params["formulation"],
                "norm": params["norm"], "h_mode": params["h_mode"], "xi_form": params["xi_form"],
            }
            if general:
                record.update(lattice=res.lattice, field=[float(v) for v in res.field])
                if req["kz"] is not None:
                    record["kz"] = req["kz"]
            record["modes"] = {name: _mode_record(getattr(res, name), j) for name in names}
            results[i] = record
    return results


def _print_table(results):
    for res in results:
        h_mode = "" if res["h_mode"] == "constant" else f", variable h, xi_form={res['xi_form']}"
        k = ", ".join(str(res[key]) for key in ("kx", "ky", "kz") if key in res)
        where = "" if "lattice" not in res else f"{res['lattice']} lattice, B0 along ({', '.join(f'{v:.6g}' for v in res['field'])}), "
        click.echo(f"{where}{res['kernel']} h/dx={res['h_over_dx']} beta={res['beta']} xi={res['xi']} "
                   f"k=({k}) pi/dx [{res['formulation']}, norm={res['norm']}{h_mode}]")
        width = max(len(name) for name in res["modes"])
        for name, mode in res["modes"].items():
            vel = "unstable" if mode["phase_velocity"] is None else f"{mode['phase_velocity']:.6g}"
            ratio = "-" if mode["ratio"] is None else f"{mode['ratio']:.6g}"
            kind = "compressible" if mode["compressible"] else "incompressible"
            click.echo(f"  {name:{width}s} omega^2={mode['omega2']:.6g}  v={vel}  exact={mode['exact_phase_velocity']:.6g}"
                       f"  ratio={ratio}  {kind}")


@click.group()
def linear():
    """Linear dispersion analysis on a square lattice (paper eqs 19-24, 36) or another Bravais lattice."""


@linear.command()
@click.option("--kernel", required=True, help="gaussian, truncated-gaussian, cubic, quintic, wendland-c2 or wendland-c4.")
@click.option("--h-over-dx", "h_over_dx", type=float, required=True, help="Smoothing length h/dx (> 0).")
@click.option("--beta", type=float, required=True, help="Plasma beta 8 pi P0/B0^2 (> 0).")
@click.option("--xi", type=float, required=True, help="Size of the divergence correction, 0 <= xi <= 1.")
@click.option("--kx", type=float, required=True,
              help="k_x in units of pi/dx; |kx| <= 1 on the square lattice with B0 along x.")
@click.option("--ky", type=float, required=True,
              help="k_y in units of pi/dx; |ky| <= 1 on the square lattice with B0 along x.")
@click.option("--kz", type=float, default=None, help="k_z in units of pi/dx (3D lattices; default 0).")
@click.option("--lattice", type=click.Choice(list(LATTICES)), default="square", show_default=True,
              help="The particles' Bravais lattice, one particle per dx^d (docs/explanation/lattices.md).")
@click.option("--field", default=None, metavar="X,Y[,Z]",
              help="Direction of B0, normalised (default: along x).")
@click.option("--formulation", type=click.Choice(FORMULATIONS), default="standard", show_default=True,
              help="The matrix of eq 20 (standard SPMHD and GSPM) or of eq 36 (Morris).")
@click.option("--norm", type=click.Choice(NORM_CHOICES), default="sph", show_default=True,
              help="m0/rho0 = 1/sum W (sph) or the volume per particle dx^d (dx2 and cell alike).")
@click.option("--h-mode", "h_mode", type=click.Choice(H_MODES), default="constant", show_default=True,
              help="Smoothing length fixed (the paper's analysis) or h = h_fact (m/rho)^(1/2) with the grad-h "
                   "factors (the engine's variable_h); --h-over-dx is then the unperturbed lattice's h.")
@click.option("--xi-form", "xi_form", type=click.Choice(XI_FORMS), default="symmetric", show_default=True,
              help="With variable h: the B_b part of the xi term with grad W(h_b) (symmetric) or grad W(h_a) "
                   "(paper, eq 7 as printed), as the engine's physics.xi_form.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def point(as_json, **options):
    """Every mode at one wavevector (fast and slow; in 3D also the Alfven-like one)."""
    result = solve_requests([_checked_request(options, "options")])[0]
    if as_json:
        click.echo(json.dumps(result))
    else:
        _print_table([result])


@linear.command(short_help="Every mode at many wavevectors from a JSON file, in one process.")
@click.argument("requests_path", metavar="REQUESTS.json")
@click.option("--json", "as_json", is_flag=True, help="Print the JSON list of results.")
def points(requests_path, as_json):
    """Every mode at many wavevectors, in one process.

    REQUESTS.json holds a JSON list of objects with the keys of `linear point` (kernel, h_over_dx, beta,
    xi, kx, ky and optionally formulation, norm, h_mode, xi_form, lattice, kz and field, a list of numbers);
    `-` reads the list from stdin."""
    label = "stdin" if requests_path == "-" else requests_path
    try:
        if requests_path == "-":
            raw = json.load(sys.stdin)
        else:
            with open(requests_path, encoding="utf-8") as handle:
                raw = json.load(handle)
    except FileNotFoundError:
        raise InputError(f"REQUESTS.json: file not found: {requests_path}") from None
    except IsADirectoryError:
        raise InputError(f"REQUESTS.json: {requests_path} is a directory") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"REQUESTS.json: {label} is not valid JSON ({err})") from None
    if not isinstance(raw, list):
        raise InputError(f"REQUESTS.json: {label} must hold a JSON list of objects, got {type(raw).__name__}")
    results = solve_requests([_checked_request(item, f"requests[{i}]") for i, item in enumerate(raw)])
    if as_json:
        click.echo(json.dumps(results))
    else:
        _print_table(results)
