"""Paper-claims rows for the particle experiments (paper §5.1-5.3, §6.1; Figs 8-11), in the form of
spmrepro.checks.claims (`row`: the `ours` text is formatted from `values`, so every number it states is one).

Every number comes from the figure-data files of `spmrepro pipeline analyse` (their `measures` and profiles),
never recomputed from snapshots. The tolerances follow claims.py: the resolution of the figure the paper read
its statement from (LINE of a panel's plotted range, COLOUR_STEP of a colour bar's), the paper's own numbers,
and, for the shock fronts, the reach of the kernel. The plotted ranges are those the figures must show:
  Fig 8   x from the pulse's centre to 2.5 c t beyond it, dv_x from 0 to 1.05 A/2;
  Fig 10  the residual of every particle of both runs of a panel (the xi = 1 run sets the range);
  Fig 11  the density of both maps (colour range min to max rho).
  Fig 9   the density from 0 to rho_2 = 16 rho_1: one line width is 0.16 rho_1, the smallest disturbance
          ahead of a shock the paper could see.
Measured noise where it is cheap: the plateau mean's standard error (particle scatter) and the difference of
the two sides' shock fronts (two samples of the settled particles); the hydrostatic residual's scatter from
particle to particle; the blast's disorder measures' sampling error (a quarter of the particles is
independent under the mirror symmetry). Where no noise is measured, the row's basis names the runs that
would measure it. The momentum the xi term injects (it does not conserve momentum) is a finding row per
experiment, collide-xi-momentum and hydro-xi-momentum; the same measures at several resolutions are
spmrepro.checks.convergence's.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..experiments.colliding_flows import AHEAD_H, DISTURBANCE_LEVEL
from ..experiments.hydrostatic import CENTRE, TAIL
from ..experiments.isolated_wave import REACH_LEVEL
from ..experiments.snapshot import read_measures
from .claims import COLOUR_STEP, LINE, SEEN_LINES, SHORT, finding, key, row

PRECURSOR_WIDTHS = 3.0
SHOCK_TOL = 0.02
MAP_SIMILAR, PAIRED_TOL, ASYMMETRY_TOL, DIVB_TOL = 0.1, 0.01, 1e-6, 1e-2
FRONT_LEVELS = (0.1, 0.2)


def _runs(scan):
    return read_measures(scan)["runs"]


def _find(scan, **match):
    """(index, run) of the first run whose parameters match, or (None, None)."""
    for i, r in enumerate(_runs(scan)):
        if all(r.get(k) == v for k, v in match.items()):
            return i, r
    return None, None


def _form(scan, variable_h=None):
    """' (constant h, xi_form symmetric)': the h mode and xi form of the runs a row tests (those of `variable_h`
    when given, else all)."""
    runs = [r for r in _runs(scan) if variable_h is None or r["variable_h"] == variable_h]
    modes = sorted({"variable h" if r["variable_h"] else "constant h" for r in runs})
    return " (" + ", ".join(modes) + ", xi_form " + ", ".join(sorted({r["xi_form"] for r in runs})) + ")"


# -- §5.1 isolated wave -----------------------------------------------------------------------------------

def _fig8_lines(scan):
    """One line width along x and along dv_x of Fig 8's panels (module docstring)."""
    return LINE * 2.5 * scan.spec["t"], LINE * 1.05 * 0.5 * scan.spec["pulse"]["amplitude"]


def _front(scan, i, level):
    """The last column of the right-moving half where |dv_x| exceeds `level` times A/2."""
    x, v = scan["x"][i], scan["vx"][i]
    right = x > scan.spec["pulse"]["centre"]
    above = np.flatnonzero(np.abs(v[right]) > level * 0.5 * scan.spec["pulse"]["amplitude"])
    return float(x[right][above[-1]]) if above.size else float("nan")


def _lobe(scan, i, x0):
    """Width of the lobe of run i's profile that holds x0: the distance between the sign changes of dv_x around it."""
    x, v = scan["x"][i], scan["vx"][i]
    zeros = x[1:][np.diff(np.sign(v)) != 0]
    j = int(np.searchsorted(zeros, x0))
    return float(zeros[j] - zeros[j - 1]) if 0 < j < len(zeros) else float("nan")


