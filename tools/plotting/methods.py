"""FIRE against damped MD on the same packings (studies/relaxation-methods.json, docs/plots.md).

Two histories are a pair when their overrides differ only in protocol.relax.method: with
scene.seed pinned they compress the same packings, so what differs is the relaxation alone.
Panel 1 is speed against accuracy for phi_c: the bisection's relaxation steps against its
bracket; panels 2 and 3 compare pressure and Z of the probes both methods ran at the same
phi."""
import json
from dataclasses import dataclass

from .common import history_colour, plt
from .data import bracket_packings

METHOD = "protocol.relax.method"
DEFAULT_METHOD = "damped_md"  # the engine's default (docs/job-reference.md, protocol)
MARKERS = {"damped_md": "o", "fire": "s"}


@dataclass
class Pair:
    scene: str        # legend label of the scene (history label without the method)
    histories: dict   # method -> History


def pairs(histories):
    """Histories grouped by every override but the relaxation method; only groups with both
    methods."""
    groups = {}
    for h in histories:
        method = h.params.get(METHOD, DEFAULT_METHOD)
        rest = {k: v for k, v in h.params.items() if k != METHOD}
        key = (h.study, h.version, json.dumps(rest, sort_keys=True))
        groups.setdefault(key, Pair(h.label, {}))
        groups[key].histories[method] = h
    return [g for g in groups.values() if len(g.histories) > 1]


def relaxation_steps(db, history_id):
    """Steps after the compression, summed over the bisection's probes."""
    row = db.execute(
        "SELECT SUM(r.steps - r.compression_steps) FROM bisection_probes p "
        "JOIN bisections b ON b.id = p.bisection_id JOIN results r ON r.job_id = p.job_id "
        "WHERE b.history_id = ?", (history_id,)).fetchone()
    return row[0] or 0


def same_phi(a, b):
    """Packings of histories a and b at the same phi, jammed in both: [(pa, pb)]."""
    by_phi = {round(p.phi, 9): p for p in b.jammed()}
    return [(p, by_phi[round(p.phi, 9)]) for p in a.jammed() if round(p.phi, 9) in by_phi]


def plot_methods(out, db, histories):
    found = pairs(histories)
    if not found:
        out.skip("relaxation_methods", "no two histories that differ only in protocol.relax.method")
        return []
    scenes = sorted({p.scene for p in found})
    colour = {s: history_colour(i) for i, s in enumerate(scenes)}
    fig, (ax_c, ax_p, ax_z) = plt.subplots(1, 3, figsize=(15, 4.6))
    for pair in found:
        c = colour[pair.scene]
        points = []
        for method, h in sorted(pair.histories.items()):
            below, above = bracket_packings(h)
            if below is None or above is None:
                continue
            steps = relaxation_steps(db, h.id)
            mid, half = 0.5 * (below.phi + above.phi), 0.5 * (above.phi - below.phi)
            ax_c.errorbar([steps], [mid], yerr=[half], fmt=MARKERS.get(method, "^"), color=c,
                          ms=6, capsize=2)
            points.append((steps, mid))
        if len(points) > 1:
            ax_c.plot(*zip(*points), "-", color=c, lw=0.6, alpha=0.6)
        md, fire = pair.histories.get("damped_md"), pair.histories.get("fire")
        if md and fire:
            matched = same_phi(md, fire)
            ax_p.loglog([a.pressure for a, _ in matched], [b.pressure for _, b in matched], "o",
                        color=c, ms=4, alpha=0.8)
            ax_z.plot([a.z for a, _ in matched], [b.z for _, b in matched], "o", color=c, ms=4,
                      alpha=0.8)
    for s in scenes:
        ax_c.plot([], [], "-", color=colour[s], label=s)
    for method, marker in MARKERS.items():
        ax_c.plot([], [], marker, color="gray", label=method)
    ax_c.set_xscale("log")
    ax_c.set_xlabel("cost: relaxation steps of the bisection (all probes)")
    ax_c.set_ylabel("phi_c (bracket of the bisection)")
    ax_c.set_title("phi_c against cost; a line joins the same packings", fontsize=9)
    ax_c.legend(fontsize=7, framealpha=0.6)
    for ax, name in ((ax_p, "pressure [Pa]"), (ax_z, "Z")):
        lo, hi = ax.get_xlim()
        lo, hi = min(lo, ax.get_ylim()[0]), max(hi, ax.get_ylim()[1])
        ax.plot([lo, hi], [lo, hi], "k:", lw=0.8)
        ax.set_xlabel(f"{name}, damped MD")
        ax.set_ylabel(f"{name}, FIRE")
        ax.set_title(f"{name} of the same compressed state, jammed under both", fontsize=9)
    fig.suptitle("Relaxation at constant volume: FIRE against damped MD", fontsize=10)
    out.save(fig, "relaxation_methods", rect=(0, 0, 1, 0.95))
    return found
