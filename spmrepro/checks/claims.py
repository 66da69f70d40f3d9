"""The paper-claims table: one row per quantitative statement of paper sections 3, 4 and 6.2.

Each row holds the paper's statement, the paper's value, our numbers (measured from the pipeline's
data files, never recomputed), the tolerance that decides, and the verdict `agrees` / `disagrees`.
The tolerances translate the paper's words once, before looking at our numbers:
  "within 1 %" -> 1 %;  "almost identical" -> 0.5 %;  "correct" -> 5 %;  "significantly" -> > 10 %;
  "~ X" -> X +- 10 % for a value, +- 0.1 for |k| dx/pi;  "monotonically" -> no rise above 1e-3.
Erratum rows (verdict `erratum`) come from `spmrepro.linear.errata.ERRATA`.

How a row is made (and how to add one, e.g. for the particle experiments of Figs 8-11):

    row("fig9b-density", "5.2 / Fig 9b", "<the paper's statement>", "<the paper's value>",
        "xi = {xi:g}: max |rho/rho_exact - 1| = {err:.2f} %", {"xi": 0.5, "err": 100 * err},
        "2 %", err <= 0.02)

`ours` is a `str.format` template and `values` the mapping it is filled from: every number the text
states is a field `{name:spec}` of `values`, so the text and the machine-readable numbers cannot
disagree. Values are floats in the units the text shows (percent where the text says %); names are
identifiers (no dots). A word that is not a number (a kernel name W_4, omega^2, c_a/2, a reference Fig 6a or eq 36) is fine; a
literal number typed into the template is not (tests/test_checks.py checks every number of every
`ours` against its `values`). Erratum rows carry no measured numbers (`values` is empty; their `ours`
is the corrected equation).
"""
from __future__ import annotations

import json

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from ..config import atomic_path
from ..errors import InputError

JOBS = ("angle_xi1", "angle_xi_half", "map_standard", "map_morris", "lines", "beta_scan", "stability")
SHORT = {"gaussian": "W_G", "truncated-gaussian": "W_tG", "cubic": "W_4", "quintic": "W_6"}
SMOOTH = ("gaussian", "truncated-gaussian", "quintic")
MONOTONE_TOL = 1e-3
IDENTITY_TOL = 1e-12  # an algebraic identity evaluated by two different sums: round-off only


def row(rid, section, statement, paper, ours, values, tolerance, ok):
    """One claim; `ours` is formatted from `values` (see the module docstring)."""
    values = {name: float(v) for name, v in values.items()}
    return {"id": rid, "section": section, "statement": statement, "paper": paper, "ours": ours.format(**values),
            "values": values, "tolerance": tolerance, "verdict": "agrees" if ok else "disagrees"}


def key(*parts) -> str:
    """A value name from parts: 'err', 'W_G', 0.1 -> 'err_W_G_0p1' (a format field name may hold no dot)."""
    return "_".join(f"{p:g}" if isinstance(p, (int, float, np.floating)) else str(p) for p in parts) \
        .replace(".", "p").replace("-", "m")


def _kernel_percents(errs, prefix):
    """Template and values for 'W_G 0.79 %, W_4 unstable, ...' (errors as fractions -> percent)."""
    parts, values = [], {}
    for kernel, e in errs.items():
        name = SHORT.get(kernel, kernel)
        if np.isfinite(e):
            field = key(prefix, name)
            parts.append(f"{name} {{{field}:.2f}} %")
            values[field] = 100 * e
        else:
            parts.append(f"{name} unstable")
    return ", ".join(parts), values


# -- angle scans (Figs 1-3) ---------------------------------------------------------------------------

def _panel(scan, beta, h):
    for p, (b, hh) in enumerate(zip(scan["beta"], scan["h_over_dx"])):
        if np.isclose(b, beta) and np.isclose(hh, h):
            return p
    raise InputError(f"data: {scan.name} has no panel beta = {beta}, h = {h}")


def _max_error(scan, mode, beta, h, kernel):
    """max over theta of |c_num/c - 1| where stable and c > 0; inf if the mode is unstable anywhere."""
    p, q = _panel(scan, beta, h), scan.spec["kernels"].index(kernel)
    if not scan[f"{mode}_stable"][p, q].all():
        return np.inf
    ratio = scan[f"{mode}_ratio"][p, q]
    return float(np.nanmax(np.abs(ratio - 1.0)))


