"""phi_c and Z_c across compression rate (rate_sweep) and friction (friction_sweep), each point
pooled over seeds with the seed spread as its error bar; Table I drawn under both readings of
its rate unit (docs/rate-unit.md)."""
import json
import math
from collections import Counter

from . import paper
from .common import history_colour, plt
from .seeds import describe, pool

SYSTEM_LABEL = {"droplets": "droplets (nonlinear law)", "glass_mu0.3": "glass, mu = 0.3",
                "glass_mu_inf": "glass, mu = infinity"}
READING_MARKER = {"m/s": ("D", "none"), "1/s": ("*", None)}


def _label(system):
    return SYSTEM_LABEL.get(system, system.replace("glass_mu", "glass, mu = "))


def _errorbar(ax, x, pooled, colour, marker="o", label=None):
    yerr = [0 if math.isnan(p.sd) else p.sd for p in pooled]
    ax.errorbar(x, [p.mean for p in pooled], yerr=yerr, fmt=marker, color=colour, ms=5,
                capsize=3, label=label)


def rate_groups(infos):
    """{system: [(rate, group)]} for systems measured at two or more rates."""
    groups = pool([i for i in infos if i.rate_dimensionless],
                  lambda i: (i.system, float(f"{i.rate_dimensionless:.2g}")))
    by_system = {}
    for (system, rate), g in groups.items():
        by_system.setdefault(system, []).append((rate, g))
    return {s: sorted(v) for s, v in by_system.items() if len(v) > 1}


def _sweep_n(infos, system):
    ns = Counter(i.n for i in infos if i.system == system)
    return ns.most_common(1)[0][0] if ns else paper.PAPER_N


def _paper_x(row, reading, n):
    """Where a study that reads Table I's rate as `reading` runs that row at N = n: a box-edge
    speed is the same at every N; a strain rate is gamma = eps L, with L the box at phi_c."""
    system, _, rate, phi_c = row[0], row[1], row[2], row[3]
    return paper.dimensionless(system, rate, reading, n=n, phi=phi_c)


def describe_parts(parts):
    """HistoryInfos of [(db, histories)], a study run into several databases. A history that
    is in more than one (the same job spec but for phi, e.g. rerun with a new bracket) counts
    once, from the last database that has it."""
    by_spec = {}
    for db, histories in parts:
        for info in describe(db, histories):
            by_spec[json.dumps(info.spec, sort_keys=True)] = info
    return list(by_spec.values())


def plot_rate_sweep(out, parts):
    return plot_rate_sweep_of(out, describe_parts(parts))


def plot_rate_sweep_of(out, infos, name="rate_sweep"):
    """The figure from HistoryInfos, which may come from several databases."""
    systems = rate_groups(infos)
    if not systems:
        out.skip(name, "no system measured at two or more compression rates")
        return {}
    fig, (ax_phi, ax_z) = plt.subplots(1, 2, figsize=(12, 4.6))
    for i, (system, points) in enumerate(sorted(systems.items())):
        c = history_colour(i)
        x = [r for r, _ in points]
        seeds = max(len(g["infos"]) for _, g in points)
        _errorbar(ax_phi, x, [g["phi_c"] for _, g in points], c,
                  label=f"{_label(system)}, N = {_sweep_n(infos, system)}, {seeds} seed(s)")
        zs = [(r, g["z_c"]) for r, g in points if g["z_c"].n]
        if zs:
            _errorbar(ax_z, [r for r, _ in zs], [p for _, p in zs], c)
        n = _sweep_n(infos, system)
        for row in (r for r in paper.TABLE1 if r[0] == system):
            for reading, (marker, face) in READING_MARKER.items():
                xp = _paper_x(row, reading, n)
                kw = dict(color=c, ms=9, mfc=face or c, ls="none")
                ax_phi.plot([xp], [row[3]], marker, **kw)
                ax_z.plot([xp], [row[4]], marker, **kw)
    for reading, (marker, face) in READING_MARKER.items():
        what = "box-edge speed" if reading == "m/s" else "strain rate"
        ax_phi.plot([], [], marker, color="gray", mfc=face or "gray", ms=9, ls="none",
                    label=f"Table I, rate read as {what} ({reading})")
    for z, text in ((4, "Z = 4 (isostatic, mu = inf)"), (6, "Z = 6 (isostatic, mu = 0)")):
        ax_z.axhline(z, color="k", ls=":", lw=0.8)
        ax_z.annotate(text, (0.01, z), xycoords=("axes fraction", "data"), fontsize=7,
                      xytext=(0, 3), textcoords="offset points")
    for ax, ylabel in ((ax_phi, "phi_c"), (ax_z, "Z_c (fit, rattlers removed)")):
        ax.set_xscale("log")
        ax.set_xlabel("compression rate gamma t_ref / (2R) at the target box edge")
        ax.set_ylabel(ylabel)
    ax_phi.legend(fontsize=7, framealpha=0.6)
    ax_phi.set_title("phi_c against rate; error bars: seed spread (1 sd)", fontsize=9)
    ax_z.set_title("Z_c against rate", fontsize=9)
    out.save(fig, name)
    return systems


