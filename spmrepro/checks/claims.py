"""The paper-claims table: one row per quantitative statement of the paper (the stability analysis of sec 3.1.1,
the linear results of sec 4, the Morris formulation of sec 6.2; the particle experiments of secs 5 and 6.1 are
in experiment_claims.py).

Each row holds the paper's statement, the paper's value, our numbers (measured from the pipeline's data
files, never recomputed), the tolerance that decides, where that tolerance comes from (`basis`), and the
verdict: `agrees` / `disagrees` with what the paper states, or `not stated` for a finding of ours that the
paper neither claims nor contradicts (the row reports it; no tolerance decides it).

The paper gives its results as figures and reads them by eye, so a tolerance is the resolution of the figure
the statement was read from, derived from the figure and never from the value it judges. The paper's text
does not give its axes, so a panel's range is the one it must show to hold its curves:
  LINE         one line width, as a fraction of a panel's plotted range (a 0.5 mm line on a 50 mm panel);
               the range is 0 to 5 % above the largest plotted speed (as spmrepro.figures draws it), so a
               tolerance in speed is LINE times that range;
  COLOUR_STEP  one step of a colour map, as a fraction of its colour bar's range, taken as the range of the
               mapped quantity (a continuous map read against its bar resolves about ten hues);
  "almost identical" -> one LINE; "correct", "quite well" -> SEEN_LINES = 3 LINEs (off the exact curve by at
  most a few line widths, where Fig 2 shows errors of tens of line widths); "~ X" quoted to one decimal
  -> +- one unit of that decimal; a number the paper states (1 %, 2 %) -> that number;
  an ordering of our exact lattice solves (a ranking of kernels, a monotone trend) -> the ordering itself,
  with the margin stated against the figure's resolution.
Erratum rows (verdict `erratum`) come from `spmrepro.linear.errata.ERRATA`.

How a row is made (and how to add one, e.g. for the particle experiments of Figs 8-11):

    row("fig9b-density", "5.2 / Fig 9b", "<the paper's statement>", "<the paper's value>",
        "xi = {xi:g}: max |rho/rho_exact - 1| = {err:.2f} %", {"xi": 0.5, "err": 100 * err},
        "2 %", err <= 0.02, basis="the paper's number")

`ours` is a `str.format` template and `values` the mapping it is filled from: every number the text
states is a field `{name:spec}` of `values`, so the text and the machine-readable numbers cannot
disagree. Values are floats in the units the text shows (percent where the text says %); names are
identifiers (no dots). A word that is not a number (a kernel name W_4, omega^2, c_a/2, a reference Fig 6a or
eq 36) is fine; a literal number typed into the template is not (tests/test_checks.py checks every number of
every `ours` against its `values`; `tolerance` and `basis` may hold fields of `values` too). Erratum rows
carry no measured numbers (`values` is empty; their `ours` is the corrected equation).
"""
from __future__ import annotations

import json

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from ..config import atomic_path
from ..errors import InputError

JOBS = ("angle_xi1", "angle_xi_half", "map_standard", "map_morris", "lines", "beta_scan", "stability",
        "beta_scan_variable_h", "stability_variable_h")
SHORT = {"gaussian": "W_G", "truncated-gaussian": "W_tG", "cubic": "W_4", "quintic": "W_6"}
SMOOTH = ("gaussian", "truncated-gaussian", "quintic")
IDENTITY_TOL = 1e-12  # an algebraic identity evaluated by two different sums: round-off only
LINE = 0.01          # one line width over a panel's plotted range (module docstring)
SEEN_LINES = 3       # "correct", "quite well": off the exact curve by at most a few line widths
COLOUR_STEP = 0.1    # one colour step over a colour bar's range
FIG1_RESOLVED = 0.003  # Fig 1 tells W_G's 0.8 % from W_tG's 0.5 % ("slightly worse"): it resolves 0.3 % of c_f
VERDICTS = ("agrees", "disagrees", "not stated", "erratum")


def row(rid, section, statement, paper, ours, values, tolerance, ok, basis):
    """One claim; `ours` (and `tolerance`, `basis` when they hold fields) formatted from `values` (module docstring)."""
    values = {name: float(v) for name, v in values.items()}
    return {"id": rid, "section": section, "statement": statement, "paper": paper, "ours": ours.format(**values),
            "values": values, "tolerance": tolerance.format(**values), "basis": basis.format(**values),
            "verdict": "agrees" if ok else "disagrees"}


def finding(rid, section, statement, paper, ours, values, basis):
    """A result beyond the paper's statements (verdict `not stated`): reported, judged by no tolerance."""
    r = row(rid, section, statement, paper, ours, values, "none: a finding", True, basis)
    r["verdict"] = "not stated"
    return r


def speed_line(*curves) -> float:
    """One line width in speed on a panel showing `curves` (range 0 to 1.05 times their largest value)."""
    return LINE * 1.05 * max(float(np.nanmax(c)) for c in curves)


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
                    {"beta_a": 0.1, "beta_b": 0.01, **values}, "1 %", all(e <= 0.01 for e in e_h1.values()),
                    "the paper's number"))
    worst = max(e_h1, key=e_h1.get)
    second = max(e for k, e in e_h1.items() if k != worst)
    rows.append(row("fast-h1-gaussian-worst", "4.1.1 / Fig 1",
                    "At h = dx the Gaussian kernel gives slightly worse fast-mode results than the others",
                    "W_G has the largest error",
                    f"largest error: {SHORT.get(worst, worst)} ({{err:.2f}} %; the next: {{second:.2f}} %)",
                    {"err": 100 * e_h1[worst], "second": 100 * second}, "W_G must have the largest max error",
                    worst == "gaussian", "an ordering of exact lattice solves"))
    e_h12 = {k: max(_max_error(a1, "fast", b, 1.2, k) for b in (0.1, 0.01)) for k in kernels}
    rows.append(row("fast-h12-gaussian-exact", "4.1.1 / Fig 1",
                    "For h = 1.2 dx the Gaussian results are almost identical to the exact solution",
                    "~ 0", "W_G max error {err:.2f} %", {"err": 100 * e_h12["gaussian"], "tol": 100 * FIG1_RESOLVED},
                    "{tol:g} %", e_h12["gaussian"] <= FIG1_RESOLVED,
                    "almost identical: below the smallest difference the paper reads off Fig 1 (W_G's 'slightly "
                    "worse' 0.8 % against W_tG's 0.5 % at h = dx)"))
    worst = max(e_h12, key=e_h12.get)
    text, values = _kernel_percents(e_h12, "err")
    rows.append(row("fast-h12-cubic-worst", "4.1.1 / Fig 1",
                    "For h = 1.2 dx only W_4 suffers from relatively large fast-mode errors",
                    "W_4 has the largest error", "max over theta and beta: " + text, values,
                    "W_4 must have the largest max error", worst == "cubic", "an ordering of exact lattice solves"))
    diff = 0.0
    for p in range(len(a1["beta"])):
        p2 = _panel(a2, a1["beta"][p], a1["h_over_dx"][p])
        v1, v2 = a1["fast_phase_velocity"][p], a2["fast_phase_velocity"][p2]
        diff = max(diff, float(np.nanmax(np.abs(v1 - v2) / a1["fast_exact_phase_velocity"][p])))
    rows.append(row("fast-xi-independent", "4.1.1 / Fig 1 caption",
                    "Fast-mode results with xi = 1 and xi = 1/2 are almost identical", "almost identical",
                    "max |c_f(xi = {xi_a:g}) - c_f(xi = {xi_b:g})| / c_f = {diff:.2f} % (all panels, kernels, angles)",
                    {"xi_a": 1.0, "xi_b": 0.5, "diff": 100 * diff, "tol": 100 * FIG1_RESOLVED}, "{tol:g} %",
                    diff <= FIG1_RESOLVED, "almost identical: below what Fig 1 resolves (row fast-h12-gaussian-exact)"))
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