def fast_mode_claims(a1, a2):
    rows = []
    kernels = a1.spec["kernels"]
    e_h1 = {k: max(_max_error(a1, "fast", b, 1.0, k) for b in (0.1, 0.01)) for k in kernels}
    text, values = _kernel_percents(e_h1, "err")
    rows.append(row("fast-h1-within-1pc", "4.1.1 / Fig 1",
                    "For h = dx all kernels reproduce the exact fast-mode speed within 1 %",
                    "< 1 % for every kernel", "max over theta and beta = {beta_a:g}, {beta_b:g}: " + text,
                    {"beta_a": 0.1, "beta_b": 0.01, **values}, "1 %", all(e <= 0.01 for e in e_h1.values())))
    worst = max(e_h1, key=e_h1.get)
    rows.append(row("fast-h1-gaussian-worst", "4.1.1 / Fig 1",
                    "At h = dx the Gaussian kernel gives slightly worse fast-mode results than the others",
                    "W_G has the largest error", f"largest error: {SHORT.get(worst, worst)} ({{err:.2f}} %)",
                    {"err": 100 * e_h1[worst]}, "W_G must have the largest max error", worst == "gaussian"))
    e_h12 = {k: max(_max_error(a1, "fast", b, 1.2, k) for b in (0.1, 0.01)) for k in kernels}
    rows.append(row("fast-h12-gaussian-exact", "4.1.1 / Fig 1",
                    "For h = 1.2 dx the Gaussian results are almost identical to the exact solution",
                    "~ 0", "W_G max error {err:.2f} %", {"err": 100 * e_h12["gaussian"]}, "0.5 %",
                    e_h12["gaussian"] <= 0.005))
    worst = max(e_h12, key=e_h12.get)
    text, values = _kernel_percents(e_h12, "err")
    rows.append(row("fast-h12-cubic-worst", "4.1.1 / Fig 1",
                    "For h = 1.2 dx only W_4 suffers from relatively large fast-mode errors",
                    "W_4 has the largest error", "max over theta and beta: " + text, values,
                    "W_4 must have the largest max error", worst == "cubic"))
    diff = 0.0
    for p in range(len(a1["beta"])):
        p2 = _panel(a2, a1["beta"][p], a1["h_over_dx"][p])
        v1, v2 = a1["fast_phase_velocity"][p], a2["fast_phase_velocity"][p2]
        diff = max(diff, float(np.nanmax(np.abs(v1 - v2) / a1["fast_exact_phase_velocity"][p])))
    rows.append(row("fast-xi-independent", "4.1.1 / Fig 1 caption",
                    "Fast-mode results with xi = 1 and xi = 1/2 are almost identical", "almost identical",
                    "max |c_f(xi = {xi_a:g}) - c_f(xi = {xi_b:g})| / c_f = {diff:.2f} % (all panels, kernels, angles)",
                    {"xi_a": 1.0, "xi_b": 0.5, "diff": 100 * diff}, "0.5 %", diff <= 0.005))
    return rows


def _slow_error(scan, beta, h, kernel):
    """|c_s,num/c_s - 1| at theta = 0 (the sound wave along B0, eq 33); inf if unstable there."""
    p, q = _panel(scan, beta, h), scan.spec["kernels"].index(kernel)
    j = int(np.argmin(scan["theta"]))
    return float(abs(scan["slow_ratio"][p, q, j] - 1.0)) if scan["slow_stable"][p, q, j] else np.inf


def _slow_errors(scan, beta, h):
    return {k: _slow_error(scan, beta, h, k) for k in scan.spec["kernels"]}


def _unstable_angles(scan, beta, h, label=""):
    """Template and values for '; slow mode unstable at W_G theta >= 1.45, ...' in one panel (or '')."""
    p, parts, values = _panel(scan, beta, h), [], {}
    for q, kernel in enumerate(scan.spec["kernels"]):
        bad = ~scan["slow_stable"][p, q]
        if bad.any():
            name = SHORT.get(kernel, kernel)
            field = key("theta_unstable", name, "beta", beta, "h", h)
            parts.append(f"{name} theta >= {{{field}:.2f}}")
            values[field] = float(scan["theta"][bad].min())
    if not parts:
        return "", {}
    where = ""
    if label:
        bk, hk = key("beta", beta), key("h", h)
        where, values = f" (beta={{{bk}:g}}, h={{{hk}:g}})", {**values, bk: beta, hk: h}
    return f";{where} slow mode unstable at " + ", ".join(parts), values


