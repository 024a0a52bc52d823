"""phi_c and the jamming window against N, and the infinite-size limit (issue 18).

Reads v_ensembles: each ensemble is one system at one N, its phi_c the mean over seeds with
the Student-t 68 % interval, its window the probit width over all probes of all seeds.
Fits phi_c(N) = phi_c(inf) - a N^(-x) by weighted least squares, profiled over x.
"""
import math
import sqlite3
from collections import defaultdict

import matplotlib.pyplot as plt
import numpy as np

from .common import history_colour
from .seeds import system_of

LABELS = {"droplets": "droplets (emulsion law)", "glass_mu0.3": "glass beads, mu = 0.3",
          "glass_mu_inf": "glass beads, mu = inf"}


def load_ensembles(db):
    """{(system, rate, label-without-n): [(n, phi_c, ci68, n_seeds, width, unresolved), ...]}"""
    rows = db.execute(
        "SELECT material, force_law, friction, rate, n, n_seeds, phi_c_mean, phi_c_ci68,"
        " window_width, window_unresolved, phi_half, phi_half_ci68, contradictions"
        " FROM v_ensembles e WHERE phi_c_mean IS NOT NULL AND n IS NOT NULL"
        # Each study's latest version: an earlier one is what it replaced.
        " AND version = (SELECT MAX(s.version) FROM studies s WHERE s.name = e.study)").fetchall()
    groups = defaultdict(list)
    for r in rows:
        scene = {"material": r[0] or "", "force_law": r[1] or "",
                 "friction": r[2] if r[2] is not None else 0.0}
        groups[(system_of(scene), r[3])].append(
            dict(n=r[4], seeds=r[5], phi_c=r[6], ci68=r[7], width=r[8], unresolved=bool(r[9]),
                 phi_half=r[10], phi_half_ci68=r[11], contradictions=r[12]))
    return {k: sorted(v, key=lambda e: e["n"]) for k, v in groups.items()
            if len({e["n"] for e in v}) >= 3}


def _sigma(e, floor):
    """The error to weight a point by: its seed interval, or the floor for one seed."""
    s = e["ci68"]
    return s if s and s > 0 else floor


X_GRID = np.linspace(0.1, 2.0, 96)


def fit_limit(points, x_grid=X_GRID):
    """phi_c(N) = phi_inf - a N^-x. For each x the model is linear in (phi_inf, a); the best
    x minimises chi^2, and phi_inf's error combines its linear error at that x with its spread
    over every x within chi^2_min + 1 (the profile interval)."""
    n = np.array([p["n"] for p in points], float)
    y = np.array([p["phi_c"] for p in points])
    floor = np.median([p["ci68"] for p in points if p["ci68"]] or [1e-3])
    s = np.array([_sigma(p, floor) for p in points])
    best, profile = None, []
    for x in x_grid:
        A = np.column_stack([np.ones_like(n), -n ** -x]) / s[:, None]
        coef, *_ = np.linalg.lstsq(A, y / s, rcond=None)
        chi2 = float(np.sum((A @ coef - y / s) ** 2))
        cov = np.linalg.pinv(A.T @ A)
        profile.append((chi2, x, coef[0]))
        if best is None or chi2 < best["chi2"]:
            best = dict(chi2=chi2, x=x, phi_inf=coef[0], a=coef[1],
                        se_lin=math.sqrt(max(cov[0, 0], 0)))
    # A constant, the model without any N dependence, to compare the power law with.
    w = 1 / s ** 2
    mean = float((w * y).sum() / w.sum())
    best["constant"] = mean
    best["constant_se"] = float(1 / math.sqrt(w.sum()))
    best["constant_chi2"] = float((((y - mean) / s) ** 2).sum())
    near = [phi for chi2, _, phi in profile if chi2 <= best["chi2"] + 1]
    spread = (max(near) - min(near)) / 2 if near else 0.0
    best["se"] = math.hypot(best["se_lin"], spread)
    best["dof"] = len(points) - 3
    return best


def fit_width(points):
    """width = c N^-y on the resolved windows, by least squares in log-log; None if < 3."""
    pts = [(p["n"], p["width"]) for p in points if p["width"] and not p["unresolved"]]
    if len(pts) < 3:
        return None
    ln, lw = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    (slope, icpt), cov = np.polyfit(ln, lw, 1, cov=True)
    return dict(y=-slope, y_se=math.sqrt(cov[0, 0]), c=math.exp(icpt))