def isolated_wave_claims(scan):
    """Fig 8's rows on the constant-h runs (the scene's h, the paper's linear analysis), then the variable-h runs'
    (`variable_h_pulse_claims`)."""
    rows, form = [], _form(scan, variable_h=False)
    kernels = [k for k in SHORT if _find(scan, xi=1.0, kernel=k, variable_h=False)[1]
               and _find(scan, xi=0.5, kernel=k, variable_h=False)[1]]
    half = {k: _find(scan, xi=0.5, kernel=k, variable_h=False)[1] for k in kernels}
    one = {k: _find(scan, xi=1.0, kernel=k, variable_h=False)[1] for k in kernels}
    if not kernels:
        return rows
    lx, lv = _fig8_lines(scan)
    tx, tv = SEEN_LINES * lx, SEEN_LINES * lv
    values, parts, ok = {"tx": tx, "tv": tv}, [], True
    for k, r in half.items():
        if k == "cubic":        # the paper's own exception: "although the result with W_4 shows a slightly larger phase velocity"
            continue
        s = SHORT[k]
        values.update({key(s, "x"): r["peak_x"], key(s, "v"): r["peak_v"], key(s, "w"): r["fwhm"],
                       "w_exact": r["fwhm_exact"], "x_exact": r["peak_x_exact"], "v_exact": r["peak_v_exact"]})
        parts.append(f"{s}: peak at {{{key(s, 'x')}:.4f}}, height {{{key(s, 'v')}:.5f}}, width {{{key(s, 'w')}:.4f}}")
        ok &= (abs(r["peak_x"] - r["peak_x_exact"]) <= tx and abs(r["peak_v"] - r["peak_v_exact"]) <= tv
               and abs(r["fwhm"] - r["fwhm_exact"]) <= tx)
    rows.append(row("pulse-xi-half-keeps-shape", "5.1 / Fig 8b",
                    "xi = 1/2: no destruction of the isolated wave; it agrees with the exact solution quite well "
                    "(W_tG, W_6; W_4 in the next row)" + form,
                    "peak at x = c t = 0.6, height A/2 = 0.005",
                    "; ".join(parts) + " (exact: {x_exact:.4f}, {v_exact:.5f}, full width at half maximum {w_exact:.4f})",
                    values, "position and width within {tx:.3f}, height within {tv:.6f}", ok,
                    "quite well: three line widths of Fig 8b (x axis 2.5 c t long, dv_x axis 1.05 A/2 tall). No "
                    "seed noise (a lattice); the same runs at half the spacing would measure the resolution's share"))
    if "cubic" in half and len(half) > 1:
        values = {"cubic": half["cubic"]["peak_x"], "others": max(r["peak_x"] for k, r in half.items() if k != "cubic"),
                  "lx": lx}
        rows.append(row("pulse-xi-half-cubic-fast", "5.1 / Fig 8b",
                        "xi = 1/2: the result with W_4 shows a slightly larger phase velocity" + form,
                        "W_4 pulse ahead of the others", "peak x: W_4 {cubic:.4f}, the other kernels at most {others:.4f}",
                        values, "W_4 peak furthest ahead, by more than {lx:.3f}", values["cubic"] > values["others"] + lx,
                        "ahead as Fig 8b shows it: by more than one line width of its x axis"))
    values, parts, ok = {"level": 100 * REACH_LEVEL, "n_w": PRECURSOR_WIDTHS}, [], True
    for k, r in one.items():
        s = SHORT[k]
        values.update({key(s, "ahead"): r["reach_ahead"], key(s, "w"): r["reach_ahead"] / r["width"]})
        parts.append(f"{s} {{{key(s, 'ahead')}:.3f}} ({{{key(s, 'w')}:.1f}} w)")
        ok &= r["reach_ahead"] > (PRECURSOR_WIDTHS - math.sqrt(math.log(20.0))) * r["width"]
    rows.append(row("pulse-xi1-breaks-up", "5.1 / Fig 8a",
                    "xi = 1: with all kernels the isolated wave breaks into smaller waves that propagate at "
                    "supersonic velocities" + form, "a wave train ahead of x = c t",
                    "the {level:g} % disturbance runs ahead of the exact pulse's by " + ", ".join(parts), values,
                    "beyond x = c t + {n_w:g} w for every kernel", ok,
                    "a pulse that keeps its shape has its 5 % level 1.7 w past its peak; 3 w leaves more than a pulse "
                    "width, several line widths of Fig 8a's x axis"))
    i6, r6 = _find(scan, xi=1.0, kernel="quintic", variable_h=False)
    it, rt = _find(scan, xi=1.0, kernel="truncated-gaussian", variable_h=False)
    if i6 is not None and it is not None:
        values, parts, ok = {"lx": lx}, [], True
        for level in (REACH_LEVEL, *FRONT_LEVELS):
            f6, ft, lev, tol = (key(name, 100 * level) for name in ("f6", "ft", "lev", "tol"))
            values.update({f6: _front(scan, i6, level), ft: _front(scan, it, level), lev: 100 * level})
            values[tol] = _lobe(scan, it, values[ft]) + lx
            parts.append(f"{{{lev}:g}} % level: W_6 {{{f6}:.3f}}, W_tG {{{ft}:.3f}} (within {{{tol}:.3f}})")
            ok &= abs(values[f6] - values[ft]) <= values[tol]
        rows.append(row("pulse-xi1-quintic-like-tg", "5.1 / Fig 8a",
                        "xi = 1: the results with W_6 are almost identical to those with W_tG" + form, "almost identical",
                        "the wave train's outline, the last x where |dv_x| exceeds a level of A/2: " + "; ".join(parts)
                        + " (the main packets: row pulse-xi1-main-packets)", values,
                        "each level within one lobe of the W_tG train there plus {lx:.3f}", ok,
                        "almost identical: one line width of Fig 8a's x axis. A train of waves shorter than the print "
                        "resolves is seen by its outline, whose crossing of a level moves by whole lobes (half "
                        "wavelengths), so the outline is compared to a lobe, not the phases"))
        values = {"x6": r6["peak_x"], "v6": r6["peak_v"], "xt": rt["peak_x"], "vt": rt["peak_v"],
                  "d": r6["peak_x"] - rt["peak_x"], "n": (r6["peak_x"] - rt["peak_x"]) / lx}
        rows.append(finding("pulse-xi1-main-packets", "5.1 / Fig 8a",
                            "The paper does not compare the main packets of the W_6 and W_tG wave trains",
                            "not stated", "largest dv_x: W_6 at {x6:.3f} (height {v6:.5f}), W_tG at {xt:.3f} "
                            "(height {vt:.5f}): W_6 ahead by {d:.3f}, {n:.1f} line widths of Fig 8a", values,
                            "a finding: at xi = 1 and h = 1.2 dx the two kernels' dispersion differs at the pulse's "
                            "wavelengths, so their main packets part"))
    if "cubic" in one and len(one) > 1:
        # the main pulse's position, not the front of the wave train: that front reaches the periodic seam at
        # x = 2 for every kernel (the xi = 1 waves run at up to ~2.4 c, Fig 6a), so it cannot rank them
        values = {"cubic": one["cubic"]["peak_x"], "others": max(r["peak_x"] for k, r in one.items() if k != "cubic"),
                  "lx": lx}
        rows.append(row("pulse-xi1-cubic-fastest", "5.1 / Fig 8a",
                        "xi = 1: the isolated wave with W_4 shows a larger speed" + form, "W_4 fastest",
                        "position of the largest dv_x: W_4 {cubic:.3f}, the other kernels at most {others:.3f}", values,
                        "W_4's pulse furthest ahead, by more than {lx:.3f}", values["cubic"] > values["others"] + lx,
                        "ahead as Fig 8a shows it: by more than one line width of its x axis"))
    return rows + variable_h_pulse_claims(scan)