def _slow_line(scan, beta, h):
    """One line width (in c) of the slow-mode panel (beta, h): the panel shows 0 to above every stable curve."""
    p = _panel(scan, beta, h)
    return speed_line(np.where(scan["slow_stable"][p], scan["slow_phase_velocity"][p], np.nan),
                      scan["slow_exact_phase_velocity"][p])


def _slow_angle_error(scan, beta, h, kernel):
    """max over the stable angles of |c_s,num - c_s| / c, and the angle where it is reached."""
    p, q = _panel(scan, beta, h), scan.spec["kernels"].index(kernel)
    stable = scan["slow_stable"][p, q]
    err = np.abs(scan["slow_phase_velocity"][p, q] - scan["slow_exact_phase_velocity"][p, q])[stable]
    j = int(np.argmax(err))
    return float(err[j]), float(scan["theta"][stable][j])


def slow_mode_claims(a1, a2):
    """Slow-mode rows. Errors are taken at theta = 0, the sound wave along B0 whose dispersion eq 33
    explains them (the exact slow speed there is c, so an error in units of c_s is one in units of c and
    compares with a line width of the panel); near theta = pi/2 the exact slow speed goes to 0 and several
    kernels are weakly unstable there, which each row reports as a note. Fig 3's 'correct' is checked
    over every stable angle."""
    rows = []
    kernels = a1.spec["kernels"]
    e = {(b, h): _slow_errors(a1, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    lw = {(b, h): _slow_line(a1, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    p, q = _panel(a1, 0.1, 1.0), kernels.index("cubic")
    r0 = float(a1["slow_ratio"][p, q, 0])
    seen = SEEN_LINES * lw[(0.1, 1.0)]
    rows.append(row("slow-h1-b01-cubic-low", "4.1.2 / Fig 2a",
                    "h = dx, beta = 0.1: W_4 slow-mode speeds are significantly underestimated",
                    "c_s,num < c_s, visibly", "W_4 c_s,num/c_s at theta = {theta:g}: {ratio:.3f}",
                    {"theta": a1["theta"][0], "ratio": r0, "lim": 1 - seen, "lw": 100 * lw[(0.1, 1.0)]},
                    "ratio < {lim:.3f}", bool(np.isfinite(r0) and r0 < 1 - seen),
                    "significantly: below the exact curve by more than three line widths of Fig 2a "
                    "(one line width {lw:.2f} % of c)"))
    p = _panel(a1, 0.01, 1.0)
    frac = 1.0 - float(np.mean(a1["slow_stable"][p, q]))
    at_zero = not a1["slow_stable"][p, q, 0]
    rows.append(row("slow-h1-b001-cubic-unstable", "4.1.2 / Fig 2b",
                    "h = dx, beta = 0.01: W_4 leads to a numerical instability", "unstable",
                    "W_4 slow mode unstable at {frac:.2f} % of the angles, theta = {theta:g} included: "
                    + ("yes" if at_zero else "no"), {"frac": 100 * frac, "theta": a1["theta"][0]},
                    "unstable at theta = 0", at_zero, "the sign of omega^2 of an exact lattice solve"))
    parts, values = [], {}
    for p, panel in enumerate(a1.spec["panels"]):
        for q, kernel in enumerate(kernels):
            bad = ~a1["slow_stable"][p, q]
            b, h = panel["beta"], panel["h_over_dx"]
            if bad.any() and (kernel, b, h) != ("cubic", 0.01, 1.0):
                name = SHORT.get(kernel, kernel)
                fb, fh, ft = key(name, "beta", b), key(name, "h", b, h), key(name, "theta", b, h)
                parts.append(f"{name} (beta={{{fb}:g}}, h={{{fh}:g}}dx) theta >= {{{ft}:.2f}}")
                values.update({fb: b, fh: h, ft: float(a1["theta"][bad].min())})
    rows.append(finding("slow-instability-where", "4.1.2 / Fig 2",
                        "At |k| = 1e-3 pi/dx, xi = 1 the text names one slow-mode instability, W_4 at h = dx, "
                        "beta = 0.01 (row slow-h1-b001-cubic-unstable); it says nothing of the other panels",
                        "not stated", "unstable besides: " + (", ".join(parts) or "none"), values or {"none": 0},
                        "a finding: wedges of unstable angles that reach theta = pi/2, where the exact slow "
                        "speed goes to 0"))
    seen01, lw001 = SEEN_LINES * lw[(0.1, 1.0)], lw[(0.01, 1.0)]
    ok = all(e[(0.1, 1.0)][k] > seen01 for k in ("gaussian", "truncated-gaussian"))
    ok = ok and all(e[(0.01, 1.0)][k] > e[(0.1, 1.0)][k] + lw001 for k in SMOOTH)
    t1, v1 = _kernel_percents({k: e[(0.1, 1.0)][k] for k in SMOOTH}, "err_b0p1")
    t2, v2 = _kernel_percents({k: e[(0.01, 1.0)][k] for k in SMOOTH}, "err_b0p01")
    tu, vu = _unstable_angles(a1, 0.01, 1.0)
    rows.append(row("slow-h1-smooth-large", "4.1.2 / Fig 2a,b",
                    "h = dx: even W_G, W_tG, W_6 have significantly large slow-mode errors, worse for smaller beta "
                    "(W_6 better at beta = 0.1)",
                    "large (W_G, W_tG) and growing as beta falls (all three)",
                    "|c_s,num/c_s - {one:g}| at theta = {theta:g}, beta = {beta_a:g}: " + t1
                    + "; beta = {beta_b:g}: " + t2 + tu,
                    {"one": 1, "theta": 0, "beta_a": 0.1, "beta_b": 0.01, **v1, **v2, **vu,
                     "seen": 100 * seen01, "lw": 100 * lw001},
                    "> {seen:.2f} % at beta = 0.1 for W_G, W_tG; larger at 0.01 by > {lw:.2f} % for each", ok,
                    "significantly: three line widths of Fig 2a; worse: by more than one line width of Fig 2b"))
    best = min(e[(0.1, 1.0)], key=e[(0.1, 1.0)].get)
    t1, v1 = _kernel_percents(e[(0.1, 1.0)], "err")
    tu, vu = _unstable_angles(a1, 0.1, 1.0)
    rows.append(row("slow-h1-b01-quintic-best", "4.1.2 / Fig 2a",
                    "h = dx, beta = 0.1: only W_6 gives a better slow-mode result", "W_6 best",
                    "at theta = {theta:g}: " + t1 + tu, {"theta": 0, **v1, **vu, "lw": 100 * lw[(0.1, 1.0)]},
                    "W_6 must have the smallest error", best == "quintic",
                    "an ordering of exact lattice solves (Fig 2a's line width: {lw:.2f} % of c)"))
    lw_c = max(lw[(0.1, 1.0)], lw[(0.1, 1.2)])
    improved = {k: e[(0.1, 1.2)][k] < e[(0.1, 1.0)][k] - lw_c for k in kernels}
    ok = all(improved[k] for k in SMOOTH) and not improved["cubic"]
    t1, v1 = _kernel_percents(e[(0.1, 1.2)], "err_h1p2")
    t2, v2 = _kernel_percents(e[(0.1, 1.0)], "err_h1")
    tu, vu = _unstable_angles(a1, 0.1, 1.2, label="panel")
    tu1, vu1 = _unstable_angles(a1, 0.1, 1.0, label="panel")
    p1, p12 = _panel(a1, 0.1, 1.0), _panel(a1, 0.1, 1.2)
    now_stable = [SHORT[k] for q, k in enumerate(kernels)
                  if a1["slow_stable"][p12, q].all() and not a1["slow_stable"][p1, q].all()]
    steadied = f"; at h = 1.2 dx {' and '.join(now_stable)} stable at every angle" if now_stable else ""
    q6 = kernels.index("quintic")
    mean6 = {h: float(np.mean(np.abs(a1["slow_phase_velocity"][p, q6] - a1["slow_exact_phase_velocity"][p, q6])
                              [a1["slow_stable"][p, q6]])) for h, p in ((1.0, p1), (1.2, p12))}
    steadied += "; W_6's mean error over its stable angles: {mean6_1:.2f} % (h = dx), {mean6_12:.2f} % (h = 1.2 dx)"
    rows.append(row("slow-b01-larger-h", "4.1.2 / Fig 2c",
                    "beta = 0.1: h = 1.2 dx improves the smoother kernels, not W_4",
                    "W_G, W_tG, W_6 improve; W_4 does not",
                    "at theta = {theta:g}, h = {h_a:g} dx: " + t1 + " (h = dx: " + t2 + ")" + tu + tu1 + steadied,
                    {"theta": 0, "h_a": 1.2, **v1, **v2, **vu, **vu1, "lw": 100 * lw_c,
                     "mean6_1": 100 * mean6[1.0], "mean6_12": 100 * mean6[1.2]},
                    "error smaller at h = 1.2 dx by > {lw:.2f} % for each smooth kernel, not for W_4", ok,
                    "improves: by more than one line width of Figs 2a, 2c"))
    lw_d = max(lw[(0.1, 1.2)], lw[(0.01, 1.2)])
    worse = {k: e[(0.01, 1.2)][k] > e[(0.1, 1.2)][k] + lw_d for k in kernels}
    ok = not worse["gaussian"] and all(worse[k] for k in kernels if k != "gaussian")
    t1, v1 = _kernel_percents(e[(0.01, 1.2)], "err_b0p01")
    t2, v2 = _kernel_percents(e[(0.1, 1.2)], "err_b0p1")
    tu, vu = _unstable_angles(a1, 0.01, 1.2)
    rows.append(row("slow-h12-b001-worse-except-gaussian", "4.1.2 / Fig 2d",
                    "h = 1.2 dx, beta = 0.01: slow-mode errors become worse, except for W_G", "all worse but W_G",
                    "at theta = {theta:g}, beta = {beta_a:g}: " + t1 + " (beta = {beta_b:g}: " + t2 + ")" + tu,
                    {"theta": 0, "beta_a": 0.01, "beta_b": 0.1, **v1, **v2, **vu, "lw": 100 * lw_d},
                    "error grows from beta = 0.1 to 0.01 by > {lw:.2f} % for every kernel except W_G", ok,
                    "worse: by more than one line width of Figs 2c, 2d (Fig 2d shows W_4 up to 4.5 c)"))
    gerr, _ = _slow_angle_error(a1, 0.1, 1.2, "gaussian")
    p, q = _panel(a1, 0.1, 1.2), kernels.index("gaussian")
    stable = a1["slow_stable"][p, q]
    values = {"err": 100 * gerr, "seen": 100 * SEEN_LINES * lw[(0.1, 1.2)]}
    note = ""
    if (~stable).any():
        note, values["theta_unstable"] = "; unstable for theta >= {theta_unstable:.3f}", a1["theta"][~stable].min()
    rows.append(row("slow-h12-gaussian-long-wave", "4.2 (on Fig 2c)",
                    "The Gaussian at h = 1.2 dx, beta = 0.1 reproduces the correct slow speed at long wavelength",
                    "correct", "W_G max over stable angles of |c_s,num - c_s|/c: {err:.2f} %" + note, values,
                    "{seen:.2f} % of c", gerr <= SEEN_LINES * lw[(0.1, 1.2)],
                    "correct: within three line widths of Fig 2c"))
    parts, values, ok, cubic_worst, smooth_worst = [], {"theta": 0}, True, 0.0, 0.0
    for b in (0.1, 0.01):
        for h in (1.0, 1.2):
            seen = SEEN_LINES * _slow_line(a2, b, h)
            errs = {k: _slow_angle_error(a2, b, h, k) for k in kernels}
            pk = key("b", b, "h", h)
            text = f"(beta={{{pk}_b:g}}, h={{{pk}_h:g}}) "
            values.update({f"{pk}_b": b, f"{pk}_h": h, f"{pk}_seen": 100 * seen})
            for k, (err, theta) in errs.items():
                name = SHORT[k]
                values.update({key(pk, name): 100 * err, key(pk, name, "theta"): theta})
                text += f"{name} {{{key(pk, name)}:.2f}} % at {{{key(pk, name, 'theta')}:.2f}}, "
            tu, vu = _unstable_angles(a2, b, h)
            parts.append(text + f"three line widths {{{pk}_seen:.2f}} %" + tu.replace(";", ","))
            values.update(vu)
            smooth = max(errs[k][0] for k in SMOOTH)
            ok &= smooth <= seen and errs["cubic"][0] >= smooth
            smooth_worst, cubic_worst = max(smooth_worst, smooth), max(cubic_worst, errs["cubic"][0])
    e2 = {(b, h): _slow_errors(a2, b, h) for b in (0.1, 0.01) for h in (1.0, 1.2)}
    values.update(smooth=100 * smooth_worst, cubic=100 * cubic_worst,
                  smooth0=100 * max(e2[c][k] for c in e2 for k in SMOOTH), cubic0=100 * max(e2[c]["cubic"] for c in e2))
    rows.append(row("slow-xi-half-correct", "4.1.2 / Fig 3",
                    "xi = 1/2: all kernels give the correct slow-mode speeds, W_4 with relatively large errors",
                    "correct; W_4 largest",
                    "max over the stable angles of |c_s,num - c_s|/c (and the angle): " + "; ".join(parts)
                    + ". Over the four panels: smooth kernels {smooth:.2f} %, W_4 {cubic:.2f} %; at theta = {theta:g}: "
                    "smooth kernels {smooth0:.2f} %, W_4 {cubic0:.2f} %", values,
                    "smooth kernels within three line widths of their panel at every stable angle; W_4 largest", ok,
                    "correct: three line widths of Fig 3's panel (0 to 1.05 times its largest speed). The largest "
                    "errors lie beside the unstable wedges near theta = pi/2, where the exact slow speed goes to 0"))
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
                    "(1 - beta)/2", text, values, "1e-6", worst <= 1e-6 and not n_missing,
                    "eq 26 is exact: 1e-6 is far above the bracket its root is found to (1e-13) and round-off"))
    kernels, hs, betas = list(st["kernels"]), st["h_over_dx"], st["beta"]
    m = int(np.argmin(betas))
    top = float(np.nanmax(st["xi_min"][:, :, m]))
    rows.append(row("xi-half-stabilises", "3.1.1 / eq 26",
                    "In the strong-field limit xi = 1/2 is large enough to stabilise SPM (the compressible mode "
                    "at k = (pi/dx, 0), eq 26)", "xi_min < 1/2",
                    "at beta = {beta:g}: largest xi_min over {n:g} (kernel, h) = {top:.6f}",
                    {"beta": betas[m], "n": len(kernels) * len(hs), "top": top}, "xi_min < 1/2", top < 0.5,
                    "an inequality between two exact roots"))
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
    values.update(n_bad=len(bad), n_trans=len(trans), n_all=len(kernels) * len(hs))
    rows.append(finding("stability-beyond-eq26", "3.1.1",
                        "Eq 26 is the stability of one mode, the compressible one at k = (pi/dx, 0); the paper "
                        "says nothing of the rest of the (kx, ky) plane or of the transverse mode",
                        "not stated", ours, values,
                        "a finding: just above xi_min other wavenumbers stay unstable for {n_bad:g} of the {n_all:g} "
                        "(kernel, h), and the transverse mode at the Nyquist wavenumber for {n_trans:g} at any xi"))
    return rows


# -- maps (Figs 4, 5, 12) -----------------------------------------------------------------------------

def _stable_ratio(scan, mode, i):
    return np.where(scan[f"{mode}_stable"][i], scan[f"{mode}_ratio"][i], np.nan)


def largest_rise(v) -> tuple[float, int]:
    """How far v climbs back above its running minimum, outward along the samples (0 for a non-increasing v),
    and the sample where that rise is largest (NaN samples skipped). A rise is judged against a colour step or
    a line width, so it is the climb from the lowest value before it, not the step between two samples."""
    v = np.asarray(v, dtype=float)
    up = v - np.fmin.accumulate(v)
    if not np.isfinite(up).any() or np.nanmax(up) <= 0:
        return 0.0, -1
    j = int(np.nanargmax(up))
    return float(up[j]), j


def _ray_rise(scan, mode, i, n_rays=19, n_k=60):
    """Largest rise (largest_rise) of c_num/c along rays from the origin, theta in [0, pi/2], |k| up to 1 (map data)."""
    interp = RegularGridInterpolator((scan["kx"], scan["ky"]), _stable_ratio(scan, mode, i),
                                     bounds_error=False, fill_value=np.nan)
    k0 = abs(scan["kx"][0] - scan["kx"][1])
    k = np.linspace(k0, 1.0 - k0 / 2, n_k)
    rise, where = 0.0, None
    for theta in np.linspace(0.0, np.pi / 2, n_rays):
        r, j = largest_rise(interp(np.stack([k * np.cos(theta), k * np.sin(theta)], axis=-1)))
        if r > rise:
            rise, where = r, (float(theta), float(k[j]))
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


def _colour_step(*maps) -> float:
    """One colour step of a colour bar spanning the finite values of `maps`."""
    finite = np.concatenate([m[np.isfinite(m)] for m in maps])
    return COLOUR_STEP * float(finite.max() - finite.min())


def map_claims(ms, mm, line):
    rows = []
    i1, i2 = _xi_index(ms, 1.0), _xi_index(ms, 0.5)
    r1, r2 = _stable_ratio(ms, "fast", i1), _stable_ratio(ms, "fast", i2)
    step4 = _colour_step(r1, r2)
    parts, values = [], {"step": step4}
    for xi, i in ((1.0, i1), (0.5, i2)):
        text, vals = _rise_text(*_ray_rise(ms, "fast", i), key("xi", xi))
        parts.append(f"xi = {{{key('xi', xi, 'value')}:g}}: " + text)
        values.update({key("xi", xi, "value"): xi, **vals})
    ok = all(values[key("xi", xi, "rise")] <= step4 for xi in (1.0, 0.5))
    rows.append(row("fig4-monotone", "4.2 / Fig 4",
                    "c_f,num/c_f peaks at the origin and decreases monotonically with |k| at all theta (both xi)",
                    "monotone", "; ".join(parts), values, "rise <= {step:.3f} along 19 rays", ok,
                    "monotone as a colour map shows it: no rise of one colour step (a tenth of Fig 4's colour range)"))
    gx, gy = np.meshgrid(ms["kx"], ms["ky"], indexing="ij")
    th = np.arctan2(np.abs(gy), np.abs(gx))
    kk = np.hypot(gx, gy)
    diff = np.abs(r1 - r2)
    big = (diff > step4) & np.isfinite(diff)
    k_read = 0.5 - 0.05
    lower = bool(np.all((r2 <= r1 + 1e-12)[big])) if big.any() else True
    inner = float(np.nanmax(np.where(kk < k_read, diff, np.nan)))
    values = {"k_read": k_read, "inner": inner, "step": step4, "theta_lim": np.pi / 4}
    where = "no cell differs by a colour step"
    ok = lower
    if big.any():
        where = "cells differing by more have |k| >= {k_big:.3f}, theta <= {theta_big:.2f}"
        values.update(k_big=kk[big].min(), theta_big=th[big].max())
        ok &= kk[big].min() >= k_read and th[big].max() < np.pi / 4
    rows.append(row("fig4-xi-difference", "4.2 / Fig 4",
                    "xi = 1 and 1/2 differ only where |k| dx/pi > 0.5 and theta ~ 0, with xi = 1/2 declining faster",
                    "|k| > 0.5, theta ~ 0", "one colour step: {step:.3f}; " + where
                    + "; max difference inside |k| < {k_read:g}: {inner:.3f}; xi = {xi_b:g} lower there: "
                    + ("yes" if lower else "no"), {**values, "xi_b": 0.5},
                    "cells differing by a colour step at |k| >= {k_read:g}, theta < {theta_lim:.3f}; xi = 1/2 lower there",
                    ok, "'differ' on a colour map: by one colour step (a tenth of Fig 4's colour range); "
                    "'> 0.5' read to one decimal: from 0.45; 'theta ~ 0': nearer the kx axis than the ky axis"))
    peak, k_peak, theta_peak = (float(ms[f"slow_peak_{f}"][i1]) for f in ("ratio", "k", "theta"))
    n = len(ms["kx"])
    j0 = int(np.argmin(np.abs(line["theta"])))
    k_cross = float(line["exchange_k"][_xi_index(line, 1.0), j0])
    step5 = _colour_step(_stable_ratio(ms, "slow", i1))
    rows.append(row("fig5a-peak-value", "4.2 / Fig 5a",
                    "xi = 1: c_s,num/c_s has an off-centre maximum ~ 2.5 times the exact value", "~ 2.5",
                    "{peak:.4g}: the maximum of the slow branch, refined with the solver (Nelder-Mead in |k|, theta) "
                    "from the best node of the {n:g} x {n:g} map", {"peak": peak, "n": n, "step": step5},
                    "2.5 +- {step:.3f}", abs(peak - 2.5) <= step5,
                    "a value read off a colour map: one colour step of Fig 5a (a tenth of its colour range)"))
    where = {"n": n, "k": k_peak, "theta": theta_peak, "k_cross": k_cross}
    rows.append(row("fig5a-peak-location", "4.2 / Fig 5a",
                    "... reached around |k| dx/pi ~ 0.4, in the direction parallel to B0 (theta ~ 0)",
                    "|k| ~ 0.4, theta ~ 0",
                    "|k| dx/pi = {k:.4f}, theta = {theta:.4f} rad: on the kx axis, where the two branches cross "
                    "(Fig 6a: {k_cross:.4f})", where, "|k| 0.4 +- 0.1, theta < 0.1 rad",
                    abs(k_peak - 0.4) <= 0.1 and theta_peak < 0.1,
                    "'~ 0.4' quoted to one decimal: +- one unit of it; 'theta ~ 0' likewise"))
    r5b = _stable_ratio(ms, "slow", i2)
    step5b = _colour_step(r5b)
    text, values = _rise_text(*_ray_rise(ms, "slow", i2), "slow")
    values["step"] = step5b
    rows.append(row("fig5b-monotone", "4.2 / Fig 5b",
                    "xi = 1/2: c_s,num/c_s decreases monotonically with |k| from the centre", "monotone",
                    text, values, "rise <= {step:.3f} along 19 rays", values["slow_rise"] <= step5b,
                    "monotone as a colour map shows it: no rise of one colour step (a tenth of Fig 5b's colour range)"))
    mv, mk, mt = (float(mm[f"slow_peak_{f}"][0]) for f in ("ratio", "k", "theta"))
    ok = mk > 0.1 and mt < 0.1 and abs(mk - k_peak) <= 0.1 and abs(mv - peak) <= step5
    rows.append(row("fig12-morris-like-fig5a", "6.2 / Fig 12",
                    "The Morris formulation's slow mode behaves like SPM_corr with xi = 1: an off-centre peak near theta ~ 0",
                    "as Fig 5a", "Morris peak {mv:.4g} at |k| dx/pi = {mk:.4f}, theta = {mt:.4f} "
                    "(Fig 5a: {peak:.4g} at {k:.4f}, theta = {theta:.4f})",
                    {"mv": mv, "mk": mk, "mt": mt, "peak": peak, "k": k_peak, "theta": theta_peak, "step": step5},
                    "off-centre (|k| > 0.1), theta < 0.1; |k| within 0.1 and value within {step:.3f} of Fig 5a", ok,
                    "'quite similar' colour maps: the peak within one colour step of Fig 5a and one unit of a "
                    "one-decimal |k| reading"))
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
                    f"{IDENTITY_TOL:g}", d <= IDENTITY_TOL, "round-off: two sums of the same terms"))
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
                    abs(k_meet - 0.4) <= 0.1 and abs(k_switch - 0.4) <= 0.1, "'~ 0.4' quoted to one decimal: +- one unit of it"))
    lw6 = [speed_line(line["fast_phase_velocity"][i], line["slow_phase_velocity"][i]) for i in (i1, i2)]
    cv = compressible_phase_velocity(line["fast_phase_velocity"][i1, j0], line["fast_compressible"][i1, j0],
                                     line["slow_phase_velocity"][i1, j0], line["slow_compressible"][i1, j0])
    cmin = float(np.nanmin(cv))
    clear = np.flatnonzero(cv > 1.0 + lw6[0])
    values = {"k_min": line["k"][0], "k_max": line["k"][-1], "cmin": cmin, "lw": lw6[0],
              "k_clear": line["k"][clear[0]] if clear.size else np.nan}
    rows.append(row("fig6a-supersonic", "4.2 / Fig 6a",
                    "xi = 1: the compressible ('real' slow) mode is supersonic (> c) at all wavenumbers",
                    "> c everywhere", "min over |k| in [{k_min:g}, {k_max:g}] of its phase velocity: {cmin:.4f} c, at "
                    "the longest wave, where the excess over c is the Gaussian's long-wave lattice error (row "
                    "slow-h12-gaussian-long-wave), below one line width of Fig 6a ({lw:.3f} c); above c by more than "
                    "a line width from |k| dx/pi = {k_clear:.3f}", values, "> 1", cmin > 1.0,
                    "'> c' as the solver computes it (exact); Fig 6a itself resolves only {lw:.3f} c"))
    rise, _ = largest_rise(line["slow_phase_velocity"][i2, j0])
    rows.append(row("fig6b-slow-monotone", "4.2 / Fig 6b",
                    "xi = 1/2: the slow-mode phase velocity decreases monotonically with k",
                    "monotone", "largest rise along k: {rise:.2e}", {"rise": rise, "lw": lw6[1]}, "<= {lw:.3f} c",
                    rise <= lw6[1], "monotone as Fig 6b shows it: no rise of one line width"))
    parts, values = [], {}
    for j, theta in enumerate(line["theta"]):
        for xi in (1.0, 0.5):
            k_x, _, k_s = _exchange(line, xi, theta)
            fk, fs, ft, fx = key("k", xi, theta), key("switch", xi, theta), key("theta", j), key("xi", xi)
            parts.append(f"theta = {{{ft}:g}}, xi = {{{fx}:g}}: {{{fk}:.4f}} (switch {{{fs}:.4f}})")
            values.update({fk: k_x, fs: k_s, ft: theta, fx: xi})
    jt = int(np.argmax(line["theta"]))
    k1, k2 = _exchange(line, 1.0, line["theta"][jt])[0], _exchange(line, 0.5, line["theta"][jt])[0]
    values["lw_k"] = LINE
    rows.append(row("fig6b-exchange-later", "4.2 / Fig 6",
                    "The mode exchange occurs at larger k for xi = 1/2 than for xi = 1. Exchange: the |k| of closest "
                    "approach of the two branches, where c_f,num - c_s,num is smallest (at theta = 0 they cross); "
                    "in brackets the |k| where the branch with the larger eigenvector projection on k changes",
                    "k(xi=1/2) > k(xi=1)", "; ".join(parts), values,
                    "larger by more than {lw_k:g} (one line width of the |k| axis) at the largest theta",
                    k2 > k1 + LINE, "later as Fig 6 shows it: by more than one line width of its |k| axis (0 to 1)"))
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
                    {"beta_min": beta.min(), "beta_max": beta.max(), "n": len(beta)}, "strict", increasing,
                    "an ordering of exact lattice solves"))
    low = beta <= 0.01 * (1 + 1e-9)
    dev = float(np.nanmax(np.abs(vmax[low] / ca[low] - 0.5))) / 0.5
    # Fig 7 is logarithmic in v: one line width is LINE of the decades it spans, a factor 10**(LINE * decades)
    decades = float(np.log10(np.nanmax(vmax) / np.nanmin(vmax)))
    tol = 10 ** (LINE * 1.05 * decades) - 1
    parts, values, sampled = [], {"dev": 100 * dev, "beta_low": 0.01, "tol": 100 * tol, "decades": decades}, True
    for b in (0.1, 0.01, 0.001):
        v, hit = _at_beta(bs, "max_compressible_phase_velocity", b)
        sampled &= hit
        fb, ff, fv = key("beta", b), key("v_over_ca", b), key("v_max", b)
        parts.append(f"{{{ff}:.4f}} at beta = {{{fb}:g}} (v_max = {{{fv}:.3f}} c)")
        values.update({fb: b, ff: v / np.sqrt(2 / b), fv: v})
    note = "" if sampled else " (log-interpolated between scanned beta)"
    rows.append(row("fig7-ca-half", "4.2 / Fig 7", "For low beta the maximum is well fitted by c_a/2 (constant h, the "
                    "paper's analysis; variable h: row variable-h-conclusions)", "c_a/2",
                    "v_max/c_a = " + ", ".join(parts) + note + "; for beta <= {beta_low:g} within {dev:.2f} % of one half",
                    values, "{tol:.2f} %", dev <= tol,
                    "well fitted: on the dashed line within one line width of Fig 7's log axis ({decades:.2f} decades)"))
    v, hit = _at_beta(bs, "max_compressible_phase_velocity", 0.01)
    rows.append(row("sec52-beta001-seven", "5.2 (uses Fig 7)",
                    "For beta = 0.01 the maximum compressible phase velocity is ~ c_a/2 ~ 7 (constant h, Fig 7; the "
                    "colliding flows' variable h: row collide-b0.01-xi1-upstream-variable-h)", "~ 7",
                    "{v:.4g} c (c_a/2 = {ca_half:.4g} c)" + ("" if hit else " (log-interpolated between scanned beta)"),
                    {"v": v, "ca_half": np.sqrt(2 / 0.01) / 2}, "7 +- 1", abs(v - 7) <= 1,
                    "'~ 7' quoted to one digit: +- one unit of it"))
    return rows


