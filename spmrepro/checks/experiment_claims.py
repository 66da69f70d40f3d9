"""Paper-claims rows for the particle experiments (paper §5.1-5.3, §6.1; Figs 8-11), in the form of
spmrepro.checks.claims (`row`: the `ours` text is formatted from `values`, so every number it states is one).

Every number comes from the figure-data files of `spmrepro pipeline analyse` (their `measures`), never recomputed.
The paper gives figures only, so each statement's words are translated into a test once, before looking
at our numbers (the dictionary of claims.py, plus the test problems of physics §11.1-11.4):
  pulse "agrees quite well": peak within 0.01 of x = c t, height within 5 % (physics §11.1), relative L1 <= 10 %;
  pulse "breaks into smaller waves that propagate at supersonic velocities": a disturbance above 5 % of the
  pulse height reaches beyond x = c t + 3 w (physics §11.1);
  shocks "agree" / "reproduce ... within an error of 2 %": |plateau/rho_2 - 1| <= 2 % (the paper's own number);
  "waves propagate upstream": the outermost 5 % density disturbance moves, relative to the inflowing gas,
  faster than the shock (u + V) by more than 4 upstream smoothing lengths over the run;
  hydrostatic "within sufficiently small error": median |rho/rho_eq - 1| <= 2 % in |x| < 1.5;
  blast "quite similar": the two maps differ by <= 5 % of the blast's own density contrast (relative L1);
  "almost identical" -> 0.5 % (claims.py).
"""
from __future__ import annotations

import math

import numpy as np

from ..experiments.snapshot import read_measures
from ..experiments.hydrostatic import CENTRE, TAIL
from ..experiments.isolated_wave import REACH_LEVEL
from .claims import SHORT, key, row

PULSE_PEAK_X, PULSE_PEAK_V, PULSE_L1 = 0.01, 0.05, 0.10
PRECURSOR_WIDTHS = 3.0
SHOCK_TOL, UPSTREAM_H = 0.02, 4.0
HYDRO_TOL = 0.02
MAP_TOL, PAIRED_TOL, ASYMMETRY_TOL, DIVB_TOL = 0.05, 0.01, 1e-6, 1e-2
IDENTICAL = 0.005


def _runs(scan):
    return read_measures(scan)["runs"]


def _find(scan, **match):
    """(index, run) of the first run whose parameters match, or (None, None)."""
    for i, r in enumerate(_runs(scan)):
        if all(r.get(k) == v for k, v in match.items()):
            return i, r
    return None, None


def _form(scan):
    return " (xi_form " + ", ".join(sorted({r["xi_form"] for r in _runs(scan)})) + ")"


# -- §5.1 isolated wave -----------------------------------------------------------------------------------

def _relative_l1(scan, run):
    """L1 error over the mean |exact| of the right-moving half."""
    exact = scan["vx_exact"][scan["x_exact"] > scan.spec["pulse"]["centre"]]
    return run["l1_error"] / float(np.mean(np.abs(exact)))


