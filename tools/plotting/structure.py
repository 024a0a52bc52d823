"""P(Sigma), g(r) and P(z) (paper Figs. 7, 9, 10)."""
import numpy as np

from .common import centres, fmt_pressure, history_colour, panels, plt, pressure_colours, spread
from .data import distribution, near_phi_c


def plot_plasticity(out, db, histories):
    cases = []
    for h in histories:
        curves = [(p, d) for p in h.jammed()
                  for d in [distribution(db, p.job_id, "plasticity.histogram")] if d]
        if curves:
            cases.append((h, spread(curves, key=lambda c: c[0].pressure)))
    if not cases:
        out.skip("plasticity", "no history with finite friction (no plasticity.histogram)")
        return
    fig, axes = panels(len(cases))
    for ax, (h, curves) in zip(axes, cases):
        for (p, (edges, values, _)), col in zip(curves, pressure_colours([c[0].pressure for c in curves])):
            sliding = p.measurements.get("plasticity.sliding_fraction")
            text = fmt_pressure(p.pressure)
            if sliding is not None:
                text += f", sliding {100 * sliding:.0f}%"
            ax.plot(centres(edges), values, "-", color=col, label=text)
        ax.set_xlabel("Sigma = |f_t| / (mu |f_n|)")
        ax.set_ylabel("P(Sigma)")
        ax.set_title(h.label, fontsize=9)
        ax.legend(fontsize=6)
    out.save(fig, "plasticity")


def _chosen(histories):
    """The jammed packing nearest phi_c of each history, with its label."""
    chosen = []
    for i, h in enumerate(histories):
        p = near_phi_c(h)
        if p is not None:
            chosen.append((i, h, p))
    return chosen


def plot_rdf(out, db, histories):
    rows = []
    for i, h, p in _chosen(histories):
        d = distribution(db, p.job_id, "rdf")
        diameter = p.measurements.get("rdf.mean_diameter")
        if d is None:
            continue
        if diameter is None:
            diameter = 2 * float(np.mean(np.diff(d[0]))) / 0.01  # fallback: dr = 0.01 diameters
        rows.append((i, h, p, centres(d[0]) / diameter, np.asarray(d[1], dtype=float)))
    if not rows:
        out.skip("rdf", "no g(r) stored")
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    first = ax.inset_axes([0.42, 0.55, 0.26, 0.4])
    second = ax.inset_axes([0.73, 0.55, 0.26, 0.4])
    for i, h, p, r, g in rows:
        c = history_colour(i)
        lab = f"{h.label}, phi = {p.phi:.4f}, {fmt_pressure(p.pressure)}"
        ax.plot(r, g, "-", color=c, lw=1, label=lab)
        first.plot(r, g, "-", color=c, lw=1)
        second.plot(r, g, "-", color=c, lw=1)
    first.set_xlim(0.9, 1.15)
    first.set_title("first peak", fontsize=7)
    second.set_xlim(1.5, 2.2)
    top = max(float(np.max(g[(r > 1.5) & (r < 2.2)], initial=1.0)) for _, _, _, r, g in rows)
    second.set_ylim(0, 1.1 * top)
    for x in (np.sqrt(3), 2.0):
        second.axvline(x, color="grey", ls=":", lw=0.8)
    second.set_title("second peak (sqrt 3, 2)", fontsize=7)
    for inset in (first, second):
        inset.tick_params(labelsize=6)
    ax.set_xlabel("r / <2R>")
    ax.set_ylabel("g(r)")
    # the first peak (height tens) is in its inset; the main panel shows the rest
    ax.set_xlim(0.8, max(float(r[-1]) for _, _, _, r, _ in rows))
    ax.set_ylim(0, max(3.0, 2.0 * top))
    ax.legend(fontsize=6, loc="lower right")
    ax.set_title("g(r) of the jammed packing nearest phi_c (first peak clipped, see inset)", fontsize=9)
    out.save(fig, "rdf")


def plot_contact_numbers(out, db, histories):
    rows = []
    for i, h, p in _chosen(histories):
        d = distribution(db, p.job_id, "contact_numbers")
        if d is not None:
            rows.append((i, h, p, d))
    if not rows:
        out.skip("contact_numbers", "no P(z) stored")
        return
    fig, axes = panels(len(rows))
    for ax, (i, h, p, (edges, values, _)) in zip(axes, rows):
        z = centres(edges)
        ax.bar(z, values, width=0.8, color=history_colour(i), alpha=0.6, label="P(z)")
        mean = p.measurements.get("contact_numbers.fit.mean")
        sd = p.measurements.get("contact_numbers.fit.sd")
        if mean is not None and sd:
            # the fit excludes floaters: scale the density by the fraction with contacts
            weight = 1.0 - (p.measurements.get("coordination.floater_fraction") or 0.0)
            x = np.linspace(z[0], z[-1], 300)
            ax.plot(x, weight * np.exp(-0.5 * ((x - mean) / sd) ** 2) / (sd * np.sqrt(2 * np.pi)),
                    "k-", lw=1, label=f"Gaussian: mean {mean:.2f}, sd {sd:.2f}")
        ax.set_xlabel("z (contacts per particle)")
        ax.set_ylabel("P(z)")
        ax.set_title(f"{h.label}, phi = {p.phi:.4f}", fontsize=8)
        ax.legend(fontsize=7)
    out.save(fig, "contact_numbers")