def slow_mode_claims(a1, a2):
    """Slow-mode rows. Errors are taken at theta = 0, the sound wave along B0 whose dispersion eq 33
    explains them; near theta = pi/2 the exact slow speed goes to 0 (so ratios are ill-conditioned)
    and several kernels are weakly unstable there, which each row reports as a note."""
    rows = []
    kernels = a1.spec["kernels"]
    e = {(b, h): _slow_errors(a1, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    p, q = _panel(a1, 0.1, 1.0), kernels.index("cubic")
    r0 = float(a1["slow_ratio"][p, q, 0])
    rows.append(row("slow-h1-b01-cubic-low", "4.1.2 / Fig 2a",
                    "h = dx, beta = 0.1: W_4 slow-mode speeds are significantly underestimated",
                    "c_s,num < c_s by > 10 %", "W_4 c_s,num/c_s at theta = {theta:g}: {ratio:.3f}",
                    {"theta": a1["theta"][0], "ratio": r0}, "ratio < 0.90", bool(np.isfinite(r0) and r0 < 0.9)))
    p = _panel(a1, 0.01, 1.0)
    frac = 1.0 - float(np.mean(a1["slow_stable"][p, q]))
    at_zero = not a1["slow_stable"][p, q, 0]
    rows.append(row("slow-h1-b001-cubic-unstable", "4.1.2 / Fig 2b",
                    "h = dx, beta = 0.01: W_4 leads to a numerical instability", "unstable",
                    "W_4 slow mode unstable at {frac:.2f} % of the angles, theta = {theta:g} included: "
                    + ("yes" if at_zero else "no"), {"frac": 100 * frac, "theta": a1["theta"][0]},
                    "unstable at theta = 0", at_zero))
    parts, values, unstable = [], {}, set()
    for p, panel in enumerate(a1.spec["panels"]):
        for q, kernel in enumerate(kernels):
            bad = ~a1["slow_stable"][p, q]
            if bad.any():
                b, h, name = panel["beta"], panel["h_over_dx"], SHORT.get(kernel, kernel)
                unstable.add((kernel, b, h))
                fb, fh, ft = key(name, "beta", b), key(name, "h", b, h), key(name, "theta", b, h)
                parts.append(f"{name} (beta={{{fb}:g}}, h={{{fh}:g}}dx) theta >= {{{ft}:.2f}}")
                values.update({fb: b, fh: h, ft: float(a1["theta"][bad].min())})
    rows.append(row("slow-instability-where", "4.1.2 / Fig 2",
                    "At |k| = 1e-3 pi/dx, xi = 1 the text names one slow-mode instability: W_4 at h = dx, beta = 0.01",
                    "no other instability mentioned", "unstable: " + (", ".join(parts) or "none"), values,
                    "no (kernel, panel) other than W_4 (beta=0.01, h=dx) unstable at any angle",
                    unstable == {("cubic", 0.01, 1.0)}))
    ok = all(e[(0.1, 1.0)][k] > 0.10 and e[(0.01, 1.0)][k] > e[(0.1, 1.0)][k] for k in SMOOTH if k != "quintic")
    ok = ok and e[(0.01, 1.0)]["quintic"] > e[(0.1, 1.0)]["quintic"]
    t1, v1 = _kernel_percents({k: e[(0.1, 1.0)][k] for k in SMOOTH}, "err_b0p1")
    t2, v2 = _kernel_percents({k: e[(0.01, 1.0)][k] for k in SMOOTH}, "err_b0p01")
    tu, vu = _unstable_angles(a1, 0.01, 1.0)
    rows.append(row("slow-h1-smooth-large", "4.1.2 / Fig 2a,b",
                    "h = dx: even W_G, W_tG, W_6 have significantly large slow-mode errors, worse for smaller beta "
                    "(W_6 better at beta = 0.1)",
                    "> 10 % (W_G, W_tG) and growing as beta falls (all three)",
                    "|c_s,num/c_s - {one:g}| at theta = {theta:g}, beta = {beta_a:g}: " + t1
                    + "; beta = {beta_b:g}: " + t2 + tu,
                    {"one": 1, "theta": 0, "beta_a": 0.1, "beta_b": 0.01, **v1, **v2, **vu},
                    "> 10 % at beta = 0.1 for W_G, W_tG; larger at 0.01 for each", ok))
    best = min(e[(0.1, 1.0)], key=e[(0.1, 1.0)].get)
    t1, v1 = _kernel_percents(e[(0.1, 1.0)], "err")
    tu, vu = _unstable_angles(a1, 0.1, 1.0)
    rows.append(row("slow-h1-b01-quintic-best", "4.1.2 / Fig 2a",
                    "h = dx, beta = 0.1: only W_6 gives a better slow-mode result", "W_6 best",
                    "at theta = {theta:g}: " + t1 + tu, {"theta": 0, **v1, **vu},
                    "W_6 must have the smallest error", best == "quintic"))
    improved = {k: e[(0.1, 1.2)][k] < e[(0.1, 1.0)][k] for k in kernels}
    ok = all(improved[k] for k in SMOOTH) and not improved["cubic"]
    t1, v1 = _kernel_percents(e[(0.1, 1.2)], "err_h1p2")
    t2, v2 = _kernel_percents(e[(0.1, 1.0)], "err_h1")
    tu, vu = _unstable_angles(a1, 0.1, 1.2)
    rows.append(row("slow-b01-larger-h", "4.1.2 / Fig 2c",
                    "beta = 0.1: h = 1.2 dx improves the smoother kernels, not W_4",
                    "W_G, W_tG, W_6 improve; W_4 does not",
                    "at theta = {theta:g}, h = {h_a:g} dx: " + t1 + " (h = dx: " + t2 + ")" + tu,
                    {"theta": 0, "h_a": 1.2, **v1, **v2, **vu},
                    "error smaller at h = 1.2 dx for each smooth kernel, not smaller for W_4", ok))
    worse = {k: e[(0.01, 1.2)][k] > e[(0.1, 1.2)][k] for k in kernels}
    ok = not worse["gaussian"] and all(worse[k] for k in kernels if k != "gaussian")
    t1, v1 = _kernel_percents(e[(0.01, 1.2)], "err_b0p01")
    t2, v2 = _kernel_percents(e[(0.1, 1.2)], "err_b0p1")
    tu, vu = _unstable_angles(a1, 0.01, 1.2)
    rows.append(row("slow-h12-b001-worse-except-gaussian", "4.1.2 / Fig 2d",
                    "h = 1.2 dx, beta = 0.01: slow-mode errors become worse, except for W_G", "all worse but W_G",
                    "at theta = {theta:g}, beta = {beta_a:g}: " + t1 + " (beta = {beta_b:g}: " + t2 + ")" + tu,
                    {"theta": 0, "beta_a": 0.01, "beta_b": 0.1, **v1, **v2, **vu},
                    "error grows from beta = 0.1 to 0.01 for every kernel except W_G", ok))
    p, q = _panel(a1, 0.1, 1.2), kernels.index("gaussian")
    stable = a1["slow_stable"][p, q]
    gerr = float(np.nanmax(np.abs(a1["slow_phase_velocity"][p, q] - a1["slow_exact_phase_velocity"][p, q])[stable]))
    note, values = "", {"err": 100 * gerr}
    if (~stable).any():
        note, values["theta_unstable"] = "; unstable for theta >= {theta_unstable:.3f}", a1["theta"][~stable].min()
    rows.append(row("slow-h12-gaussian-long-wave", "4.2 (on Fig 2c)",
                    "The Gaussian at h = 1.2 dx, beta = 0.1 reproduces the correct slow speed at long wavelength",
                    "correct", "W_G max over stable angles of |c_s,num - c_s|/c: {err:.2f} %" + note, values,
                    "5 %", gerr <= 0.05))
    e2 = {(b, h): _slow_errors(a2, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    smooth_worst = max(e2[c][k] for c in e2 for k in SMOOTH)
    cubic_worst = max(e2[c]["cubic"] for c in e2)
    notes, values = "", {"theta": 0, "smooth": 100 * smooth_worst}
    for b in (0.1, 0.01):
        for h in (1.0, 1.2):
            tu, vu = _unstable_angles(a2, b, h, label="panel")
            notes, values = notes + tu, {**values, **vu}
    cubic_text = "W_4 unstable"
    if np.isfinite(cubic_worst):
        cubic_text, values["cubic"] = "W_4 {cubic:.2f} %", 100 * cubic_worst
    rows.append(row("slow-xi-half-correct", "4.1.2 / Fig 3",
                    "xi = 1/2: all kernels give the correct slow-mode speeds, W_4 with relatively large errors",
                    "correct; W_4 largest",
                    "max over the four (beta, h) panels of |c_s,num/c_s - {one:g}| at theta = {theta:g}: "
                    "smooth kernels {smooth:.2f} %, " + cubic_text + notes, {"one": 1, **values},
                    "smooth kernels 5 %; W_4 largest", smooth_worst <= 0.05 and cubic_worst >= smooth_worst))
    return rows


# -- stability (sec 3.1.1) ----------------------------------------------------------------------------

def stability_claims(st):
    rows = []
    dev = np.abs(st["xi_min"] - st["xi_min_paper"][None, None, :])
    worst = float(np.nanmax(dev)) if np.isfinite(dev).any() else np.inf
    n_missing = int(np.isnan(st["xi_min"]).sum())
    values = {"one": 1, "dev": worst, "n": dev.size}
    text = "max |xi_min - ({one:g} - beta)/2| = {dev:.1e} over {n:g} (kernel, h, beta)"
    if n_missing:
        text, values["missing"] = text + "; {missing:g} with no root", n_missing
    rows.append(row("xi-min-eq26", "3.1.1 / eq 26",
                    "The compressible mode at k = (pi/dx, 0) is stable only for xi > xi_min = (1 - beta)/2",
                    "(1 - beta)/2", text, values, "1e-6", worst <= 1e-6 and not n_missing))
    kernels, hs, betas = list(st["kernels"]), st["h_over_dx"], st["beta"]
    m = int(np.argmin(betas))
    bad, values = [], {"beta": betas[m], "dxi": st.spec["dxi"]}
    for i, k in enumerate(kernels):
        for j, h in enumerate(hs):
            fraction = st["unstable_fraction_above"][i, j, m]
            if fraction > 0:
                name = SHORT.get(k, k)
                fh, ff = key(name, "h", h), key(name, "unstable", h)
                bad.append(f"{name} h={{{fh}:g}}: {{{ff}:.2f}} %")
                values.update({fh: h, ff: 100 * fraction})
    trans = [f"{SHORT.get(k, k)} h={{{key(SHORT.get(k, k), 'h', h)}:g}}" for i, k in enumerate(kernels)
             for j, h in enumerate(hs) if st["transverse_nyquist_omega2"][i, j, m] < 0]
    values.update({key(SHORT.get(k, k), "h", h): h for i, k in enumerate(kernels) for j, h in enumerate(hs)
                   if st["transverse_nyquist_omega2"][i, j, m] < 0})
    ours = ("at beta = {beta:g}, xi = xi_min + {dxi:g}: unstable fraction of the (kx, ky) quadrant "
            + ("; ".join(bad) if bad else "zero for every kernel and h"))
    if trans:
        ours += f". The transverse mode at k = (pi/dx, {{zero:g}}) has omega^2 < {{zero:g}} for any xi with {', '.join(trans)}"
        values["zero"] = 0
    rows.append(row("xi-half-stabilises", "3.1.1", "In the strong-field limit xi = 1/2 is large enough to stabilise SPM",
                    "stable", ours, values, "no unstable cell", not bad))
    return rows


# -- maps (Figs 4, 5, 12) -----------------------------------------------------------------------------

def _stable_ratio(scan, mode, i):
    return np.where(scan[f"{mode}_stable"][i], scan[f"{mode}_ratio"][i], np.nan)


def _ray_rise(scan, mode, i, n_rays=19, n_k=60):
    """Largest rise of c_num/c along rays from the origin, theta in [0, pi/2], |k| up to 1 (map data)."""
    interp = RegularGridInterpolator((scan["kx"], scan["ky"]), _stable_ratio(scan, mode, i),
                                     bounds_error=False, fill_value=np.nan)
    k0 = abs(scan["kx"][0] - scan["kx"][1])
    k = np.linspace(k0, 1.0 - k0 / 2, n_k)
    rise, where = 0.0, None
    for theta in np.linspace(0.0, np.pi / 2, n_rays):
        v = interp(np.stack([k * np.cos(theta), k * np.sin(theta)], axis=-1))
        d = np.diff(v)
        if np.isfinite(d).any() and np.nanmax(d) > rise:
            rise, j = float(np.nanmax(d)), int(np.nanargmax(d))
            where = (float(theta), float(k[j]))
    return rise, where


def _rise_text(rise, where, prefix):
    """Template and values for 'largest rise 6.60e-03 at theta = 1.48, |k| = 0.86'."""
    values = {key(prefix, "rise"): rise}
    text = f"largest rise {{{key(prefix, 'rise')}:.2e}}"
    if where:
        text += f" at theta = {{{key(prefix, 'theta')}:.2f}}, |k| = {{{key(prefix, 'k')}:.2f}}"
        values.update({key(prefix, "theta"): where[0], key(prefix, "k"): where[1]})
    return text, values


def _xi_index(scan, xi):
    idx = np.flatnonzero(np.isclose(scan["xi"], xi))
    if not idx.size:
        raise InputError(f"data: {scan.name} has no map at xi = {xi}")
    return int(idx[0])


def map_claims(ms, mm, line):
    rows = []
    i1, i2 = _xi_index(ms, 1.0), _xi_index(ms, 0.5)
    parts, values = [], {}
    for xi, i in ((1.0, i1), (0.5, i2)):
        text, vals = _rise_text(*_ray_rise(ms, "fast", i), key("xi", xi))
        parts.append(f"xi = {{{key('xi', xi, 'value')}:g}}: " + text)
        values.update({key("xi", xi, "value"): xi, **vals})
    ok = all(values[key("xi", xi, "rise")] <= MONOTONE_TOL for xi in (1.0, 0.5))
    rows.append(row("fig4-monotone", "4.2 / Fig 4",
                    "c_f,num/c_f peaks at the origin and decreases monotonically with |k| at all theta (both xi)",
                    "monotone", "; ".join(parts), values, f"rise <= {MONOTONE_TOL:g} along 19 rays", ok))
    r1, r2 = _stable_ratio(ms, "fast", i1), _stable_ratio(ms, "fast", i2)
    gx, gy = np.meshgrid(ms["kx"], ms["ky"], indexing="ij")
    th = np.arctan2(np.abs(gy), np.abs(gx))
    kk = np.hypot(gx, gy)
    diff = np.abs(r1 - r2)
    inner = float(np.nanmax(np.where(kk < 0.5, diff, np.nan)))
    big = (diff > 0.05) & np.isfinite(diff)
    lower = bool(np.all((r2 <= r1 + 1e-12)[big])) if big.any() else True
    values = {"k_inner": 0.5, "inner": inner, "threshold": 0.05}
    where = "no cell differs by > {threshold:g}"
    if big.any():
        where = "cells differing by > {threshold:g} have |k| >= {k_big:.2f}, theta <= {theta_big:.2f}"
        values.update(k_big=kk[big].min(), theta_big=th[big].max())
    rows.append(row("fig4-xi-difference", "4.2 / Fig 4",
                    "xi = 1 and 1/2 differ only where |k| dx/pi > 0.5 and theta ~ 0, with xi = 1/2 declining faster",
                    "|k| > 0.5, theta ~ 0", "max difference inside |k| < {k_inner:g}: {inner:.3f}; " + where
                    + "; xi = {xi_b:g} lower there: " + ("yes" if lower else "no"),
                    {**values, "xi_b": 0.5},
                    "difference <= 0.05 inside |k| < 0.5; xi = 1/2 lower where they differ", inner <= 0.05 and lower))
    peak, k_peak, theta_peak = (float(ms[f"slow_peak_{f}"][i1]) for f in ("ratio", "k", "theta"))
    n = len(ms["kx"])
    j0 = int(np.argmin(np.abs(line["theta"])))
    k_cross = float(line["exchange_k"][_xi_index(line, 1.0), j0])
    where = {"n": n, "k": k_peak, "theta": theta_peak, "k_cross": k_cross}
    rows.append(row("fig5a-peak-value", "4.2 / Fig 5a",
                    "xi = 1: c_s,num/c_s has an off-centre maximum ~ 2.5 times the exact value", "~ 2.5",
                    "{peak:.4g}: the maximum of the slow branch, refined with the solver (Nelder-Mead in |k|, theta) "
                    "from the best node of the {n:g} x {n:g} map", {"peak": peak, "n": n}, "2.5 +- 10 %",
                    abs(peak - 2.5) <= 0.25))
    rows.append(row("fig5a-peak-location", "4.2 / Fig 5a",
                    "... reached around |k| dx/pi ~ 0.4, in the direction parallel to B0 (theta ~ 0)",
                    "|k| ~ 0.4, theta ~ 0",
                    "|k| dx/pi = {k:.4f}, theta = {theta:.4f} rad: on the kx axis, where the two branches cross "
                    "(Fig 6a: {k_cross:.4f})", where, "|k| 0.4 +- 0.1, theta < 0.1 rad",
                    abs(k_peak - 0.4) <= 0.1 and theta_peak < 0.1))
    text, values = _rise_text(*_ray_rise(ms, "slow", i2), "slow")
    rows.append(row("fig5b-monotone", "4.2 / Fig 5b",
                    "xi = 1/2: c_s,num/c_s decreases monotonically with |k| from the centre", "monotone",
                    text, values, f"rise <= {MONOTONE_TOL:g} along 19 rays", values["slow_rise"] <= MONOTONE_TOL))
    mv, mk, mt = (float(mm[f"slow_peak_{f}"][0]) for f in ("ratio", "k", "theta"))
    ok = mk > 0.1 and mt < 0.1 and abs(mk - k_peak) <= 0.1 and abs(mv - peak) <= 0.2 * peak
    rows.append(row("fig12-morris-like-fig5a", "6.2 / Fig 12",
                    "The Morris formulation's slow mode behaves like SPM_corr with xi = 1: an off-centre peak near theta ~ 0",
                    "as Fig 5a", "Morris peak {mv:.4g} at |k| dx/pi = {mk:.4f}, theta = {mt:.4f} "
                    "(Fig 5a: {peak:.4g} at {k:.4f}, theta = {theta:.4f})",
                    {"mv": mv, "mk": mk, "mt": mt, "peak": peak, "k": k_peak, "theta": theta_peak},
                    "off-centre (|k| > 0.1), theta < 0.1; |k| within 0.1 and value within 20 % of Fig 5a", ok))
    if not (mm["kx"].shape == ms["kx"].shape and np.allclose(mm["kx"], ms["kx"])):
        raise InputError(f"data: {mm.name} and {ms.name} must share one (kx, ky) grid")
    d = max(float(np.max(np.abs(mm[f"{mode}_omega2"][0] - ms[f"{mode}_omega2"][i1]))
                  / np.max(np.abs(ms[f"{mode}_omega2"][i1]))) for mode in ("fast", "slow"))
    rows.append(row("morris-equals-corr-xi1", "6.2 / eqs 20, 36",
                    "On the unperturbed lattice the Morris formulation (eq 36) is SPM_corr at xi = 1 (eq 20): "
                    "with phi = -psi the difference of the two matrices A vanishes identically in 2D",
                    "'quite similar' (Fig 12 vs Fig 5a)",
                    "max over the {n:g} x {n:g} map and both modes of |omega^2_Morris - omega^2_corr| / max |omega^2| "
                    "= {d:.1e}", {"n": n, "d": d},
                    f"{IDENTITY_TOL:g} (round-off: two sums of the same terms)", d <= IDENTITY_TOL))
    return rows


# -- lines (Fig 6) and beta scan (Fig 7) --------------------------------------------------------------

def _exchange(line, xi, theta):
    i = _xi_index(line, xi)
    j = int(np.argmin(np.abs(line["theta"] - theta)))
    return float(line["exchange_k"][i, j]), float(line["exchange_gap"][i, j]), float(line["projection_switch_k"][i, j])


def line_claims(line):
    from ..linear.scans import compressible_phase_velocity

    rows = []
    i1, i2 = _xi_index(line, 1.0), _xi_index(line, 0.5)
    j0 = int(np.argmin(np.abs(line["theta"])))
    theta0 = float(line["theta"][j0])
    k_meet, gap, k_switch = _exchange(line, 1.0, theta0)
    rows.append(row("fig6a-crossing", "4.2 / Fig 6a",
                    "theta = 0, xi = 1: the fast and slow branches meet (real modes intersect) at k dx/pi ~ 0.4",
                    "~ 0.4", "closest approach of the two branches (gap {gap:.1e} c) at |k| dx/pi = {k:.4f}; "
                    "the branch with the larger eigenvector projection on k changes at {k_switch:.4f}",
                    {"gap": gap, "k": k_meet, "k_switch": k_switch}, "0.4 +- 0.1",
                    abs(k_meet - 0.4) <= 0.1 and abs(k_switch - 0.4) <= 0.1))
    cv = compressible_phase_velocity(line["fast_phase_velocity"][i1, j0], line["fast_compressible"][i1, j0],
                                     line["slow_phase_velocity"][i1, j0], line["slow_compressible"][i1, j0])
    cmin = float(np.nanmin(cv))
    rows.append(row("fig6a-supersonic", "4.2 / Fig 6a",
                    "xi = 1: the compressible ('real' slow) mode is supersonic (> c) at all wavenumbers",
                    "> c everywhere", "min over |k| in [{k_min:g}, {k_max:g}] of its phase velocity: {cmin:.4f} c",
                    {"k_min": line["k"][0], "k_max": line["k"][-1], "cmin": cmin}, "> 1", cmin > 1.0))
    rise = float(np.nanmax(np.diff(line["slow_phase_velocity"][i2, j0])))
    rows.append(row("fig6b-slow-monotone", "4.2 / Fig 6b",
                    "xi = 1/2: the slow-mode phase velocity decreases monotonically with k",
                    "monotone", "largest rise along k: {rise:.2e}", {"rise": rise}, f"<= {MONOTONE_TOL:g}",
                    rise <= MONOTONE_TOL))
    parts, values = [], {}
    for j, theta in enumerate(line["theta"]):
        for xi in (1.0, 0.5):
            k_x, _, k_s = _exchange(line, xi, theta)
            fk, fs, ft, fx = key("k", xi, theta), key("switch", xi, theta), key("theta", j), key("xi", xi)
            parts.append(f"theta = {{{ft}:g}}, xi = {{{fx}:g}}: {{{fk}:.4f}} (switch {{{fs}:.4f}})")
            values.update({fk: k_x, fs: k_s, ft: theta, fx: xi})
    jt = int(np.argmax(line["theta"]))
    k1, k2 = _exchange(line, 1.0, line["theta"][jt])[0], _exchange(line, 0.5, line["theta"][jt])[0]
    rows.append(row("fig6b-exchange-later", "4.2 / Fig 6",
                    "The mode exchange occurs at larger k for xi = 1/2 than for xi = 1. Exchange: the |k| of closest "
                    "approach of the two branches, where c_f,num - c_s,num is smallest (at theta = 0 they cross); "
                    "in brackets the |k| where the branch with the larger eigenvector projection on k changes",
                    "k(xi=1/2) > k(xi=1)", "; ".join(parts), values,
                    "strictly larger at the largest theta", k2 > k1))
    return rows


def _at_beta(bs, field, beta):
    """`field` at `beta`: the sample itself when the scan has it, else log-log interpolation; and whether sampled."""
    order = np.argsort(bs["beta"])
    b, v = bs["beta"][order], bs[field][order]
    hit = np.flatnonzero(np.isclose(b, beta, rtol=1e-9))
    if hit.size:
        return float(v[hit[0]]), True
    return float(np.exp(np.interp(np.log(beta), np.log(b), np.log(v)))), False


def beta_claims(bs):
    rows = []
    vmax, ca, beta = bs["max_compressible_phase_velocity"], bs["alfven_speed"], bs["beta"]
    order = np.argsort(beta)
    increasing = bool(np.all(np.diff(vmax[order]) < 0))
    rows.append(row("fig7-increases", "4.2 / Fig 7",
                    "The maximum compressible phase velocity increases with decreasing beta",
                    "monotone in beta", f"{'strictly' if increasing else 'not'} monotone over beta in "
                    "[{beta_min:g}, {beta_max:g}] ({n:g} values)",
                    {"beta_min": beta.min(), "beta_max": beta.max(), "n": len(beta)}, "strict", increasing))
    low = beta <= 0.01 * (1 + 1e-9)
    dev = float(np.nanmax(np.abs(vmax[low] / ca[low] - 0.5))) / 0.5
    parts, values, sampled = [], {"dev": 100 * dev, "beta_low": 0.01}, True
    for b in (0.1, 0.01, 0.001):
        v, hit = _at_beta(bs, "max_compressible_phase_velocity", b)
        sampled &= hit
        fb, ff, fv = key("beta", b), key("v_over_ca", b), key("v_max", b)
        parts.append(f"{{{ff}:.4f}} at beta = {{{fb}:g}} (v_max = {{{fv}:.3f}} c)")
        values.update({fb: b, ff: v / np.sqrt(2 / b), fv: v})
    note = "" if sampled else " (log-interpolated between scanned beta)"
    rows.append(row("fig7-ca-half", "4.2 / Fig 7", "For low beta the maximum is well fitted by c_a/2", "c_a/2",
                    "v_max/c_a = " + ", ".join(parts) + note + "; for beta <= {beta_low:g} within {dev:.2f} % of one half",
                    values, "10 %", dev <= 0.10))
    v, hit = _at_beta(bs, "max_compressible_phase_velocity", 0.01)
    rows.append(row("sec52-beta001-seven", "5.2 (uses Fig 7)",
                    "For beta = 0.01 the maximum compressible phase velocity is ~ c_a/2 ~ 7", "~ 7",
                    "{v:.4g} c (c_a/2 = {ca_half:.4g} c)" + ("" if hit else " (log-interpolated between scanned beta)"),
                    {"v": v, "ca_half": np.sqrt(2 / 0.01) / 2}, "7 +- 10 %", abs(v - 7) <= 0.7))
    return rows


def errata_rows():
    from ..linear.errata import ERRATA

    return [{"id": f"erratum-{e['id']}", "section": e["equation"], "statement": f"printed: {e['printed']}",
             "paper": e["printed"], "ours": f"corrected: {e['corrected']}", "values": {}, "tolerance": e.get("test", ""),
             "verdict": "erratum", "evidence": e["evidence"]} for e in ERRATA]


def build_claims(scans: dict) -> list[dict]:
    """All rows, from the loaded data files keyed by job name."""
    missing = [j for j in JOBS if j not in scans]
    if missing:
        raise InputError(f"data: the claims table needs the data files of {', '.join(missing)}")
    s = scans
    return (stability_claims(s["stability"]) + fast_mode_claims(s["angle_xi1"], s["angle_xi_half"])
            + slow_mode_claims(s["angle_xi1"], s["angle_xi_half"]) + map_claims(s["map_standard"], s["map_morris"], s["lines"])
            + line_claims(s["lines"]) + beta_claims(s["beta_scan"]) + errata_rows())


def summary(rows) -> dict:
    return {v: sum(r["verdict"] == v for r in rows) for v in ("agrees", "disagrees", "erratum")}


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def to_markdown(rows, sources) -> str:
    counts = summary(rows)
    lines = ["# Paper claims: Iwasaki, sections 3, 4, 6.2", "",
             f"Generated by `spmrepro pipeline claims` from {', '.join(sources)}. Do not edit by hand.", "",
             f"**{counts['agrees']} agree, {counts['disagrees']} disagree**, plus {counts['erratum']} errata in the printed equations.",
             "", "| id | section | paper says | paper value | ours | tolerance | verdict |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["verdict"] == "erratum":
            continue
        verdict = "**DISAGREES**" if r["verdict"] == "disagrees" else "agrees"
        lines.append("| " + " | ".join(_cell(r[k]) for k in ("id", "section", "statement", "paper", "ours", "tolerance"))
                     + f" | {verdict} |")
    lines += ["", "## Errata in the printed equations", "", "| id | equation | printed | corrected | evidence | test |",
              "|---|---|---|---|---|---|"]
    for r in rows:
        if r["verdict"] == "erratum":
            lines.append("| " + " | ".join(_cell(x) for x in (r["id"], r["section"], r["paper"],
                                                                r["ours"].removeprefix("corrected: "), r["evidence"], r["tolerance"])) + " |")
    return "\n".join(lines) + "\n"


def write_claims(rows, sources, markdown_paths=(), json_paths=()):
    """The claims table as Markdown into each of `markdown_paths` and as JSON into each of `json_paths`."""
    for path in markdown_paths:
        with atomic_path(path) as tmp:
            tmp.write_text(to_markdown(rows, sources))
    for path in json_paths:
        with atomic_path(path) as tmp:
            tmp.write_text(json.dumps({"summary": summary(rows), "sources": list(sources), "claims": rows}, indent=1) + "\n")