def variable_h_claims(bs, bs_v, st_v):
    """What a variable h (grad-h, the paper's experiments' h) changes in the conclusions of the constant-h
    analysis: xi_min (eq 26) and Fig 7's c_a/2, from the variable-h jobs beside the constant-h ones."""
    dev = np.abs(st_v["xi_min"] - st_v["xi_min_paper"][None, None, :])
    values = {"one": 1, "dev": float(np.nanmax(dev)), "n": dev.size}
    parts = []
    for b in (0.1, 0.01, 0.001):
        fb, fc, fv = key("beta", b), key("const", b), key("var", b)
        values.update({fb: b, fc: _at_beta(bs, "max_compressible_phase_velocity", b)[0] / np.sqrt(2 / b),
                       fv: _at_beta(bs_v, "max_compressible_phase_velocity", b)[0] / np.sqrt(2 / b)})
        parts.append(f"{{{fv}:.3f}} c_a at beta = {{{fb}:g}} (constant h {{{fc}:.3f}})")
    kernel = SHORT.get(bs_v.spec["kernel"], bs_v.spec["kernel"])
    values["h"] = bs_v.spec["h_over_dx"]
    return [finding("variable-h-conclusions", "4.2 / Fig 7, eq 26",
                    "The paper's linear analysis holds h fixed; its experiments use a variable h (grad-h). What the "
                    "variable-h dispersion relation (symmetric xi form) changes in its conclusions",
                    "not stated (constant h only)",
                    "xi_min: max |xi_min - ({one:g} - beta)/2| = {dev:.1e} over {n:g} (kernel, h, beta), unchanged; "
                    f"the c_a/2 limit of Fig 7 ({kernel}, h = {{h:g}} dx): the maximum compressible speed along B0 is "
                    + ", ".join(parts), values,
                    "a finding from the jobs stability_variable_h and beta_scan_variable_h. So the xi = 1 argument "
                    "(harmless for Alfven Mach numbers above 1/2) becomes above about two thirds with a variable h. The "
                    "optimal xi (no O((kh)^2) error along B0) moves from 1/2 to 1/2 - beta/4 (symmetric form) or "
                    "(2 - beta)/3 (printed form, unstable at xi = 1/2), and long-wavelength sound becomes supersonic "
                    "at O((kh)^2): docs/explanation/linear-derivation.md, `python -m spmrepro.linear.variable_h`")]