def variable_h_pulse_claims(scan):
    """Fig 8 with the paper's stated variable h: the xi = 1/2 shape row on the variable-h runs, and every run's peak
    against its own linear prediction (constant h: eq 20; variable h: eq V10)."""
    rows = []
    half = {k: r for k in SHORT if (r := _find(scan, xi=0.5, kernel=k, variable_h=True)[1]) and k != "cubic"}
    if not half:
        return rows
    lx, lv = _fig8_lines(scan)
    tx, tv = SEEN_LINES * lx, SEEN_LINES * lv
    values, parts, ok = {"tx": tx, "tv": tv}, [], True
    for k, r in half.items():
        s = SHORT[k]
        values.update({key(s, "x"): r["peak_x"], key(s, "v"): r["peak_v"], key(s, "w"): r["fwhm"],
                       key(s, "xl"): r["peak_x_linear"], key(s, "vl"): r["peak_v_linear"],
                       "w_exact": r["fwhm_exact"], "x_exact": r["peak_x_exact"], "v_exact": r["peak_v_exact"]})
        parts.append(f"{s}: peak at {{{key(s, 'x')}:.4f}}, height {{{key(s, 'v')}:.5f}}, width {{{key(s, 'w')}:.4f}} "
                     f"(its linear prediction: {{{key(s, 'xl')}:.4f}}, {{{key(s, 'vl')}:.5f}})")
        ok &= (abs(r["peak_x"] - r["peak_x_exact"]) <= tx and abs(r["peak_v"] - r["peak_v_exact"]) <= tv
               and abs(r["fwhm"] - r["fwhm_exact"]) <= tx)
    rows.append(row("pulse-xi-half-keeps-shape-variable-h", "5.1 / Fig 8b",
                    "xi = 1/2: no destruction of the isolated wave; it agrees with the exact solution quite well, "
                    "with the variable h the paper's experiments use (sec 2)" + _form(scan, variable_h=True),
                    "peak at x = c t = 0.6, height A/2 = 0.005",
                    "; ".join(parts) + " (exact: {x_exact:.4f}, {v_exact:.5f}, full width at half maximum {w_exact:.4f})",
                    values, "position and width within {tx:.3f}, height within {tv:.6f}", ok,
                    "as row pulse-xi-half-keeps-shape. The linear prediction of the variable-h scheme itself lies "
                    "below and ahead of the exact pulse: the grad-h terms change the dispersion at |k| h ~ 1/3"))
    values, parts = {"amp": scan.spec["pulse"]["amplitude"], "level": 100 * REACH_LEVEL}, []
    for xi in (0.5, 1.0):
        for variable in (False, True):
            for k, s in SHORT.items():
                _, r = _find(scan, xi=xi, kernel=k, variable_h=variable)
                if not r:
                    continue
                tag = key(s, "v" if variable else "c", xi)
                values[key(tag, "xi")] = xi
                text = f"{'variable' if variable else 'constant'} h, xi = {{{key(tag, 'xi')}:g}}, {s}: "
                if xi == 0.5:
                    values.update({key(tag, "dx"): r["peak_x"] - r["peak_x_linear"],
                                   key(tag, "dv"): 100 * (r["peak_v"] / r["peak_v_linear"] - 1)})
                    text += f"peak {{{key(tag, 'dx')}:+.4f}}, {{{key(tag, 'dv')}:+.1f}} %"
                else:
                    values[key(tag, "front")] = r["reach_ahead"] - r["reach_ahead_linear"]
                    text += f"front {{{key(tag, 'front')}:+.3f}}"
                parts.append(text)
    rows.append(finding("pulse-linear-prediction", "5.1 / Fig 8",
                        "The paper compares Fig 8 with the exact pulse, not with the linear prediction of the scheme "
                        "(the lattice modes of the initial pulse evolved with the scheme's omega(k))",
                        "not stated", "run minus its own linear prediction: the peak's position and relative height "
                        "(xi = 1/2), the {level:g} % front (xi = 1, a broken-up train): " + "; ".join(parts)
                        + " (amplitude A = {amp:g})", values,
                        "a finding: each run follows its own h mode's linear prediction (Fig 8's dashed lines), so the "
                        "variable-h pulse's lower, faster peak is the grad-h scheme's dispersion, not noise or "
                        "nonlinearity. What is left: the nonlinear speed c + v (a shift of about A t / 2 in x), the "
                        "leapfrog's time-step error (the prediction is exact in time), and at xi = 1 with variable h "
                        "a grid-scale noise on the wave train (largest for W_4) that the linear prediction lacks. The "
                        "h iteration's tolerance is not a cause: the variable-h W_tG peak's shortfall is 2.9 % at "
                        "1e-4 and 3.0 % at 1e-7 (docs/how-to/convergence.md)"))
    return rows


# -- §5.2 colliding flows ---------------------------------------------------------------------------------

