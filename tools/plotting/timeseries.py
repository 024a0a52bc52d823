"""Pressure against time just above and just below phi_c (paper Fig. 1)."""
import numpy as np

from .common import panels
from .data import bracket_packings, read_thermo


def plot_pressure_time(out, histories):
    cases = []
    for h in histories:
        below, above = bracket_packings(h)
        series = []
        for p, style, what in ((above, "-", "above"), (below, "o", "below")):
            t = read_thermo(p.work_dir) if p else None
            if t is not None:
                series.append((p, t, style, what))
        if series:
            cases.append((h, series))
        else:
            print(f"note: no thermo.csv for the bracket of history {h.id} ({h.label})")
    if not cases:
        out.skip("pressure_time", "no thermo.csv of a bracketing probe found")
        return
    fig, axes = panels(len(cases))
    for ax, (h, series) in zip(axes, cases):
        for p, t, style, what in series:
            time = np.array(t["time"])
            pres = np.array(t["pressure"])
            keep = pres > 0
            ax.semilogy(time[keep], pres[keep], style, ms=3, mfc="none",
                        label=f"phi = {p.phi:.5f} ({what} phi_c, {p.classification})")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
        ax.set_xlabel("time [s]")
        ax.set_ylabel("pressure [Pa]")
        ax.set_title(h.label, fontsize=9)
        ax.legend(fontsize=7)
    out.save(fig, "pressure_time")
