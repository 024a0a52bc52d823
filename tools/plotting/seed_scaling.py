"""Pressure and Z - Z_c against phi - phi_c pooled over the seeds of each ensemble, with the
seed-to-seed standard error as error bars (paper Fig. 3, with error bars from the seeds)."""
import math

import numpy as np

from .common import history_colour, plt

BINS_PER_DECADE = 3


def ensembles_of(db, histories):
    """ensemble label -> its member histories, for ensembles with at least two seeds."""
    by_id = {h.id: h for h in histories}
    groups = {}
    for eid, label, hid in db.execute(
            "SELECT e.id, e.label, m.history_id FROM ensembles e"
            " JOIN ensemble_members m ON m.ensemble_id = e.id ORDER BY e.id, m.history_id"):
        if hid in by_id:
            groups.setdefault((eid, label), []).append(by_id[hid])
    return {label: members for (_, label), members in groups.items() if len(members) > 1}


def first_seeds(db, histories):
    """Each ensemble's first seed (its lowest history id) and every history of no ensemble of
    two or more: figures of single packings draw one seed per row, not a panel per seed."""
    later = {h.id for members in ensembles_of(db, histories).values() for h in members[1:]}
    return [h for h in histories if h.id not in later]


def _seed_curve(history, quantity, edges):
    """One seed's mean of log10(y) in each log bin of phi - phi_c (NaN where it has no
    packing), about its own phi_c: seeds jam at different phi, and the scaling is about each
    one's own transition."""
    fit = history.fits.get("fixed") or history.fits.get("free")
    phi_c = history.phi_c
    if phi_c is None or (quantity == "z" and fit is None):
        return None
    out = np.full(len(edges) - 1, np.nan)
    d, y = [], []
    for p in history.jammed():
        value = p.pressure if quantity == "pressure" else (
            p.z - fit["z_c"] if p.z is not None else None)
        if p.phi > phi_c and value is not None and value > 0:
            d.append(p.phi - phi_c)
            y.append(math.log10(value))
    if not d:
        return None
    k = np.digitize(d, edges) - 1
    for b in range(len(out)):
        sel = [yy for kk, yy in zip(k, y) if kk == b]
        if sel:
            out[b] = np.mean(sel)
    return out


def _pooled(members, quantity, edges):
    """Per bin: the mean over seeds of log10(y), its standard error, and how many seeds."""
    curves = [c for c in (_seed_curve(h, quantity, edges) for h in members) if c is not None]
    if len(curves) < 2:
        return None
    stack = np.vstack(curves)
    n = np.sum(~np.isnan(stack), axis=0)
    mean = np.array([np.nanmean(col) if k else np.nan for col, k in zip(stack.T, n)])
    sd = np.array([np.nanstd(col, ddof=1) if k > 1 else np.nan for col, k in zip(stack.T, n)])
    return mean, sd / np.sqrt(np.maximum(n, 1)), n


def plot_seed_scaling(out, db, histories):
    ensembles = ensembles_of(db, histories)
    if not ensembles:
        out.skip("pressure_seeds / z_seeds", "no ensemble has two seeds")
        return
    d_all = [p.phi - h.phi_c for hs in ensembles.values() for h in hs for p in h.jammed()
             if h.phi_c is not None and p.phi > h.phi_c]
    if not d_all:
        out.skip("pressure_seeds / z_seeds", "no jammed packing above phi_c")
        return
    lo, hi = math.floor(math.log10(min(d_all))), math.ceil(math.log10(max(d_all)))
    edges = np.logspace(lo, hi, (hi - lo) * BINS_PER_DECADE + 1)
    mid = np.sqrt(edges[:-1] * edges[1:])
    # The members' own label (system and rate) reads better than the ensemble's list of every
    # override; the long one stays where two ensembles would share a short one.
    short = {label: members[0].label for label, members in ensembles.items()}
    if len(set(short.values())) < len(short):
        short = {label: label for label in ensembles}
    for quantity, ylabel in (("pressure", "Pressure [Pa]"), ("z", "Z - Z_c")):
        fig, ax = plt.subplots(figsize=(6, 4.5))
        drawn = False
        for i, (label, members) in enumerate(ensembles.items()):
            pooled = _pooled(members, quantity, edges)
            if pooled is None:
                continue
            mean, se, n = pooled
            keep = n > 0
            y = 10 ** mean[keep]
            # The error bar is the standard error of log10(y) over the seeds that reach the
            # bin, drawn multiplicatively; a bin one seed reaches has none.
            err = np.nan_to_num(se[keep])
            ax.errorbar(mid[keep], y, yerr=[y - 10 ** (mean[keep] - err),
                                            10 ** (mean[keep] + err) - y],
                        fmt="o", color=history_colour(i), capsize=3,
                        label=f"{short[label]} ({len(members)} seeds)")
            drawn = True
        if not drawn:
            plt.close(fig)
            out.skip(f"{quantity}_seeds", "no ensemble has two seeds with jammed packings")
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("phi - phi_c (each seed about its own phi_c)")
        ax.set_ylabel(ylabel)
        ax.set_title("Pooled over seeds: mean of log, error bars one standard error", fontsize=9)
        ax.legend(fontsize=7)
        out.save(fig, f"{quantity}_seeds")