def _offset_h(run, side=""):
    """How far the outermost 5 % density disturbance (on one side: "left", "right") is ahead of the exact shock,
    in upstream smoothing lengths."""
    return (run["disturbance_x" + (f"_{side}" if side else "")] - run["shock_x_exact"]) / run["h_upstream"]


def _visible_line(run):
    """One line width of Fig 9's density axis, 0 to rho_2, in units of rho_1: the smallest density deviation the
    paper's eye could see."""
    return LINE * run["plateau_exact"] / run["inflow_density"]


def _upstream(run):
    """A disturbance the collision sent upstream, as the paper could see it: the 5 % front beyond 4 h of the exact
    shock (either side), and a deviation there larger than one line width of Fig 9's density axis."""
    return _offset_h(run) > AHEAD_H and run["ahead_deviation"] > _visible_line(run)


def _front_basis(run):
    """The basis of the colliding-flow rows' upstream criterion: the 4 h bound and Fig 9's line width."""
    return (f"{AHEAD_H:g} h: the front of a shock with no waves ahead of it. The slab at "
            f"{run['plateau_exact']:g} raises an upstream particle's density by {100 * DISTURBANCE_LEVEL:g} % while 1/300 "
            "of its kernel's weight "
            "lies on the slab, out to 1.9 h from it for W_tG; plus one upstream particle spacing (0.83 h, the front's "
            f"granularity) and about one h of shock width. {100 * _visible_line(run):g} %: one line width of Fig 9's "
            f"density axis (0 to {run['plateau_exact']:g}), the smallest deviation the paper's eye could see; a smaller "
            "one ahead of the shock is a finding (row collide-b0.1-xi1-front). Noise: the two sides' fronts, two "
            "samples of the settled particles; the change with resolution: `snakemake --cores 2 convergence` "
            "(results/convergence.csv)")


def _front_values(run, tag):
    """The 5 % fronts on the two sides and the largest deviation beyond 4 h of one run, as row values under `tag`."""
    return {tag: run["xi"], key(tag, "hl"): _offset_h(run, "left"), key(tag, "hr"): _offset_h(run, "right"),
            key(tag, "ahead"): 100 * run["ahead_deviation"]}


def _upstream_prediction(upstream, run):
    """(max compressible speed along B0, its |k|) of the variable-h scheme at the run's beta, from the linear job
    upstream_variable_h; None when the job's scheme is not the run's (kernel, xi, h mode) or lacks its beta."""
    spec = upstream.spec
    if (spec["kernel"], float(spec["xi"]), spec.get("h_mode"), spec.get("xi_form", "symmetric"), float(spec["theta"])) \
            != (run["kernel"], run["xi"], "variable" if run["variable_h"] else "constant", run["xi_form"], 0.0):
        return None
    hit = np.flatnonzero(np.isclose(upstream["beta"], run["beta"], rtol=1e-9))
    if not hit.size:
        return None
    return float(upstream["max_compressible_phase_velocity"][hit[0]]), float(upstream["k_at_max"][hit[0]])


def _shock_front_finding(scan, form):
    """A finding row: at beta = 0.1, how far ahead of the exact shock each xi's 5 % front and its largest
    deviation beyond 4 h lie (xi = 1's shock carries a density dip ahead of it, below Fig 9a's line width)."""
    runs = [r for xi in (1.0, 0.5) if (r := _find(scan, beta=0.1, xi=xi)[1])]
    if not runs:
        return []
    values, parts = {"level": 100 * DISTURBANCE_LEVEL, "ahead_h": AHEAD_H, "seen": 100 * _visible_line(runs[0])}, []
    for r in runs:
        tag = key("xi", r["xi"])
        values.update(_front_values(r, tag))
        parts.append(f"xi = {{{tag}:g}}: {{level:g}} % fronts {{{key(tag, 'hl')}:.2f}} h and {{{key(tag, 'hr')}:.2f}} h "
                     f"ahead of the exact shock, largest deviation beyond {{ahead_h:g}} h {{{key(tag, 'ahead')}:.1f}} %")
    return [finding("collide-b0.1-xi1-front", "5.2 / Fig 9a",
                    "The paper does not describe the shock's own profile: at beta = 0.1 the xi = 1 shock carries a "
                    "density dip ahead of it" + form, "not stated",
                    "; ".join(parts) + " (one line width of Fig 9a's density axis: {seen:g} %)", values,
                    "a finding: ahead of the xi = 1 shock the density dips by several per cent a few h ahead of it, "
                    "below one line width of Fig 9a's density axis, so the paper's eye could not see it (row "
                    "collide-b0.1-both judges at that width); the dip keeps its distance in units of h at every "
                    "resolution of the convergence study, a profile moving with the shock rather than a wave sent "
                    "upstream (docs/explanation/physics.md, section 12)")]


