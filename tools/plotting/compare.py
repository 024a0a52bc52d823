"""Histories of one material side by side at about the same pressure (paper Figs. 6, 7:
packings near 650 kPa made at different compression rates)."""
import math
from collections import defaultdict

import numpy as np

from .common import centres, fmt_pressure, history_colour, plt
from .data import distribution

KINDS = [("forces.normal.linear", "force_normal_compare", "f_n / <f_n>", "P(f_n)", True),
         ("forces.tangential.linear", "force_tangential_compare", "f_t / <f_t>", "P(f_t)", True),
         ("plasticity.histogram", "plasticity_compare", "Sigma = |f_t| / (mu |f_n|)", "P(Sigma)",
          False)]


def _groups(histories):
    groups = defaultdict(list)
    for i, h in enumerate(histories):
        groups[(h.study, h.version, h.material)].append((i, h))
    return [g for g in groups.values() if len(g) > 1]


def _reference(group, pressure):
    if pressure:
        return pressure
    logs = [math.log(p.pressure) for _, h in group for p in h.jammed() if p.pressure > 0]
    return math.exp(float(np.median(logs))) if logs else None


def _closest(history, pressure):
    jammed = [p for p in history.jammed() if p.pressure > 0]
    return min(jammed, key=lambda p: abs(math.log(p.pressure / pressure))) if jammed else None


def plot_compare(out, db, histories, pressure=None):
    groups = _groups(histories)
    for kind, name, xlabel, ylabel, logy in KINDS:
        if not groups:
            out.skip(name, "no material with more than one history to compare")
            continue
        drawn = 0
        for g, group in enumerate(groups):
            ref = _reference(group, pressure)
            curves = []
            for i, h in group:
                p = _closest(h, ref) if ref else None
                d = distribution(db, p.job_id, kind) if p else None
                if d:
                    curves.append((i, h, p, d))
            if len(curves) < 2:
                continue
            fig, ax = plt.subplots(figsize=(6, 4.2))
            for i, h, p, (edges, values, _) in curves:
                x, y = centres(edges), np.asarray(values, dtype=float)
                keep = y > 0 if logy else np.ones_like(y, dtype=bool)
                ax.plot(x[keep], y[keep], "o-" if logy else "-", ms=3, color=history_colour(i),
                        label=f"{h.label}, {fmt_pressure(p.pressure)}")
            if logy:
                ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.set_title(f"{group[0][1].study}: histories near {ref:.3g} Pa", fontsize=9)
            ax.legend(fontsize=7)
            out.save(fig, name if len(groups) == 1 else f"{name}_{g + 1}")
            drawn += 1
        if not drawn:
            out.skip(name, "fewer than two histories of one material have this distribution")