def plot_finite_size(out, db, name="finite_size"):
    try:
        groups = load_ensembles(db)
    except sqlite3.OperationalError:
        out.skip(name, "the database predates ensembles (schema 008); `jamlab run` it again")
        return {}
    if not groups:
        out.skip(name, "no system with phi_c over seeds at three or more N")
        return {}
    fig, (ax_phi, ax_w) = plt.subplots(1, 2, figsize=(12, 4.6))
    results = {}
    for i, ((system, rate), pts) in enumerate(sorted(groups.items())):
        c = history_colour(i)
        label = f"{LABELS.get(system, system)}, rate {rate:g}"
        n = [p["n"] for p in pts]
        ax_phi.errorbar(n, [p["phi_c"] for p in pts], yerr=[p["ci68"] or 0 for p in pts],
                        fmt="o", color=c, capsize=3, label=label)
        for p in pts:
            if p["contradictions"]:
                ax_phi.annotate(f"{p['contradictions']} contradiction(s)", (p["n"], p["phi_c"]),
                                fontsize=6, color=c, xytext=(4, -8), textcoords="offset points")
        fit = fit_limit(pts)
        fit["x_on_edge"] = fit["x"] in (X_GRID[0], X_GRID[-1])
        results[(system, rate)] = dict(limit=fit, width=fit_width(pts), points=pts)
        nn = np.logspace(math.log10(min(n)), math.log10(max(n) * 3), 100)
        edge = fit["x"] in (X_GRID[0], X_GRID[-1])
        if edge:
            # The exponent runs to the grid's edge: the data resolve no N dependence, so the
            # limit drawn is the constant's, not an extrapolation.
            level = fit["constant"]
            text = (f"no N dependence resolved (x on the grid's edge); constant "
                    f"{fit['constant']:.4f} ± {fit['constant_se']:.4f}, chi2 "
                    f"{fit['constant_chi2']:.1f} for {len(pts) - 1} dof")
        else:
            level = fit["phi_inf"]
            ax_phi.plot(nn, fit["phi_inf"] - fit["a"] * nn ** -fit["x"], "-", color=c, lw=1)
            text = f"phi_c(inf) = {fit['phi_inf']:.4f} ± {fit['se']:.4f}, x = {fit['x']:.2f}"
        ax_phi.axhline(level, color=c, ls=":", lw=0.8)
        ax_phi.annotate(text, (0.02, level), xycoords=("axes fraction", "data"), fontsize=7,
                        color=c, xytext=(0, 3), textcoords="offset points")
        res = [p for p in pts if p["width"]]
        ax_w.plot([p["n"] for p in res if not p["unresolved"]],
                  [p["width"] for p in res if not p["unresolved"]], "o", color=c, label=label)
        ax_w.plot([p["n"] for p in res if p["unresolved"]],
                  [p["width"] for p in res if p["unresolved"]], "v", color=c, mfc="none")
        w = results[(system, rate)]["width"]
        if w:
            ax_w.plot(nn, w["c"] * nn ** -w["y"], "-", color=c, lw=1)
            ax_w.annotate(f"width ~ N^-{w['y']:.2f}±{w['y_se']:.2f}", (0.02, 0.05 + 0.07 * i),
                          xycoords="axes fraction", fontsize=7, color=c)
    ax_w.plot([], [], "v", color="gray", mfc="none", ls="none",
              label="upper bound (no probe contradicts another)")
    ax_phi.set_xscale("log")
    ax_phi.set_xlabel("N")
    ax_phi.set_ylabel("phi_c (mean over seeds, 68 % interval)")
    ax_phi.set_title("phi_c(N) = phi_c(inf) - a N^-x", fontsize=9)
    ax_phi.legend(fontsize=7)
    ax_w.set_xscale("log")
    ax_w.set_yscale("log")
    ax_w.set_xlabel("N")
    ax_w.set_ylabel("jamming window (P(jammed) from 0.16 to 0.84)")
    ax_w.set_title("window width against N", fontsize=9)
    ax_w.legend(fontsize=7)
    out.save(fig, name)
    return results