def colliding_flows_claims(scan, upstream=None):
    """Fig 9's rows; `upstream`, the linear job upstream_variable_h, gives the fastest-signal prediction of the
    runs' own scheme (variable h) beside Fig 7's constant-h c_a/2."""
    rows, form = [], _form(scan)
    for beta, xis, section, rid in ((0.1, (1.0, 0.5), "5.2 / Fig 9a", "collide-b0.1-both"),
                                    (0.01, (0.5,), "5.2 / Fig 9b", "collide-b0.01-xi-half")):
        runs = [r for xi in xis if (r := _find(scan, beta=beta, xi=xi)[1])]
        if not runs:
            continue
        values, parts = {"beta": beta, "u": runs[0]["inflow_speed"], "ca_half": runs[0]["alfven_speed"] / 2,
                         "level": 100 * DISTURBANCE_LEVEL, "ahead_h": AHEAD_H}, []
        for r in runs:
            tag = key("xi", r["xi"])
            values.update(_front_values(r, tag))
            values.update({key(tag, "mean"): r["plateau_mean"], key(tag, "std"): r["plateau_std"],
                           key(tag, "sem"): r["plateau_std"] / math.sqrt(r["plateau_particles"]),
                           key(tag, "dev"): 100 * (r["plateau_mean"] / r["plateau_exact"] - 1),
                           key(tag, "speed"): r["disturbance_speed"]})
            parts.append(f"xi = {{{tag}:g}}: plateau {{{key(tag, 'mean')}:.2f}} +- {{{key(tag, 'std')}:.2f}} "
                         f"(mean's standard error {{{key(tag, 'sem')}:.3f}}), {{{key(tag, 'dev')}:+.2f}} %; {{level:g}} % "
                         f"fronts {{{key(tag, 'hl')}:.2f}} h and {{{key(tag, 'hr')}:.2f}} h ahead of the exact shock on "
                         f"the two sides (fastest signal {{{key(tag, 'speed')}:.2f}}), largest deviation beyond "
                         f"{{ahead_h:g}} h {{{key(tag, 'ahead')}:.1f}} %")
        ok = all(abs(r["plateau_mean"] / r["plateau_exact"] - 1) <= SHOCK_TOL and not _upstream(r) for r in runs)
        rows.append(row(rid, section, f"beta = {beta:g}, " + ("both xi" if len(runs) > 1 else "xi = 1/2")
                        + ": the shocked density agrees with the exact solution, no upstream disturbance" + form,
                        "rho_2 = 16 (within 2 % at beta = 0.01, xi = 1/2)",
                        "beta = {beta:g} (c_a/2 = {ca_half:.2f} against the inflow {u:.2f}): " + "; ".join(parts), values,
                        f"|plateau/rho_2 - 1| <= {100 * SHOCK_TOL:g} %; no deviation beyond {100 * _visible_line(runs[0]):g} % "
                        f"more than {AHEAD_H:g} h ahead of the exact shock", ok, "2 %: the paper's number (sec 5.2). " + _front_basis(runs[0])))
    rows += _shock_front_finding(scan, form)
    _, r = _find(scan, beta=0.01, xi=1.0)
    if r:
        values = {"speed": r["disturbance_speed"], "x": r["disturbance_x"], "mean": r["plateau_mean"],
                  "ca": r["alfven_speed"], "ca_half": r["alfven_speed"] / 2, "u": r["inflow_speed"],
                  "shock": r["shock_speed_upstream_frame"], "hl": _offset_h(r, "left"), "hr": _offset_h(r, "right"),
                  "ahead": 100 * r["ahead_deviation"], "ahead_h": AHEAD_H}
        rows.append(row("collide-b0.01-xi1-upstream", "5.2 / Fig 9b",
                        "beta = 0.01, xi = 1: the shock fronts broaden and small waves propagate upstream faster than "
                        "the converging velocity 3.75 (up to ~ c_a/2 ~ 7, Fig 7)" + form,
                        "upstream signal speed > 3.75, ~ c_a/2",
                        "fastest upstream signal {speed:.2f} relative to the inflow u = {u:.2f} (reaches |x| = {x:.3f}, "
                        "{hl:.1f} h and {hr:.1f} h ahead of the exact shock on the two sides; the shock alone: {shock:.2f}); "
                        "c_a/2 = {ca_half:.2f}; largest deviation beyond {ahead_h:g} h {ahead:.0f} %; "
                        "plateau {mean:.2f}", values,
                        f"front beyond {AHEAD_H:g} h of the exact shock, deviating there by more than "
                        f"{100 * _visible_line(r):g} %", _upstream(r), _front_basis(r)))
        predicted = None if upstream is None else _upstream_prediction(upstream, r)
        if predicted is not None:
            values = {"speed": r["disturbance_speed"], "pred": predicted[0], "k": predicted[1],
                      "ca_half": r["alfven_speed"] / 2, "ratio": r["disturbance_speed"] / predicted[0],
                      "ratio_ca": r["disturbance_speed"] / (r["alfven_speed"] / 2), "h": upstream.spec["h_over_dx"],
                      "xi": r["xi"]}
            rows.append(finding("collide-b0.01-xi1-upstream-variable-h", "5.2 / Fig 9b (uses Fig 7)",
                                "The paper compares the upstream waves with Fig 7's constant-h maximum (~ c_a/2); the "
                                "runs use variable h, whose linear maximum is another" + form,
                                "~ c_a/2 ~ 7 (constant h)",
                                "fastest upstream signal {speed:.2f}; the runs' own scheme (" + SHORT[r["kernel"]]
                                + ", h = {h:g} dx, variable h, xi = {xi:g}) has its fastest compressible phase speed along B0 {pred:.2f} at |k| dx/pi = "
                                "{k:.3f} (c_a/2 = {ca_half:.2f}): the signal is {ratio:.2f} of the variable-h maximum "
                                "and {ratio_ca:.2f} of c_a/2", values,
                                "a finding: with variable h the lattice carries compressible waves up to the variable-h "
                                "maximum, so c_a/2 does not bound the upstream signal; the measured front (the density "
                                "disturbance's level, row collide-b0.01-xi1-upstream) travels at a group speed and moves "
                                "with the particle resolution"))
    rows += _momentum_rows(scan, "collide-xi-momentum", "5.2 / Fig 9", "M u", "the inflow speed u", "")
    return rows


