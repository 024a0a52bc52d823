"""Shared figure helpers: saving, panel grids, colours."""
import math
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FORMATS = ("png", "svg")


class Output:
    """Collects written files and skip notes."""

    def __init__(self, out_dir):
        self.dir = out_dir
        self.files = []
        self.skipped = []
        os.makedirs(out_dir, exist_ok=True)

    def save(self, fig, name, rect=None):
        """rect: the tight_layout box, to leave room for a figure legend or title."""
        fig.tight_layout(rect=rect)
        for ext in FORMATS:
            path = os.path.join(self.dir, f"{name}.{ext}")
            fig.savefig(path, dpi=120)
            self.files.append(path)
        plt.close(fig)

    def skip(self, name, why):
        self.skipped.append((name, why))
        print(f"note: skipped {name}: {why}")


def history_colour(i):
    return plt.get_cmap("tab10")(i % 10)


def rows_of(histories):
    """label -> (colour index, count): the seeds of one row share a label, a colour and one
    legend entry."""
    rows = {}
    for h in histories:
        index, count = rows.get(h.label, (len(rows), 0))
        rows[h.label] = (index, count + 1)
    return rows


def row_legend(h, rows, seen):
    """The legend label of h's row the first time the row is drawn, else none."""
    if h.label in seen:
        return "_nolegend_"
    seen.add(h.label)
    count = rows[h.label][1]
    return h.label + (f" ({count} seeds)" if count > 1 else "")


def panels(n, width=4.8, height=3.8):
    """A figure with n axes in a grid of at most 2 columns; returns (fig, list of axes)."""
    cols = 1 if n == 1 else 2
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def pressure_colours(pressures):
    """One colour per packing, from its pressure on a log scale."""
    p = np.log10(np.maximum(np.asarray(pressures, dtype=float), 1e-300))
    lo, hi = (p.min(), p.max()) if len(p) else (0, 1)
    span = hi - lo if hi > lo else 1.0
    cmap = plt.get_cmap("viridis")
    return [cmap(0.9 * (v - lo) / span) for v in p]


def centres(edges):
    e = np.asarray(edges, dtype=float)
    return 0.5 * (e[1:] + e[:-1])


def fmt_pressure(p):
    return f"P = {p:.3g} Pa"


def spread(items, key, most=8):
    """At most `most` of the sorted items, evenly spaced in the order of key (keeps ends)."""
    items = sorted(items, key=key)
    if len(items) <= most:
        return items
    picks = np.unique(np.round(np.linspace(0, len(items) - 1, most)).astype(int))
    return [items[i] for i in picks]