def isolated_wave_claims(scan):
    rows, form = [], _form(scan)
    kernels = [k for k in SHORT if _find(scan, xi=1.0, kernel=k)[1] and _find(scan, xi=0.5, kernel=k)[1]]
    half = {k: _find(scan, xi=0.5, kernel=k)[1] for k in kernels}
    one = {k: _find(scan, xi=1.0, kernel=k)[1] for k in kernels}
    if not kernels:
        return rows
    values, parts, ok = {}, [], True
    for k, r in half.items():
        if k == "cubic":        # the paper's own exception: "although the result with W_4 shows a slightly larger phase velocity"
            continue
        s = SHORT[k]
        values.update({key(s, "x"): r["peak_x"], key(s, "v"): r["peak_v"], key(s, "l1"): 100 * _relative_l1(scan, r)})
        parts.append(f"{s}: peak {{{key(s, 'x')}:.4f}}, height {{{key(s, 'v')}:.5f}}, relative L1 {{{key(s, 'l1')}:.1f}} %")
        ok &= (abs(r["peak_x"] - r["peak_x_exact"]) <= PULSE_PEAK_X and abs(r["peak_v"] / r["peak_v_exact"] - 1) <= PULSE_PEAK_V
               and _relative_l1(scan, r) <= PULSE_L1)
    rows.append(row("pulse-xi-half-keeps-shape", "5.1 / Fig 8b",
                    "xi = 1/2: no destruction of the isolated wave; it agrees with the exact solution quite well "
                    "(W_tG, W_6; W_4 in the next row)" + form,
                    "peak at x = c t = 0.6, height A/2 = 0.005", "; ".join(parts), values,
                    f"peak within {PULSE_PEAK_X:g} of c t, height within {100 * PULSE_PEAK_V:g} %, "
                    f"relative L1 <= {100 * PULSE_L1:g} %", ok))
    if "cubic" in half and len(half) > 1:
        values = {"cubic": half["cubic"]["peak_x"], "others": max(r["peak_x"] for k, r in half.items() if k != "cubic")}
        rows.append(row("pulse-xi-half-cubic-fast", "5.1 / Fig 8b",
                        "xi = 1/2: the result with W_4 shows a slightly larger phase velocity" + form,
                        "W_4 pulse ahead of the others", "peak x: W_4 {cubic:.4f}, the other kernels at most {others:.4f}",
                        values, "W_4 peak furthest ahead", values["cubic"] > values["others"]))
    values, parts, ok = {}, [], True
    for k, r in one.items():
        s = SHORT[k]
        values.update({key(s, "ahead"): r["reach_ahead"], key(s, "w"): r["reach_ahead"] / r["width"],
                       "level": 100 * REACH_LEVEL})
        parts.append(f"{s} {{{key(s, 'ahead')}:.3f}} ({{{key(s, 'w')}:.1f}} w)")
        ok &= r["reach_ahead"] > (PRECURSOR_WIDTHS - math.sqrt(math.log(20.0))) * r["width"]
    rows.append(row("pulse-xi1-breaks-up", "5.1 / Fig 8a",
                    "xi = 1: with all kernels the isolated wave breaks into smaller waves that propagate at "
                    "supersonic velocities" + form, "a wave train ahead of x = c t",
                    "the {level:g} % disturbance runs ahead of the exact pulse's by " + ", ".join(parts), values,
                    f"beyond x = c t + {PRECURSOR_WIDTHS:g} w (physics §11.1) for every kernel", ok))
    i6, _ = _find(scan, xi=1.0, kernel="quintic")
    it, _ = _find(scan, xi=1.0, kernel="truncated-gaussian")
    if i6 is not None and it is not None:
        right = scan["x"][it] > scan.spec["pulse"]["centre"]
        diff = float(np.sum(np.abs(scan["vx"][i6][right] - scan["vx"][it][right])) / np.sum(np.abs(scan["vx"][it][right])))
        rows.append(row("pulse-xi1-quintic-like-tg", "5.1 / Fig 8a",
                        "xi = 1: the results with W_6 are almost identical to those with W_tG" + form, "almost identical",
                        "sum |dv(W_6) - dv(W_tG)| / sum |dv(W_tG)| over the right-moving half: {diff:.2f} %", {"diff": 100 * diff},
                        f"{100 * IDENTICAL:g} %", diff <= IDENTICAL))
    if "cubic" in one and len(one) > 1:
        # the main pulse's position, not the front of the wave train: that front reaches the periodic seam at
        # x = 2 for every kernel (the xi = 1 waves run at up to ~2.4 c, Fig 6a), so it cannot rank them
        values = {"cubic": one["cubic"]["peak_x"], "others": max(r["peak_x"] for k, r in one.items() if k != "cubic")}
        rows.append(row("pulse-xi1-cubic-fastest", "5.1 / Fig 8a",
                        "xi = 1: the isolated wave with W_4 shows a larger speed" + form, "W_4 fastest",
                        "position of the largest dv_x: W_4 {cubic:.3f}, the other kernels at most {others:.3f}", values,
                        "W_4's pulse furthest ahead", values["cubic"] > values["others"]))
    return rows


# -- §5.2 colliding flows ---------------------------------------------------------------------------------

def _upstream(run):
    """A disturbance the collision sent upstream faster than the shock (beyond 4 h of the exact shock)."""
    return run["disturbance_x"] > run["shock_x_exact"] + UPSTREAM_H * run["h_upstream"]