def _momentum_rows(scan, rid, section, unit, speed, y_note):
    """A finding row: the momentum |p - p_start| each run gained (the xi term does not conserve it), in `unit`."""
    runs = [r for r in _runs(scan) if np.isfinite(r.get("momentum_max", np.nan))]
    if not runs:
        return []
    values, parts = {}, []
    for r in runs:
        tag = key("xi", r["xi"], "b", r["beta"])
        values.update({key(tag, "xi"): r["xi"], key(tag, "beta"): r["beta"], key(tag, "final"): r["momentum_final"],
                       key(tag, "max"): r["momentum_max"], key(tag, "yf"): r["momentum_y_final"],
                       key(tag, "ymax"): r["momentum_y_max"]})
        parts.append(f"xi = {{{key(tag, 'xi')}:g}}, beta = {{{key(tag, 'beta')}:g}}: {{{key(tag, 'final')}:.1e}} at "
                     f"the end, at most {{{key(tag, 'max')}:.1e}} (y alone {{{key(tag, 'yf')}:.1e}}, at most "
                     f"{{{key(tag, 'ymax')}:.1e}})")
    return [finding(rid, section, "The paper does not report the momentum the xi term injects (the term does not "
                    "conserve momentum by construction)", "not stated",
                    f"momentum gained since the start, |p - p_start| / ({unit}): " + "; ".join(parts), values,
                    f"a diagnostic: M is the total mass, {speed} the scale of the flow; from the run's per-step "
                    "momentum (its history)" + y_note)]


# -- §5.3 hydrostatic -------------------------------------------------------------------------------------

def _residual_line(scan, beta):
    """One line width of Fig 10's residual panel at `beta`: LINE of the range of every particle's residual."""
    idx = [i for i, r in enumerate(_runs(scan)) if r["beta"] == beta]
    res = np.concatenate([scan["residual"][i] for i in idx])
    return LINE * float(np.nanmax(res) - np.nanmin(res))


def _residual_scatter(scan, i):
    """The particle-to-particle scatter of run i's residual in the bulk (outside the wall layer): the std of the differences
    of neighbours in x over sqrt(2), which a smooth profile (a bowl) does not enter."""
    x, res = scan["x"][i], scan["residual"][i]
    keep = np.isfinite(x) & np.isfinite(res) & (scan["wall_layer"][i] == 0)
    order = np.argsort(x[keep])
    return float(np.std(np.diff(res[keep][order])) / math.sqrt(2))


def _residual_profile(scan, i, n_bins=4):
    """The median residual of run i in n_bins equal bins of |x| from the centre to the walls: the profile's shape."""
    x, res = scan["x"][i], scan["residual"][i]
    keep = np.isfinite(x) & np.isfinite(res)
    edges = np.linspace(0.0, scan.spec["half_width"], n_bins + 1)
    which = np.clip(np.digitize(np.abs(x[keep]), edges) - 1, 0, n_bins - 1)
    return edges, [float(np.median(res[keep][which == b])) for b in range(n_bins)]


def _relaxed(runs):
    """Whether the (index, run) pairs ended by the paper's rule max|v| < 1e-3 or at the cap run.t_end, in words."""
    capped = [r for _, r in runs if r["t_end"] is not None and r["t"] >= r["t_end"] * (1 - 1e-9)]
    if not capped:
        return "every run ended by the paper's rule max|v| < 1e-3"
    return (f"{len(capped)} of the runs stopped at the cap t = {capped[0]['t_end']:g} before the paper's rule "
            "max|v| < 1e-3, so they may not be relaxed")