LATTICE_SECTION = "3.1.1 / eq 26, other lattices"
LATTICE_XTOL = 1e-9  # the lattices job's bisection tolerance in xi (spmrepro.linear.findings.XTOL)
LATTICE_SWING = 1e-2  # (c/dx)^2: a change of omega^2 over xi in [0, 1] above which 64 ulp of |A| moves a root < 1e-9


def lattice_claims(lat):
    """Rows from the lattices job (spmrepro/linear/findings.py, docs/explanation/lattices.md): eq 26 at the
    other lattices' zone points, against (1 - beta)/2; the whole zone, the instabilities no xi cures and
    the optimal xi as findings."""
    rows = []
    names = [str(n) for n in lat["lattice"]]
    lattices = list(dict.fromkeys(names))
    n = len(names)
    sine_free_pd = (lat["point_sine_free"] == 1) & (lat["point_psi_negative"] == 0)
    swing = np.abs(lat["point_omega2_one"] - lat["point_omega2_xi0"])
    eq26 = sine_free_pd & (swing >= LATTICE_SWING)
    faint = sine_free_pd & ~eq26
    dev = np.abs(lat["point_raise_xi"] - (1 - lat["point_beta"]) / 2)
    other = (lat["point_sine_free"] == 1) & (lat["point_psi_negative"] > 0)
    values = {"dev": float(dev[eq26].max()) if eq26.any() else np.inf, "n": int(eq26.sum()), "n_all": n,
              "n_other": int(other.sum()), "tol": 2 * LATTICE_XTOL, "n_lattices": len(lattices),
              "n_faint": int(faint.sum()), "dev_faint": float(dev[faint].max()) if faint.any() else 0.0,
              "swing": LATTICE_SWING, "one": 1}
    rows.append(row("lattices-eq26-points", LATTICE_SECTION,
                    "Eq 26's threshold xi_min = (1 - beta)/2, derived where the sine sums vanish (k = (pi/dx, 0) on "
                    "the square lattice), is the threshold at the sine-free high-symmetry points of the hexagonal, sc, "
                    "bcc and fcc lattices too, with the field along a lattice axis and off it",
                    "(1 - beta)/2 (square lattice)",
                    "max |xi_min - ({one:g} - beta)/2| = {dev:.1e} at the {n:g} sine-free zone points with Psi positive "
                    "definite and omega^2 changing by at least {swing:g} (c/dx)^2 over xi, of {n_all:g} configurations "
                    "(lattice, field, kernel, h, beta) on {n_lattices:g} lattices; {dev_faint:.1e} at the {n_faint:g} "
                    "with a smaller change; at {n_other:g} sine-free points Psi has a negative eigenvalue, and as "
                    "many modes stay unstable at every xi above ({one:g} - beta)/2", values, "{tol:.0e}",
                    eq26.any() and values["dev"] <= 2 * LATTICE_XTOL,
                    "the bisection's tolerance (twice its bracket); there A = 2 T0 Psi, and -T0 is positive definite "
                    "exactly above (1 - beta)/2 (Sylvester's law of inertia: docs/explanation/lattices.md). Where omega^2 "
                    "changes by less than {swing:g} (c/dx)^2 the solver's stability tolerance (64 ulp of |A|, at most "
                    "about 1e-12 here) shifts the threshold by more than the bisection's bracket, so those are reported, "
                    "not judged"))

    window = np.isfinite(lat["window_lo"])
    parts, values = [], {"n_all": n, "n_win": int(window.sum())}
    for name in lattices:
        sel = np.array([x == name for x in names])
        fw, fz, fn = key(name, "win"), key(name, "zone"), key(name, "n")
        zone = lat["xi_min_zone"][sel & window]
        values.update({fw: int((window & sel).sum()), fn: int(sel.sum()), fz: float(zone.max()) if zone.size else 0.0})
        parts.append(f"{name} {{{fw}:g}} of {{{fn}:g}}" + (f" (xi_min up to {{{fz}:.4f}})" if zone.size else ""))
    lower = lat["lower_xi"]
    values["lower"] = float(np.nanmin(lower)) if np.isfinite(lower).any() else 1.0
    values["n_lower"] = int(np.isfinite(lower).sum())
    values["n_above_half"] = int((lat["xi_min_zone"] > 0.5).sum())
    values["half"] = 0.5
    rows.append(finding("lattices-xi-min-zone", LATTICE_SECTION,
                        "Eq 26 is the stability of one wavevector; over the whole first Brillouin zone of each lattice "
                        "the paper says nothing", "not stated",
                        "a stable window (no instability that some xi cures, anywhere in the zone sample) exists for "
                        "{n_win:g} of {n_all:g} configurations: " + "; ".join(parts) + ". In {n_lower:g} a curable "
                        "instability sets in above a lower xi instead (from xi = {lower:.4f}): then no xi is stable. Raising xi "
                        "cures every curable instability only above xi = {half:g} in {n_above_half:g}",
                        values, "a finding: results/lattices.md; zone sample and bisection in docs/explanation/lattices.md"))

    g_half = lat["incurable_growth_half"]
    parts, values = [], {"n_all": n, "n_inc": int((lat["incurable_fraction"] > 0).sum())}
    for name in lattices:
        sel = np.array([x == name for x in names])
        j = int(np.argmax(np.where(sel, g_half, -1.0)))
        fg, fh, fb = key(name, "growth"), key(name, "h"), key(name, "beta")
        values.update({fg: float(g_half[j]), fh: float(lat["h_over_dx"][j]), fb: float(lat["beta"][j])})
        kernel = SHORT.get(str(lat["kernel"][j]), str(lat["kernel"][j]))
        where = str(lat["incurable_where"][j]).strip("()").replace(", ", " ")
        where = "" if any(c.isdigit() for c in where) else f" at {where}"
        parts.append(f"{name} {{{fg}:.3f}} ({kernel}, h = {{{fh}:g}} dx, beta = {{{fb}:g}}{where})"
                     if g_half[j] > 0 else f"{name} none")
    values["half"] = 0.5
    rows.append(finding("lattices-incurable", LATTICE_SECTION,
                        "Instabilities that no xi in [0, 1] cures (omega^2 < 0 at every xi): the paper names none",
                        "not stated",
                        "present in {n_inc:g} of {n_all:g} configurations; the fastest growth sqrt(-omega^2) at "
                        "xi = {half:g} per lattice, in c/dx: " + "; ".join(parts), values,
                        "a finding: transverse modes at the zone boundary whose omega^2 does not depend on xi; "
                        "results/lattices.md lists every configuration and zone point"))

    opt, lo = lat["xi_opt"], lat["xi_lo"]
    ok = np.isfinite(opt)
    at_lo = ok & (opt - lo <= 1e-4)
    half_bad = ~np.isfinite(lat["error_half"]) & (lo <= 0.5)
    values = {"n_all": n, "n_ok": int(ok.sum()), "n_at": int(at_lo.sum()),
              "above": float(np.max(opt[ok] - lo[ok])) if ok.any() else 0.0,
              "err": 100 * float(np.median(lat["error_opt"][ok])) if ok.any() else 0.0,
              "n_1pc": int((lat["error_opt"][ok] < 0.01).sum()),
              "n_half_bad": int(half_bad.sum()), "half": 0.5, "tol": 1e-4}
    rows.append(finding("lattices-optimal-xi", "4.1.2 / other lattices",
                        "The best choice for xi is 1/2 (long wavelengths, square lattice); on the other lattices and "
                        "with the field off the axes the paper says nothing", "not stated",
                        "the xi with the smallest worst slow-mode error at long wavelengths exists in {n_ok:g} of "
                        "{n_all:g} configurations and lies within {tol:.0e} of its lower end xi_lo (the zone points' "
                        "threshold) in {n_at:g} of them (at most {above:.4f} above it); its worst error: median "
                        "{err:.2f} %, below one percent in {n_1pc:g}. At xi = {half:g} the slow mode is unstable at long wavelengths in {n_half_bad:g}",
                        values, "a finding: at xi_lo the stress T0 has no component along B0, so the long-wave lattice "
                        "error of the first term of eq 20 vanishes along B0; results/lattices.md"))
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
            + line_claims(s["lines"]) + beta_claims(s["beta_scan"])
            + variable_h_claims(s["beta_scan"], s["beta_scan_variable_h"], s["stability_variable_h"])
            + (lattice_claims(s["lattices"]) if "lattices" in s else []) + errata_rows())