def colliding_flows_claims(scan):
    rows, form = [], _form(scan)
    for beta, xis, section, rid in ((0.1, (1.0, 0.5), "5.2 / Fig 9a", "collide-b0.1-both"),
                                    (0.01, (0.5,), "5.2 / Fig 9b", "collide-b0.01-xi-half")):
        runs = [r for xi in xis if (r := _find(scan, beta=beta, xi=xi)[1])]
        if not runs:
            continue
        values, parts = {"beta": beta}, []
        for r in runs:
            tag = key("xi", r["xi"])
            values.update({tag: r["xi"], key(tag, "mean"): r["plateau_mean"], key(tag, "std"): r["plateau_std"],
                           key(tag, "speed"): r["disturbance_speed"]})
            parts.append(f"xi = {{{tag}:g}}: plateau {{{key(tag, 'mean')}:.2f}} +- {{{key(tag, 'std')}:.2f}}, "
                         f"fastest upstream signal {{{key(tag, 'speed')}:.2f}}")
        ok = all(abs(r["plateau_mean"] / r["plateau_exact"] - 1) <= SHOCK_TOL and not _upstream(r) for r in runs)
        rows.append(row(rid, section, f"beta = {beta:g}, " + ("both xi" if len(runs) > 1 else "xi = 1/2")
                        + ": the shocked density agrees with the exact solution, no upstream disturbance" + form,
                        "rho_2 = 16 (within 2 % at beta = 0.01, xi = 1/2)", "beta = {beta:g}: " + "; ".join(parts), values,
                        f"|plateau/rho_2 - 1| <= {100 * SHOCK_TOL:g} %; the fastest signal is the shock (u + V) "
                        f"within {UPSTREAM_H:g} h", ok))
    _, r = _find(scan, beta=0.01, xi=1.0)
    if r:
        values = {"speed": r["disturbance_speed"], "x": r["disturbance_x"], "mean": r["plateau_mean"],
                  "ca": r["alfven_speed"], "ca_half": r["alfven_speed"] / 2, "u": r["inflow_speed"],
                  "shock": r["shock_speed_upstream_frame"]}
        rows.append(row("collide-b0.01-xi1-upstream", "5.2 / Fig 9b",
                        "beta = 0.01, xi = 1: the shock fronts broaden and small waves propagate upstream faster than "
                        "the converging velocity 3.75 (up to ~ c_a/2 ~ 7, Fig 7)" + form,
                        "upstream signal speed > 3.75, ~ c_a/2",
                        "fastest upstream signal {speed:.2f} relative to the inflow u = {u:.2f} (reaches |x| = {x:.3f}; "
                        "the shock alone: {shock:.2f}); c_a/2 = {ca_half:.2f}; plateau {mean:.2f}", values,
                        f"signal faster than the shock beyond {UPSTREAM_H:g} h", _upstream(r)))
    return rows


# -- §5.3 hydrostatic -------------------------------------------------------------------------------------

def hydrostatic_claims(scan):
    rows, form = [], _form(scan)
    halves = [r for b in (0.1, 0.01) if (r := _find(scan, beta=b, xi=0.5)[1])]
    if halves:
        values, parts = {}, []
        for r in halves:
            b = key("b", r["beta"])
            values.update({b: r["beta"], key(b, "bulk"): 100 * r["median_abs_residual_bulk"],
                           key(b, "walls"): 100 * r["median_abs_residual_walls"]})
            parts.append(f"beta = {{{b}:g}}: median |residual| {{{key(b, 'bulk')}:.2f}} % in the bulk, "
                         f"{{{key(b, 'walls')}:.2f}} % beside the walls")
        rows.append(row("hydro-xi-half-correct", "5.3 / Fig 10",
                        "xi = 1/2 reproduces the hydrostatic profile at beta = 0.1 and 0.01, deviating only near the "
                        "walls x = +-2" + form, "rho_eq = sech^2 x, small residual", "; ".join(parts), values,
                        f"median |residual| <= {100 * HYDRO_TOL:g} % in |x| < 1.5",
                        all(r["median_abs_residual_bulk"] <= HYDRO_TOL for r in halves)))
    for beta, panel in ((0.1, "a"), (0.01, "b")):
        _, r = _find(scan, beta=beta, xi=1.0)
        if r:
            values = {"beta": beta, "centre": 100 * r["median_residual_centre"], "tails": 100 * r["median_residual_tails"],
                      "xc": CENTRE, "t0": TAIL[0], "t1": TAIL[1]}
            rows.append(row(f"hydro-b{beta:g}-xi1-broadened", f"5.3 / Fig 10{panel}",
                            f"beta = {beta:g}, xi = 1: the density is underestimated in the centre and overestimated in "
                            "the low-density tails" + form, "centre low, tails high",
                            "beta = {beta:g}: median residual {centre:+.2f} % at the centre (|x| < {xc:g}), "
                            "{tails:+.2f} % in the tails ({t0:g} < |x| < {t1:g})", values, "centre < 0 < tails",
                            values["centre"] < 0 < values["tails"]))
    _, a = _find(scan, beta=0.1, xi=1.0)
    _, b = _find(scan, beta=0.01, xi=1.0)
    if a and b:
        values = {"b1": 0.1, "b2": 0.01, "c1": 100 * a["median_residual_centre"], "c2": 100 * b["median_residual_centre"]}
        rows.append(row("hydro-xi1-worse-at-low-beta", "5.3 / Fig 10",
                        "xi = 1: the broadening becomes prominent at beta = 0.01" + form, "worse at beta = 0.01",
                        "centre residual {c1:+.2f} % (beta = {b1:g}) -> {c2:+.2f} % (beta = {b2:g})", values,
                        "|centre residual| larger at the lower beta", abs(values["c2"]) > abs(values["c1"])))
    return rows