def friction_groups(infos):
    """(rate, [(mu, group)]) of the glass histories at the one rate with the most frictions."""
    glass = [i for i in infos if i.system != "droplets" and i.rate_dimensionless]
    by_rate = {}
    for i in glass:
        by_rate.setdefault(float(f"{i.rate_dimensionless:.2g}"), []).append(i)
    best = max(by_rate.items(), key=lambda kv: len({i.friction for i in kv[1]}), default=None)
    if best is None or len({i.friction for i in best[1]}) < 3:
        return None, []
    groups = pool(best[1], lambda i: i.friction)
    return best[0], sorted(groups.items())


def _mu_axis(mu, lo=3e-3, hi=30.0):
    """mu on a log axis, with 0 drawn at lo and infinity at hi."""
    return lo if mu == 0 else hi if math.isinf(mu) else mu


def plot_friction_sweep(out, parts):
    infos = describe_parts(parts)
    rate, groups = friction_groups(infos)
    if not groups:
        out.skip("friction_sweep", "no glass histories at three or more frictions at one rate")
        return []
    fig, (ax_phi, ax_z) = plt.subplots(1, 2, figsize=(12, 4.6))
    x = [_mu_axis(mu) for mu, _ in groups]
    seeds = max(len(g["infos"]) for _, g in groups)
    _errorbar(ax_phi, x, [g["phi_c"] for _, g in groups], history_colour(0),
              label=f"jamlab, rate {rate:g}, {seeds} seed(s)")
    zs = [(_mu_axis(mu), g["z_c"]) for mu, g in groups if g["z_c"].n]
    if zs:
        _errorbar(ax_z, [a for a, _ in zs], [p for _, p in zs], history_colour(0))
    # Limits from the literature (Silbert 2010; Song, Wang and Makse 2008).
    for ax, lo, hi in ((ax_phi, 0.64, 0.55), (ax_z, 6.0, 4.0)):
        ax.plot([_mu_axis(0)], [lo], "s", color="k", mfc="none", ms=10)
        ax.plot([_mu_axis(math.inf)], [hi], "s", color="k", mfc="none", ms=10)
    ax_phi.plot([], [], "s", color="k", mfc="none", label="limits: RCP at mu = 0, RLP as mu -> inf")
    for row in paper.TABLE1:
        if row[0] != "droplets" and row[2] == 2e2:
            ax_phi.plot([_mu_axis(row[1])], [row[3]], "*", color="tab:red", ms=11)
            ax_z.plot([_mu_axis(row[1])], [row[4]], "*", color="tab:red", ms=11)
    ax_phi.plot([], [], "*", color="tab:red", ms=11, label="Table I at 2e2")
    for ax, name in ((ax_phi, "phi_c"), (ax_z, "Z_c (fit, rattlers removed)")):
        ax.set_xscale("log")
        ticks = [_mu_axis(0), 0.01, 0.1, 1, _mu_axis(math.inf)]
        ax.set_xticks(ticks, ["0", "0.01", "0.1", "1", "inf"])
        ax.set_xlabel("friction coefficient mu")
        ax.set_ylabel(name)
    ax_phi.legend(fontsize=7, framealpha=0.6)
    ax_phi.set_title("jamming phase diagram: phi_c against friction", fontsize=9)
    ax_z.set_title("Z_c against friction", fontsize=9)
    out.save(fig, "friction_sweep")
    return groups