def summary(rows) -> dict:
    return {v: sum(r["verdict"] == v for r in rows) for v in VERDICTS}


def summary_text(counts) -> str:
    """'36 agree, 9 disagree, 4 not stated (findings beyond the paper)'."""
    return (f"{counts['agrees']} agree, {counts['disagrees']} disagree, {counts['not stated']} not stated "
            "(findings beyond the paper)")


def covered_sections(rows) -> str:
    """The paper sections the rows are about, in order: '3.1.1, 4.1.1, 4.1.2, 4.2, 5.1, 5.2, 5.3, 6.1, 6.2'."""
    found = set()
    for r in rows:
        if r["verdict"] != "erratum":
            found.add(r["section"].split(" ")[0])
    return ", ".join(sorted(found, key=lambda n: [int(part) for part in n.split(".")]))


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


MARKDOWN_VERDICT = {"agrees": "agrees", "disagrees": "**DISAGREES**", "not stated": "*not stated*"}


def to_markdown(rows, sources) -> str:
    counts = summary(rows)
    lines = [f"# Paper claims: Iwasaki, sections {covered_sections(rows)}", "",
             f"Generated by `spmrepro pipeline claims` from {', '.join(sources)}. Do not edit by hand.", "",
             f"**{summary_text(counts)}**, plus {counts['erratum']} errata in the printed equations.", "",
             "A tolerance is the resolution of the figure the paper read its statement from (one line width is "
             f"{100 * LINE:g} % of a panel's plotted range, one colour step {100 * COLOUR_STEP:g} % of a colour bar's), "
             "or the paper's own number; the column \"tolerance from\" says which. *not stated*: a result the "
             "paper does not claim, reported as a finding.",
             "", "| id | section | paper says | paper value | ours | tolerance | tolerance from | verdict |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["verdict"] == "erratum":
            continue
        lines.append("| " + " | ".join(_cell(r[k]) for k in ("id", "section", "statement", "paper", "ours", "tolerance",
                                                                 "basis")) + f" | {MARKDOWN_VERDICT[r['verdict']]} |")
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
