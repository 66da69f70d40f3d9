"""The paper-claims table: one row per quantitative statement of paper sections 3, 4 and 6.2.

Each row holds the paper's statement, the paper's value, our number (measured from the pipeline's
data files, never recomputed), the tolerance that decides, and the verdict `agrees` / `disagrees`.
The tolerances translate the paper's words once, before looking at our numbers:
  "within 1 %" -> 1 %;  "almost identical" -> 0.5 %;  "correct" -> 5 %;  "significantly" -> > 10 %;
  "~ X" -> X +- 10 % for a value, +- 0.1 for |k| dx/pi;  "monotonically" -> no rise above 1e-3.
Erratum rows (verdict `erratum`) come from `spmrepro.linear.errata.ERRATA`.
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


def _row(rid, section, statement, paper, ours, tolerance, ok):
    return {"id": rid, "section": section, "statement": statement, "paper": paper, "ours": ours,
            "tolerance": tolerance, "verdict": "agrees" if ok else "disagrees"}


def _pct(x):
    return f"{100 * x:.2f} %"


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


def _errors(scan, mode, beta, h):
    return {k: _max_error(scan, mode, beta, h, k) for k in scan.spec["kernels"]}


def _fmt_errors(errs):
    return ", ".join(f"{SHORT.get(k, k)} {_pct(e) if np.isfinite(e) else 'unstable'}" for k, e in errs.items())


def fast_mode_claims(a1, a2):
    rows = []
    e_h1 = {k: max(_max_error(a1, "fast", b, 1.0, k) for b in (0.1, 0.01)) for k in a1.spec["kernels"]}
    rows.append(_row("fast-h1-within-1pc", "4.1.1 / Fig 1",
                     "For h = dx all kernels reproduce the exact fast-mode speed within 1 %",
                     "< 1 % for every kernel", "max over theta and beta = 0.1, 0.01: " + _fmt_errors(e_h1),
                     "1 %", all(e <= 0.01 for e in e_h1.values())))
    worst = max(e_h1, key=e_h1.get)
    rows.append(_row("fast-h1-gaussian-worst", "4.1.1 / Fig 1",
                     "At h = dx the Gaussian kernel gives slightly worse fast-mode results than the others",
                     "W_G has the largest error", f"largest error: {SHORT.get(worst, worst)} ({_pct(e_h1[worst])})",
                     "W_G must have the largest max error", worst == "gaussian"))
    e_h12 = {k: max(_max_error(a1, "fast", b, 1.2, k) for b in (0.1, 0.01)) for k in a1.spec["kernels"]}
    rows.append(_row("fast-h12-gaussian-exact", "4.1.1 / Fig 1",
                     "For h = 1.2 dx the Gaussian results are almost identical to the exact solution",
                     "~ 0", f"W_G max error {_pct(e_h12['gaussian'])}", "0.5 %", e_h12["gaussian"] <= 0.005))
    worst = max(e_h12, key=e_h12.get)
    rows.append(_row("fast-h12-cubic-worst", "4.1.1 / Fig 1",
                     "For h = 1.2 dx only W_4 suffers from relatively large fast-mode errors",
                     "W_4 has the largest error", "max over theta and beta: " + _fmt_errors(e_h12),
                     "W_4 must have the largest max error", worst == "cubic"))
    diff = 0.0
    for p in range(len(a1["beta"])):
        p2 = _panel(a2, a1["beta"][p], a1["h_over_dx"][p])
        v1, v2 = a1["fast_phase_velocity"][p], a2["fast_phase_velocity"][p2]
        diff = max(diff, float(np.nanmax(np.abs(v1 - v2) / a1["fast_exact_phase_velocity"][p])))
    rows.append(_row("fast-xi-independent", "4.1.1 / Fig 1 caption",
                     "Fast-mode results with xi = 1 and xi = 1/2 are almost identical",
                     "almost identical", f"max |c_f(xi=1) - c_f(xi=1/2)| / c_f = {_pct(diff)} (all panels, kernels, angles)",
                     "0.5 %", diff <= 0.005))
    return rows


def _slow_error(scan, beta, h, kernel):
    """|c_s,num/c_s - 1| at theta = 0 (the sound wave along B0, eq 33); inf if unstable there."""
    p, q = _panel(scan, beta, h), scan.spec["kernels"].index(kernel)
    j = int(np.argmin(scan["theta"]))
    return float(abs(scan["slow_ratio"][p, q, j] - 1.0)) if scan["slow_stable"][p, q, j] else np.inf


def _slow_errors(scan, beta, h):
    return {k: _slow_error(scan, beta, h, k) for k in scan.spec["kernels"]}


def _unstable_angles(scan, beta, h):
    """'W_G unstable for theta >= 1.45' notes for every kernel with unstable angles in this panel."""
    p, notes = _panel(scan, beta, h), []
    for q, kernel in enumerate(scan.spec["kernels"]):
        bad = ~scan["slow_stable"][p, q]
        if bad.any():
            notes.append(f"{SHORT.get(kernel, kernel)} theta >= {scan['theta'][bad].min():.2f}")
    return ("; slow mode unstable at " + ", ".join(notes)) if notes else ""


def slow_mode_claims(a1, a2):
    """Slow-mode rows. Errors are taken at theta = 0, the sound wave along B0 whose dispersion eq 33
    explains them; near theta = pi/2 the exact slow speed goes to 0 (so ratios are ill-conditioned)
    and several kernels are weakly unstable there, which each row reports as a note."""
    rows = []
    e = {(b, h): _slow_errors(a1, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    p = _panel(a1, 0.1, 1.0)
    q = a1.spec["kernels"].index("cubic")
    r0 = a1["slow_ratio"][p, q, 0]
    rows.append(_row("slow-h1-b01-cubic-low", "4.1.2 / Fig 2a",
                     "h = dx, beta = 0.1: W_4 slow-mode speeds are significantly underestimated",
                     "c_s,num < c_s by > 10 %", f"W_4 c_s,num/c_s at theta = 0: {r0:.3f}", "ratio < 0.90",
                     bool(np.isfinite(r0) and r0 < 0.9)))
    p = _panel(a1, 0.01, 1.0)
    frac = 1.0 - float(np.mean(a1["slow_stable"][p, q]))
    at_zero = not a1["slow_stable"][p, q, 0]
    rows.append(_row("slow-h1-b001-cubic-unstable", "4.1.2 / Fig 2b",
                     "h = dx, beta = 0.01: W_4 leads to a numerical instability",
                     "unstable", f"W_4 slow mode unstable at {_pct(frac)} of the angles, theta = 0 included: "
                     f"{'yes' if at_zero else 'no'}", "unstable at theta = 0", at_zero))
    unstable = {}
    for p, panel in enumerate(a1.spec["panels"]):
        for q, kernel in enumerate(a1.spec["kernels"]):
            bad = ~a1["slow_stable"][p, q]
            if bad.any():
                unstable[(kernel, panel["beta"], panel["h_over_dx"])] = float(a1["theta"][bad].min())
    listed = ", ".join(f"{SHORT.get(k, k)} (beta={b:g}, h={h:g}dx) theta >= {t:.2f}" for (k, b, h), t in unstable.items())
    rows.append(_row("slow-instability-where", "4.1.2 / Fig 2",
                     "At |k| = 1e-3 pi/dx, xi = 1 the text names one slow-mode instability: W_4 at h = dx, beta = 0.01",
                     "no other instability mentioned", f"unstable: {listed or 'none'}",
                     "no (kernel, panel) other than W_4 (beta=0.01, h=dx) unstable at any angle",
                     set(unstable) == {("cubic", 0.01, 1.0)}))
    ok = all(e[(0.1, 1.0)][k] > 0.10 and e[(0.01, 1.0)][k] > e[(0.1, 1.0)][k] for k in SMOOTH if k != "quintic")
    ok = ok and e[(0.01, 1.0)]["quintic"] > e[(0.1, 1.0)]["quintic"]
    rows.append(_row("slow-h1-smooth-large", "4.1.2 / Fig 2a,b",
                     "h = dx: even W_G, W_tG, W_6 have significantly large slow-mode errors, worse for smaller beta "
                     "(W_6 better at beta = 0.1)",
                     "> 10 % (W_G, W_tG) and growing as beta falls (all three)",
                     f"|c_s,num/c_s - 1| at theta = 0, beta = 0.1: {_fmt_errors({k: e[(0.1, 1.0)][k] for k in SMOOTH})}; "
                     f"beta = 0.01: {_fmt_errors({k: e[(0.01, 1.0)][k] for k in SMOOTH})}"
                     + _unstable_angles(a1, 0.01, 1.0),
                     "> 10 % at beta = 0.1 for W_G, W_tG; larger at 0.01 for each", ok))
    best = min(e[(0.1, 1.0)], key=e[(0.1, 1.0)].get)
    rows.append(_row("slow-h1-b01-quintic-best", "4.1.2 / Fig 2a",
                     "h = dx, beta = 0.1: only W_6 gives a better slow-mode result",
                     "W_6 best", f"at theta = 0: {_fmt_errors(e[(0.1, 1.0)])}" + _unstable_angles(a1, 0.1, 1.0),
                     "W_6 must have the smallest error", best == "quintic"))
    improved = {k: e[(0.1, 1.2)][k] < e[(0.1, 1.0)][k] for k in a1.spec["kernels"]}
    ok = all(improved[k] for k in SMOOTH) and not improved["cubic"]
    rows.append(_row("slow-b01-larger-h", "4.1.2 / Fig 2c",
                     "beta = 0.1: h = 1.2 dx improves the smoother kernels, not W_4",
                     "W_G, W_tG, W_6 improve; W_4 does not",
                     f"at theta = 0, h = 1.2 dx: {_fmt_errors(e[(0.1, 1.2)])} (h = dx: {_fmt_errors(e[(0.1, 1.0)])})"
                     + _unstable_angles(a1, 0.1, 1.2),
                     "error smaller at h = 1.2 dx for each smooth kernel, not smaller for W_4", ok))
    worse = {k: e[(0.01, 1.2)][k] > e[(0.1, 1.2)][k] for k in a1.spec["kernels"]}
    ok = not worse["gaussian"] and all(worse[k] for k in a1.spec["kernels"] if k != "gaussian")
    rows.append(_row("slow-h12-b001-worse-except-gaussian", "4.1.2 / Fig 2d",
                     "h = 1.2 dx, beta = 0.01: slow-mode errors become worse, except for W_G",
                     "all worse but W_G", f"at theta = 0, beta = 0.01: {_fmt_errors(e[(0.01, 1.2)])} "
                     f"(beta = 0.1: {_fmt_errors(e[(0.1, 1.2)])})" + _unstable_angles(a1, 0.01, 1.2),
                     "error grows from beta = 0.1 to 0.01 for every kernel except W_G", ok))
    p = _panel(a1, 0.1, 1.2)
    q = a1.spec["kernels"].index("gaussian")
    stable = a1["slow_stable"][p, q]
    gerr = float(np.nanmax(np.abs(a1["slow_phase_velocity"][p, q] - a1["slow_exact_phase_velocity"][p, q])[stable]))
    note = f"; unstable for theta >= {a1['theta'][~stable].min():.3f}" if (~stable).any() else ""
    rows.append(_row("slow-h12-gaussian-long-wave", "4.2 (on Fig 2c)",
                     "The Gaussian at h = 1.2 dx, beta = 0.1 reproduces the correct slow speed at long wavelength",
                     "correct", f"W_G max over stable angles of |c_s,num - c_s|/c: {_pct(gerr)}" + note,
                     "5 %", gerr <= 0.05))
    e2 = {(b, h): _slow_errors(a2, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    smooth_worst = max(e2[c][k] for c in e2 for k in SMOOTH)
    cubic_worst = max(e2[c]["cubic"] for c in e2)
    notes = "".join(_unstable_angles(a2, b, h).replace("; slow", f"; (beta={b:g}, h={h:g}) slow")
                    for b in (0.1, 0.01) for h in (1.0, 1.2))
    rows.append(_row("slow-xi-half-correct", "4.1.2 / Fig 3",
                     "xi = 1/2: all kernels give the correct slow-mode speeds, W_4 with relatively large errors",
                     "correct; W_4 largest",
                     f"max over the four panels of |c_s,num/c_s - 1| at theta = 0: smooth kernels {_pct(smooth_worst)}, "
                     f"W_4 {_pct(cubic_worst) if np.isfinite(cubic_worst) else 'unstable'}" + notes,
                     "smooth kernels 5 %; W_4 largest", smooth_worst <= 0.05 and cubic_worst >= smooth_worst))
    return rows


# -- stability (sec 3.1.1) ----------------------------------------------------------------------------

def stability_claims(st):
    rows = []
    dev = np.abs(st["xi_min"] - st["xi_min_paper"][None, None, :])
    worst = float(np.nanmax(dev)) if np.isfinite(dev).any() else np.inf
    n_missing = int(np.isnan(st["xi_min"]).sum())
    rows.append(_row("xi-min-eq26", "3.1.1 / eq 26",
                     "The compressible mode at k = (pi/dx, 0) is stable only for xi > xi_min = (1 - beta)/2",
                     "(1 - beta)/2", f"max |xi_min - (1 - beta)/2| = {worst:.1e} over {dev.size} (kernel, h, beta)"
                     + (f"; {n_missing} with no root" if n_missing else ""), "1e-6", worst <= 1e-6 and not n_missing))
    kernels, hs, betas = list(st["kernels"]), st["h_over_dx"], st["beta"]
    m = int(np.argmin(betas))
    bad = [f"{SHORT.get(k, k)} h={h:g}: {_pct(st['unstable_fraction_above'][i, j, m])}"
           for i, k in enumerate(kernels) for j, h in enumerate(hs) if st["unstable_fraction_above"][i, j, m] > 0]
    trans = [f"{SHORT.get(k, k)} h={h:g}" for i, k in enumerate(kernels) for j, h in enumerate(hs)
             if st["transverse_nyquist_omega2"][i, j, m] < 0]
    ours = (f"at beta = {betas[m]:g}, xi = xi_min + {st.spec['dxi']:g}: unstable fraction of the (kx, ky) quadrant "
            + ("; ".join(bad) if bad else "0 for every kernel and h"))
    if trans:
        ours += f". The transverse mode at k = (pi/dx, 0) has omega^2 < 0 for any xi with {', '.join(trans)}"
    rows.append(_row("xi-half-stabilises", "3.1.1",
                     "In the strong-field limit xi = 1/2 is large enough to stabilise SPM",
                     "stable", ours, "no unstable cell", not bad))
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


def _peak(scan, mode, i):
    r = _stable_ratio(scan, mode, i)
    a, b = np.unravel_index(np.nanargmax(r), r.shape)
    kx, ky = scan["kx"][a], scan["ky"][b]
    return float(r[a, b]), float(np.hypot(kx, ky)), float(np.arctan2(abs(ky), abs(kx)))


def _xi_index(scan, xi):
    idx = np.flatnonzero(np.isclose(scan["xi"], xi))
    if not idx.size:
        raise InputError(f"data: {scan.name} has no map at xi = {xi}")
    return int(idx[0])


def map_claims(ms, mm):
    rows = []
    i1, i2 = _xi_index(ms, 1.0), _xi_index(ms, 0.5)
    rises = {xi: _ray_rise(ms, "fast", i) for xi, i in ((1.0, i1), (0.5, i2))}
    ok = all(r <= MONOTONE_TOL for r, _ in rises.values())
    ours = "; ".join(f"xi = {xi:g}: largest rise {r:.2e}" + (f" at theta = {w[0]:.2f}, |k| = {w[1]:.2f}" if w else "")
                     for xi, (r, w) in rises.items())
    rows.append(_row("fig4-monotone", "4.2 / Fig 4",
                     "c_f,num/c_f peaks at the origin and decreases monotonically with |k| at all theta (both xi)",
                     "monotone", ours, f"rise <= {MONOTONE_TOL:g} along 19 rays", ok))
    r1, r2 = _stable_ratio(ms, "fast", i1), _stable_ratio(ms, "fast", i2)
    gx, gy = np.meshgrid(ms["kx"], ms["ky"], indexing="ij")
    th = np.arctan2(np.abs(gy), np.abs(gx))
    kk = np.hypot(gx, gy)
    diff = np.abs(r1 - r2)
    inner = float(np.nanmax(np.where(kk < 0.5, diff, np.nan)))
    big = (diff > 0.05) & np.isfinite(diff)
    lower = bool(np.all((r2 <= r1 + 1e-12)[big])) if big.any() else True
    where = (f"cells differing by > 0.05 have |k| >= {kk[big].min():.2f}, theta <= {th[big].max():.2f}"
             if big.any() else "no cell differs by > 0.05")
    rows.append(_row("fig4-xi-difference", "4.2 / Fig 4",
                     "xi = 1 and 1/2 differ only where |k| dx/pi > 0.5 and theta ~ 0, with xi = 1/2 declining faster",
                     "|k| > 0.5, theta ~ 0", f"max difference inside |k| < 0.5: {inner:.3f}; {where}; "
                     f"xi = 1/2 lower there: {'yes' if lower else 'no'}",
                     "difference <= 0.05 inside |k| < 0.5; xi = 1/2 lower where they differ", inner <= 0.05 and lower))
    value, k, theta = _peak(ms, "slow", i1)
    rows.append(_row("fig5a-peak-value", "4.2 / Fig 5a",
                     "xi = 1: c_s,num/c_s has an off-centre maximum ~ 2.5 times the exact value",
                     "~ 2.5", f"{value:.3f}", "2.5 +- 10 %", abs(value - 2.5) <= 0.25))
    rows.append(_row("fig5a-peak-location", "4.2 / Fig 5a",
                     "... reached around |k| dx/pi ~ 0.4, in the direction parallel to B0 (theta ~ 0)",
                     "|k| ~ 0.4, theta ~ 0", f"|k| dx/pi = {k:.3f}, theta = {theta:.3f} rad (grid cell)",
                     "|k| 0.4 +- 0.1, theta < 0.1 rad", abs(k - 0.4) <= 0.1 and theta < 0.1))
    rise, w = _ray_rise(ms, "slow", i2)
    rows.append(_row("fig5b-monotone", "4.2 / Fig 5b",
                     "xi = 1/2: c_s,num/c_s decreases monotonically with |k| from the centre",
                     "monotone", f"largest rise {rise:.2e}" + (f" at theta = {w[0]:.2f}, |k| = {w[1]:.2f}" if w else ""),
                     f"rise <= {MONOTONE_TOL:g} along 19 rays", rise <= MONOTONE_TOL))
    mv, mk, mt = _peak(mm, "slow", 0)
    ok = mk > 0.1 and mt < 0.1 and abs(mk - k) <= 0.1 and abs(mv - value) <= 0.2 * value
    same_grid = mm["kx"].shape == ms["kx"].shape and np.allclose(mm["kx"], ms["kx"])
    identical = ""
    if same_grid:
        d = np.nanmax(np.abs(mm["slow_omega2"][0] - ms["slow_omega2"][i1]) / np.nanmax(np.abs(ms["slow_omega2"][i1])))
        identical = f"; max |omega^2_Morris - omega^2_corr(xi=1)| / max|omega^2| over the map = {d:.1e}"
    rows.append(_row("fig12-morris-like-fig5a", "6.2 / Fig 12",
                     "The Morris formulation's slow mode behaves like SPM_corr with xi = 1: an off-centre peak near theta ~ 0",
                     "as Fig 5a", f"Morris peak {mv:.3f} at |k| dx/pi = {mk:.3f}, theta = {mt:.3f} (Fig 5a: {value:.3f} at {k:.3f})" + identical,
                     "off-centre (|k| > 0.1), theta < 0.1; |k| within 0.1 and value within 20 % of Fig 5a", ok))
    return rows


# -- lines (Fig 6) and beta scan (Fig 7) --------------------------------------------------------------

def _crossing(line, i, j):
    """|k| where the compressible eigenvector moves from the slow to the fast branch (first switch)."""
    fc = line["fast_compressible"][i, j]
    switch = np.flatnonzero(fc[1:] & ~fc[:-1])
    return float(line["k"][switch[0] + 1]) if switch.size else np.nan


def line_claims(line):
    from ..linear.scans import compressible_phase_velocity

    rows = []
    i1, i2 = _xi_index(line, 1.0), _xi_index(line, 0.5)
    j0 = int(np.argmin(np.abs(line["theta"])))
    gap = np.abs(line["fast_phase_velocity"][i1, j0] - line["slow_phase_velocity"][i1, j0])
    k_meet = float(line["k"][np.nanargmin(gap)])
    k_cross = _crossing(line, i1, j0)
    rows.append(_row("fig6a-crossing", "4.2 / Fig 6a",
                     "theta = 0, xi = 1: the fast and slow branches meet (real modes intersect) at k dx/pi ~ 0.4",
                     "~ 0.4", f"branches closest at {k_meet:.3f}; compressible eigenvector switches branch at {k_cross:.3f}",
                     "0.4 +- 0.1", abs(k_meet - 0.4) <= 0.1 and abs(k_cross - 0.4) <= 0.1))
    cv = compressible_phase_velocity(line["fast_phase_velocity"][i1, j0], line["fast_compressible"][i1, j0],
                                     line["slow_phase_velocity"][i1, j0], line["slow_compressible"][i1, j0])
    cmin = float(np.nanmin(cv))
    rows.append(_row("fig6a-supersonic", "4.2 / Fig 6a",
                     "xi = 1: the compressible ('real' slow) mode is supersonic (> c) at all wavenumbers",
                     "> c everywhere", f"min over |k| in [{line['k'][0]:g}, 1] of its phase velocity: {cmin:.4f} c",
                     "> 1", cmin > 1.0))
    slow = line["slow_phase_velocity"][i2, j0]
    rise = float(np.nanmax(np.diff(slow)))
    rows.append(_row("fig6b-slow-monotone", "4.2 / Fig 6b",
                     "xi = 1/2: the slow-mode phase velocity decreases monotonically with k",
                     "monotone", f"largest rise along k: {rise:.2e}", f"<= {MONOTONE_TOL:g}", rise <= MONOTONE_TOL))
    jt = int(np.argmax(line["theta"]))
    k1, k2 = _crossing(line, i1, jt), _crossing(line, i2, jt)
    rows.append(_row("fig6b-exchange-later", "4.2 / Fig 6",
                     f"The mode exchange (theta = {line['theta'][jt]:g}) occurs at larger k for xi = 1/2 than for xi = 1",
                     "k(xi=1/2) > k(xi=1)", f"xi = 1: {k1:.3f}; xi = 1/2: {k2:.3f}", "strictly larger", k2 > k1))
    return rows


def beta_claims(bs):
    rows = []
    vmax, ca, beta = bs["max_compressible_phase_velocity"], bs["alfven_speed"], bs["beta"]
    order = np.argsort(beta)
    increasing = bool(np.all(np.diff(vmax[order]) < 0))
    rows.append(_row("fig7-increases", "4.2 / Fig 7",
                     "The maximum compressible phase velocity increases with decreasing beta",
                     "monotone in beta", f"{'strictly' if increasing else 'not'} monotone over beta in "
                     f"[{beta.min():g}, {beta.max():g}] ({len(beta)} values)", "strict", increasing))
    low = beta <= 0.01 + 1e-12
    dev = float(np.nanmax(np.abs(vmax[low] / (ca[low] / 2) - 1.0)))
    rows.append(_row("fig7-ca-half", "4.2 / Fig 7",
                     "For low beta the maximum is well fitted by c_a/2",
                     "c_a/2", f"max |v_max/(c_a/2) - 1| for beta <= 0.01: {_pct(dev)}", "10 %", dev <= 0.10))
    v001 = float(np.exp(np.interp(np.log(0.01), np.log(beta[order]), np.log(vmax[order]))))
    rows.append(_row("sec52-beta001-seven", "5.2 (uses Fig 7)",
                     "For beta = 0.01 the maximum compressible phase velocity is ~ c_a/2 ~ 7",
                     "~ 7", f"{v001:.3f} c (c_a/2 = {np.sqrt(2 / 0.01) / 2:.3f})", "7 +- 10 %", abs(v001 - 7) <= 0.7))
    return rows


def errata_rows():
    from ..linear.errata import ERRATA

    return [{"id": f"erratum-{e['id']}", "section": e["equation"], "statement": f"printed: {e['printed']}",
             "paper": e["printed"], "ours": f"corrected: {e['corrected']}", "tolerance": e.get("test", ""),
             "verdict": "erratum", "evidence": e["evidence"]} for e in ERRATA]


def build_claims(scans: dict) -> list[dict]:
    """All rows, from the loaded data files keyed by job name."""
    missing = [j for j in JOBS if j not in scans]
    if missing:
        raise InputError(f"data: the claims table needs the data files of {', '.join(missing)}")
    s = scans
    return (stability_claims(s["stability"]) + fast_mode_claims(s["angle_xi1"], s["angle_xi_half"])
            + slow_mode_claims(s["angle_xi1"], s["angle_xi_half"]) + map_claims(s["map_standard"], s["map_morris"])
            + line_claims(s["lines"]) + beta_claims(s["beta_scan"]) + errata_rows())


def summary(rows) -> dict:
    return {v: sum(r["verdict"] == v for r in rows) for v in ("agrees", "disagrees", "erratum")}


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def to_markdown(rows, sources) -> str:
    counts = summary(rows)
    lines = ["# Paper claims: Iwasaki, sections 3, 4, 6.2", "",
             f"Generated by `spmrepro claims` from {', '.join(sources)}. Do not edit by hand.", "",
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


def write_claims(rows, sources, markdown_path, json_path):
    with atomic_path(markdown_path) as tmp:
        tmp.write_text(to_markdown(rows, sources))
    with atomic_path(json_path) as tmp:
        tmp.write_text(json.dumps({"summary": summary(rows), "sources": list(sources), "claims": rows}, indent=1) + "\n")