# -- §6.1 blast wave --------------------------------------------------------------------------------------

def blast_wave_claims(scan):
    rows, form = [], _form(scan)
    runs = _runs(scan)
    i1, r1 = _find(scan, xi=1.0)
    ih, rh = _find(scan, xi=0.5)
    if r1 and rh:
        m1, mh = scan["rho_map"][i1], scan["rho_map"][ih]
        diff = float(np.abs(m1 - mh).sum() / np.abs(m1 - np.median(m1)).sum())
        rows.append(row("blast-xi-similar", "6.1 / Fig 11",
                        "The density map with xi = 1/2 is quite similar to that with xi = 1" + form, "quite similar",
                        "the maps differ by {diff:.2f} % of the xi-one map's contrast (sum |difference| / sum |rho - median rho|)", {"diff": 100 * diff},
                        f"<= {100 * MAP_TOL:g} %", diff <= MAP_TOL))
        values = {"xi1": r1["xi"], "xih": rh["xi"], "s1": r1["nn_spread"], "sh": rh["nn_spread"],
                  "p1": 100 * r1["paired_fraction"], "ph": 100 * rh["paired_fraction"]}
        rows.append(row("blast-xi-half-no-disorder", "6.1 / Fig 11b",
                        "xi = 1/2 shows no significant particle disorder (unlike TP12's scheme), but xi = 1 is smoother"
                        + form, "no strong disorder; xi = 1 smoother",
                        "nearest-neighbour spread std(q)/mean(q): xi = {xi1:g} {s1:.4f}, xi = {xih:g} {sh:.4f}; "
                        "paired (q below one half): {p1:.3f} %, {ph:.3f} %", values,
                        f"paired fraction <= {100 * PAIRED_TOL:g} % for xi = 1/2; spread(xi = 1) < spread(xi = 1/2)",
                        rh["paired_fraction"] <= PAIRED_TOL and r1["nn_spread"] < rh["nn_spread"]))
    values, parts = {}, []
    for r in runs:
        tag = key("xi", r["xi"])
        values.update({tag: r["xi"], key(tag, "asym"): r["mirror_asymmetry"], key(tag, "mean"): r["div_B_mean"],
                       key(tag, "max"): r["div_B_max"]})
        parts.append(f"xi = {{{tag}:g}}: mirror asymmetry {{{key(tag, 'asym')}:.1e}}, h|div B|/|B| mean "
                     f"{{{key(tag, 'mean')}:.1e}}, max {{{key(tag, 'max')}:.1e}}")
    rows.append(row("blast-symmetry-divb", "6.1 / Fig 11",
                    "The blast keeps its mirror symmetry and cleaning keeps h|div B|/|B| small" + form,
                    "symmetric to noise; mean h|div B|/|B| ~ 1e-2 or below (TP12)", "; ".join(parts), values,
                    f"asymmetry <= {ASYMMETRY_TOL:g} of max rho; mean h|div B|/|B| <= {DIVB_TOL:g}",
                    all(r["mirror_asymmetry"] <= ASYMMETRY_TOL and r["div_B_mean"] <= DIVB_TOL for r in runs)))
    return rows


BUILDERS = {"isolated_wave": isolated_wave_claims, "colliding_flows": colliding_flows_claims,
            "hydrostatic": hydrostatic_claims, "blast_wave": blast_wave_claims}


def experiment_claims(scans: dict) -> list[dict]:
    """Rows for every experiment whose figure data is among `scans` (keyed by data-file name)."""
    rows = []
    for name, build in BUILDERS.items():
        if name in scans:
            rows += build(scans[name])
    return rows