def hydrostatic_claims(scan):
    rows, form = [], _form(scan)
    halves = [(i, r) for b in (0.1, 0.01) for i, r in [_find(scan, beta=b, xi=0.5)] if r]
    lw = {b: _residual_line(scan, b) for b in {r["beta"] for r in _runs(scan)}}
    values = {"xc": CENTRE, "t0": TAIL}
    if halves:
        parts, ok = [], True
        for i, r in halves:
            b = key("b", r["beta"])
            values.update({b: r["beta"], key(b, "centre"): 100 * r["median_residual_centre"],
                           key(b, "tails"): 100 * r["median_residual_tails"],
                           key(b, "walls"): 100 * r["median_abs_residual_walls"],
                           key(b, "bulk"): 100 * r["median_abs_residual_bulk"], key(b, "lw"): 100 * lw[r["beta"]],
                           key(b, "wl"): r["wall_layer_from"],
                           key(b, "v"): r["v_max"], key(b, "t"): r["t"], key(b, "noise"): 100 * _residual_scatter(scan, i)})
            parts.append(f"beta = {{{b}:g}}: median residual {{{key(b, 'centre')}:+.2f}} % at the centre, "
                         f"{{{key(b, 'tails')}:+.2f}} % in the tails, median |residual| {{{key(b, 'walls')}:.2f}} % "
                         f"in the wall layer (from |x| = {{{key(b, 'wl')}:.2f}}; {{{key(b, 'bulk')}:.2f}} % in the bulk; particle scatter "
                         f"{{{key(b, 'noise')}:.2f}} %); one line width "
                         f"{{{key(b, 'lw')}:.2f}} %; ended at t = {{{key(b, 't')}:.1f}} with max|v| {{{key(b, 'v')}:.1e}}")
            edges, profile = _residual_profile(scan, i)
            shape = []
            for j, median in enumerate(profile):
                lo, hi, m = key(b, "lo", j), key(b, "hi", j), key(b, "bin", j)
                values.update({lo: edges[j], hi: edges[j + 1], m: 100 * median})
                shape.append(f"{{{m}:+.2f}} % in [{{{lo}:g}}, {{{hi}:g}}]")
            parts[-1] += "; median residual by |x|: " + ", ".join(shape)
            if r["median_residual_centre"] < 0 < r["median_residual_tails"]:
                parts[-1] += ": a bowl, the shape of the xi = 1 broadening"
            ok &= max(abs(r["median_residual_centre"]), abs(r["median_residual_tails"])) <= lw[r["beta"]]
        rows.append(row("hydro-xi-half-correct", "5.3 / Fig 10",
                        "xi = 1/2 reproduces the hydrostatic profile at beta = 0.1 and 0.01, deviating only near the "
                        "walls x = +-2" + form, "rho_eq = sech^2 x, small residual",
                        "; ".join(parts) + " (centre |x| < {xc:g}, tails |x| > {t0:g} outside the wall layer: the particles "
                        "with no mirror ghost among their neighbours)", values,
                        "centre and tails within one line width of the residual panel", ok,
                        "'deviating only near the walls': no deviation seen in the bulk, one line width of Fig 10's "
                        "residual panel, which shows every particle of both runs, so its range is that of the xi = 1 "
                        "run. A panel "
                        "cut to +-0.3 would resolve 0.6 %, and the beta = 0.01 bowl would be seen. The bowl is far "
                        "above the particles' scatter; " + _relaxed(halves)))
    for beta, panel in ((0.1, "a"), (0.01, "b")):
        _, r = _find(scan, beta=beta, xi=1.0)
        if r:
            values = {"beta": beta, "centre": 100 * r["median_residual_centre"], "tails": 100 * r["median_residual_tails"],
                      "xc": CENTRE, "t0": TAIL, "wl": r["wall_layer_from"], "lw": 100 * lw[beta]}
            rows.append(row(f"hydro-b{beta:g}-xi1-broadened", f"5.3 / Fig 10{panel}",
                            f"beta = {beta:g}, xi = 1: the density is underestimated in the centre and overestimated in "
                            "the low-density tails" + form, "centre low, tails high",
                            "beta = {beta:g}: median residual {centre:+.2f} % at the centre (|x| < {xc:g}), "
                            "{tails:+.2f} % in the tails (|x| > {t0:g}, outside the wall layer from |x| = {wl:.2f})", values,
                            "centre < -{lw:.2f} %, tails > +{lw:.2f} %",
                            values["centre"] < -values["lw"] and values["tails"] > values["lw"],
                            "under- and overestimated as Fig 10 shows it: by more than one line width of its residual "
                            "panel. The tails are where rho_eq < 0.42 rho_c (|x| > 1), short of the particles the walls "
                            "act on (a mirror ghost among their neighbours), whose deviation [I15] puts on the boundary "
                            "condition"))
    _, a = _find(scan, beta=0.1, xi=1.0)
    _, b = _find(scan, beta=0.01, xi=1.0)
    if a and b:
        values = {"b1": 0.1, "b2": 0.01, "c1": 100 * a["median_residual_centre"], "c2": 100 * b["median_residual_centre"],
                  "lw": 100 * lw[0.01]}
        rows.append(row("hydro-xi1-worse-at-low-beta", "5.3 / Fig 10",
                        "xi = 1: the broadening becomes prominent at beta = 0.01" + form, "worse at beta = 0.01",
                        "centre residual {c1:+.2f} % (beta = {b1:g}) -> {c2:+.2f} % (beta = {b2:g})", values,
                        "|centre residual| larger at the lower beta by more than {lw:.2f} %",
                        abs(values["c2"]) > abs(values["c1"]) + values["lw"],
                        "prominent as Fig 10b shows it: by more than one line width of its residual panel"))
    rows += _momentum_rows(scan, "hydro-xi-momentum", "5.3 / Fig 10", "M c", "the sound speed c",
                           "; gravity and the walls act along x, so p_y alone is the xi term's, less what the drag damps")
    return rows


# -- §6.1 blast wave --------------------------------------------------------------------------------------

def _front_pixels(rho_map, step, r):
    """Pixels within r pixels of a front: where the map changes by more than `step` inside a (2r+1)^2 window."""
    from scipy.ndimage import maximum_filter, minimum_filter

    size = 2 * r + 1
    return (maximum_filter(rho_map, size=size, mode="wrap") - minimum_filter(rho_map, size=size, mode="wrap")) > step


