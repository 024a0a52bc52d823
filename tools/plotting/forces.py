"""Force distributions P(f) scaled by the mean, with the exponential-tail fit (paper Figs. 5, 6)."""
import numpy as np

from .common import (centres, fmt_pressure, history_colour, panels, plt, pressure_colours, row_legend,
                     rows_of, spread)
from .data import distribution

KINDS = {"normal": "f_n", "tangential": "f_t"}


def tail_law(f, lam, a):
    """P(f) = a f^lambda exp(-(1 + lambda) f), f in units of the mean."""
    return a * f ** lam * np.exp(-(1.0 + lam) * f)


def _curves(db, history, kind):
    curves = []
    for p in history.jammed():
        d = distribution(db, p.job_id, f"forces.{kind}.linear")
        if d is None:
            continue
        lam = p.measurements.get(f"forces.{kind}.fit.lambda")
        a = p.measurements.get(f"forces.{kind}.fit.a")
        curves.append((p, d, lam, a))
    return spread(curves, key=lambda c: c[0].pressure)


def plot_forces(out, db, histories):
    for kind, sym in KINDS.items():
        cases = [(h, c) for h in histories for c in [_curves(db, h, kind)] if c]
        name = f"force_{kind}"
        if not cases:
            out.skip(name, f"no forces.{kind} distributions (frictionless only?)" if kind ==
                     "tangential" else "no force distributions")
            continue
        fig, axes = panels(len(cases))
        for ax, (h, curves) in zip(axes, cases):
            colours = pressure_colours([c[0].pressure for c in curves])
            for (p, (edges, values, _), lam, a), col in zip(curves, colours):
                x, y = centres(edges), np.asarray(values, dtype=float)
                keep = y > 0
                text = fmt_pressure(p.pressure)
                if lam is not None:
                    text += f", lambda = {lam:.2f}"
                ax.semilogy(x[keep], y[keep], "o", ms=3, color=col, label=text)
                if lam is not None and a is not None:
                    f = np.linspace(max(x[0], 1e-3), x[-1], 200)
                    ax.semilogy(f, tail_law(f, lam, a), "-", lw=1, color=col)
            ax.set_xlabel(f"{sym} / <{sym}>")
            ax.set_ylabel(f"P({sym})")
            ax.set_title(f"{h.label} (lines: a f^lambda exp(-(1+lambda) f))", fontsize=8)
            ax.legend(fontsize=6)
        out.save(fig, name)


def plot_participation(out, histories):
    """Gamma of every jammed packing against its pressure: points, not lines, since each is one
    packing's value; the seeds of a row share its colour."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    drawn = False
    rows, seen = rows_of(histories), set()
    for h in histories:
        pts = [(p.pressure, p.measurements.get("participation.gamma")) for p in h.jammed()]
        pts = sorted((x, g) for x, g in pts if g is not None and x > 0)
        if pts:
            drawn = True
            x, g = zip(*pts)
            ax.semilogx(x, g, "o", color=history_colour(rows[h.label][0]),
                        label=row_legend(h, rows, seen))
    if not drawn:
        plt.close(fig)
        out.skip("gamma_pressure", "no participation.gamma measurements")
        return
    ax.set_xlabel("pressure [Pa]")
    ax.set_ylabel("Gamma (participation number)")
    ax.legend(fontsize=7)
    out.save(fig, "gamma_pressure")


def _scaled_forces(work_dir):
    """|f_n| / <|f_n|> and |f_t| / <|f_t|> of one packing's contacts.csv (None if absent)."""
    import csv
    import os
    path = os.path.join(work_dir or "", "contacts.csv")
    if not work_dir or not os.path.exists(path):
        return None
    fn, ft = [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            fn.append(np.sqrt(float(r["fn_x"]) ** 2 + float(r["fn_y"]) ** 2 + float(r["fn_z"]) ** 2))
            ft.append(np.sqrt(float(r["ft_x"]) ** 2 + float(r["ft_y"]) ** 2 + float(r["ft_z"]) ** 2))
    fn, ft = np.asarray(fn), np.asarray(ft)
    out = {}
    for kind, v in (("normal", fn), ("tangential", ft)):
        v = v[v > 0]
        if len(v):
            out[kind] = v / v.mean()
    return out


def plot_forces_pooled(out, histories):
    """P(f_n) and P(f_t) pooled over every jammed packing of a row (all its seeds), each
    packing's forces in units of its own mean, in log-spaced bins: at N ~ 100 one packing has
    too few contacts for the tail, and the pooled distribution is what reads (paper Figs. 5
    and 6)."""
    members = {}
    for h in histories:
        members.setdefault(h.label, []).append(h)
    pooled = []
    for label, hs in members.items():
        per_kind = {"normal": [], "tangential": []}
        packings = 0
        for p in (p for h in hs for p in h.jammed()):
            forces = _scaled_forces(p.work_dir)
            if not forces:
                continue
            packings += 1
            for kind, v in forces.items():
                per_kind[kind].append(v)
        if packings:
            seeds = f" of {len(hs)} seeds" if len(hs) > 1 else ""
            pooled.append((f"{label}: {packings} packings{seeds}", packings,
                           {k: np.concatenate(v) for k, v in per_kind.items() if v}))
    if not pooled:
        out.skip("force_pooled", "no contacts.csv of a jammed packing to pool")
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, (kind, sym) in zip(axes, KINDS.items()):
        for i, (label, packings, forces) in enumerate(pooled):
            v = forces.get(kind)
            if v is None or len(v) < 10:
                continue
            edges = np.geomspace(max(v.min(), 1e-4), v.max() * 1.0001, 30)
            counts, _ = np.histogram(v, bins=edges)
            dens = counts / (len(v) * np.diff(edges))
            keep = counts > 0
            mid = np.sqrt(edges[:-1] * edges[1:])
            ax.loglog(mid[keep], dens[keep], "o", ms=4, color=history_colour(i),
                      label=f"{label}, {len(v)} contacts")
        ax.set_xlabel(f"{sym} / <{sym}>")
        ax.set_ylabel(f"P({sym})")
        ax.set_title(f"P({sym}) pooled over each row's jammed packings, log-spaced bins",
                     fontsize=8)
        ax.legend(fontsize=6)
    out.save(fig, "force_pooled")
