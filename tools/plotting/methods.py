"""FIRE against damped MD on the same packings (studies/relaxation-methods.json, docs/plots.md).

Two histories are a pair when their job specs differ only in protocol.relax.method, in one
study or in two run into the same database (table1.json and table1-damped-md.json): with the
same scene.seed they compress the same packings, so what differs is the relaxation alone.
Panel 1 is speed against accuracy for phi_c: the bisection's relaxation steps against its
bracket; panels 2 and 3 compare pressure and Z of the probes both methods ran at the same
phi.

`compare` gives the same pairs as numbers, for the reports (tools/reproduction --methods and the
HTML report): each method's phi_c, fit and cost, and the difference FIRE - damped MD."""
import copy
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
    """Histories grouped by their job spec without the relaxation method; only groups with
    both methods. The spec, not the overrides, decides: a study that pins scene.seed to the
    seed another derives has different overrides for the same packings."""
    groups = {}
    for h in histories:
        rest = copy.deepcopy(h.spec)
        method = rest.get("protocol", {}).get("relax", {}).pop("method", DEFAULT_METHOD)
        key = json.dumps(rest, sort_keys=True)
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
    # Log only where the costs span a decade: within one, matplotlib labels the minor ticks of
    # a log axis and they overlap.
    lo, hi = ax_c.dataLim.intervalx
    if lo > 0 and hi / lo >= 10:
        ax_c.set_xscale("log")
    else:
        ax_c.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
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


@dataclass
class MethodResult:
    """One history's answer and what it cost: phi_c with its bracket, the free fit, and the
    jobs, steps and worker time of every job the history used."""
    phi_c: float | None
    half_width: float | None
    z_c: float | None
    alpha: float | None
    beta: float | None
    jobs: int
    steps: int
    worker_s: float
    not_converged: int


@dataclass
class Comparison:
    scene: str        # the histories' label and seed
    results: dict     # method -> MethodResult

    # The fields whose FIRE - MD difference the reports print, with their digits.
    COMPARED = (("phi_c", 4), ("z_c", 2), ("alpha", 2), ("beta", 2))

    def difference(self, name):
        """FIRE - damped MD of one MethodResult field, or None."""
        fire, md = self.results.get("fire"), self.results.get("damped_md")
        a, b = (getattr(fire, name, None), getattr(md, name, None))
        return None if a is None or b is None else a - b

    def differences(self):
        """[(FIRE - MD or None, digits)] of the COMPARED fields, in their order."""
        return [(self.difference(name), digits) for name, digits in self.COMPARED]

    def cost_ratio(self):
        """FIRE's worker time as a share of damped MD's, or None."""
        fire, md = self.results.get("fire"), self.results.get("damped_md")
        return fire.worker_s / md.worker_s if fire and md and md.worker_s > 0 else None


def _result(db, h):
    below, above = bracket_packings(h)
    half = 0.5 * (above.phi - below.phi) if below and above else None
    fit = h.fits.get("free", {})
    jobs, steps, worker_s, capped = db.execute(
        "SELECT COUNT(*), COALESCE(SUM(r.steps), 0), COALESCE(SUM(r.wall_time), 0),"
        " COALESCE(SUM(r.status = 'not_converged'), 0) FROM results r"
        " WHERE r.job_id IN (SELECT job_id FROM job_uses WHERE history_id = ?)", (h.id,)).fetchone()
    return MethodResult(h.phi_c, half, fit.get("z_c"), fit.get("alpha"), fit.get("beta"), jobs,
                        steps, worker_s, capped)


def compare(db, histories):
    """[Comparison] for every pair of histories that differ only in the relaxation method."""
    out = []
    for p in pairs(histories):
        seed = next(iter(p.histories.values())).spec.get("scene", {}).get("seed")
        out.append(Comparison(f"{p.scene}, seed {seed}",
                              {m: _result(db, h) for m, h in sorted(p.histories.items())}))
    return out