def blast_wave_claims(scan):
    rows, form = [], _form(scan)
    runs = _runs(scan)
    i1, r1 = _find(scan, xi=1.0)
    ih, rh = _find(scan, xi=0.5)
    if r1 and rh:
        m1, mh = scan["rho_map"][i1], scan["rho_map"][ih]
        step = COLOUR_STEP * float(scan["rho_map"].max() - scan["rho_map"].min())
        ambient = 1.0     # the density outside the blast (physics §11.4)
        blast = (np.abs(m1 - ambient) > step) | (np.abs(mh - ambient) > step)
        differ = (np.abs(m1 - mh) > step) & blast
        frac = float(differ.sum() / blast.sum())
        values = {"diff": 100 * frac, "step": step, "blast": 100 * float(blast.mean()), "tol": 100 * MAP_SIMILAR,
                  "ambient": ambient}
        for r in (1, 5):     # the share of the difference that is a front of the xi = 1 map moved by up to r pixels
            values[key("front", r)] = 100 * float((differ & _front_pixels(m1, step, r)).sum() / max(differ.sum(), 1))
            values[key("px", r)] = r
        rows.append(row("blast-xi-similar", "6.1 / Fig 11",
                        "The density map with xi = 1/2 is quite similar to that with xi = 1" + form, "quite similar",
                        "the maps differ by more than one colour step ({step:.3f} in rho) on {diff:.2f} % of the blast "
                        "(the pixels where either map departs from the ambient rho = {ambient:g} by a colour step: {blast:.1f} % "
                        "of the box); {front_1:.0f} % of those pixels lie within {px_1:g} pixel of a front of the "
                        "xi = 1 map and {front_5:.0f} % within {px_5:g}: the same structures, fronts displaced by a "
                        "few pixels", values, "<= {tol:g} % of the blast",
                        frac <= MAP_SIMILAR,
                        "a difference is seen where it is one colour step (a tenth of Fig 11's colour range); 'quite "
                        "similar', not identical: at most one pixel of the blast in ten. Not yet measured: the same "
                        "fraction between runs of one xi at 256^2 and 512^2 particles, the share of resolution"))
        # sampling error of the disorder measures: under the two mirror symmetries a quarter of the particles is
        # independent; the std of N samples has a relative error 1/sqrt(2 N), a count of n pairs sqrt(n)
        n1, nh = r1["particles"] / 4, rh["particles"] / 4
        values = {"xi1": r1["xi"], "xih": rh["xi"], "s1": r1["nn_spread"], "sh": rh["nn_spread"],
                  "p1": 100 * r1["paired_fraction"], "ph": 100 * rh["paired_fraction"],
                  "e1": r1["nn_spread"] / math.sqrt(2 * n1), "eh": rh["nn_spread"] / math.sqrt(2 * nh),
                  "q1": 100 * math.sqrt(r1["paired_fraction"] * n1) / n1, "qh": 100 * math.sqrt(rh["paired_fraction"] * nh) / nh,
                  "tol": 100 * PAIRED_TOL}
        margin = 2 * math.hypot(values["e1"], values["eh"])
        rows.append(row("blast-xi-half-no-disorder", "6.1 / Fig 11b",
                        "xi = 1/2 shows no significant particle disorder (unlike TP12's scheme), but xi = 1 is smoother"
                        + form, "no strong disorder; xi = 1 smoother",
                        "nearest-neighbour spread std(q)/mean(q): xi = {xi1:g} {s1:.4f} +- {e1:.4f}, xi = {xih:g} "
                        "{sh:.4f} +- {eh:.4f}; paired (q below one half): {p1:.3f} +- {q1:.3f} %, {ph:.3f} +- {qh:.3f} %",
                        values, "paired fraction <= {tol:g} % for xi = 1/2; spread(xi = 1) below spread(xi = 1/2) by two "
                        "standard errors", rh["paired_fraction"] <= PAIRED_TOL and r1["nn_spread"] < rh["nn_spread"] - margin,
                        "the +- are sampling errors (a quarter of the particles is independent). No run-to-run noise is "
                        "measured: the same measures at 256^2 particles and from a perturbed lattice would set the "
                        "paired-fraction tolerance, 1 % (a few pixels in a hundred of the map) until then"))
    values, parts = {"tol_a": ASYMMETRY_TOL, "tol_d": DIVB_TOL}, []
    for r in runs:
        tag = key("xi", r["xi"])
        values.update({tag: r["xi"], key(tag, "asym"): r["mirror_asymmetry"], key(tag, "mean"): r["div_B_mean"],
                       key(tag, "max"): r["div_B_max"]})
        parts.append(f"xi = {{{tag}:g}}: mirror asymmetry {{{key(tag, 'asym')}:.1e}}, h|div B|/|B| mean "
                     f"{{{key(tag, 'mean')}:.1e}}, max {{{key(tag, 'max')}:.1e}}")
    rows.append(row("blast-symmetry-divb", "6.1 / Fig 11",
                    "The blast keeps its mirror symmetry and cleaning keeps h|div B|/|B| small" + form,
                    "symmetric to noise; mean h|div B|/|B| ~ 1e-2 or below (TP12)", "; ".join(parts), values,
                    "asymmetry <= {tol_a:g} of max rho; mean h|div B|/|B| <= {tol_d:g}",
                    all(r["mirror_asymmetry"] <= ASYMMETRY_TOL and r["div_B_mean"] <= DIVB_TOL for r in runs),
                    "the set-up is mirror-symmetric, so an asymmetry is round-off grown by the flow (1e-6 leaves it "
                    "room); divergence: TP12's level with cleaning"))
    return rows


BUILDERS = {"isolated_wave": isolated_wave_claims, "colliding_flows": colliding_flows_claims,
            "hydrostatic": hydrostatic_claims, "blast_wave": blast_wave_claims}


# the linear data files a builder also reads (argument -> job name), when they are among the data
LINEAR_INPUTS = {"colliding_flows": {"upstream": "upstream_variable_h"}}
# measures the rows read that older data files lack (a data file made before the analysis measured them)
NEEDED = {"isolated_wave": ("fwhm", "fwhm_exact", "variable_h", "peak_x_linear"),
          "colliding_flows": ("disturbance_x_left", "disturbance_x_right", "variable_h", "momentum_max",
                              "settled_count", "ahead_deviation", "inflow_density"),
          "hydrostatic": ("variable_h", "momentum_max", "settled_count"), "blast_wave": ("variable_h",)}


def experiment_claims(scans: dict) -> list[dict]:
    """Rows for every experiment whose figure data is among `scans` (keyed by data-file name)."""
    rows = []
    for name, build in BUILDERS.items():
        if name in scans:
            missing = sorted({m for r in _runs(scans[name]) for m in NEEDED.get(name, ()) if m not in r})
            if missing:
                raise InputError(f"data: {name}.npz has no measure {', '.join(missing)}; remake it with "
                                 f"spmrepro pipeline analyse {name} (snakemake does: it reruns the analysis)")
            rows += build(scans[name], **{arg: scans.get(job) for arg, job in LINEAR_INPUTS.get(name, {}).items()})
    return rows
