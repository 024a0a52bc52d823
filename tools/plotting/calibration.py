"""Speed against accuracy: a calibration study's runs, their cost and their error against the
study's reference run (see studies/calibration.json and docs/plots.md).

A calibration study has one grid stage named 'reference' (a single job with every knob at its
strict end) and grid stages named 'knob NAME', each varying one field; the other fields stay
at the engine's defaults."""
import json
from dataclasses import dataclass

import matplotlib.pyplot as plt

ZERO_FLOOR = 1e-9  # errors of exactly 0 (bit-identical results) are drawn here
# Knobs that change the compression itself: a run with another value is another packing, so
# its error against the reference includes the packing-to-packing spread, not only the knob's.
TRAJECTORY_KNOBS = {"protocol.dt_fraction", "protocol.dt", "scene.n", "scene.seed",
                    "protocol.rate"}


@dataclass
class Run:
    knob: str          # field path, e.g. protocol.dt_fraction ('reference' for the reference)
    value: object      # the knob's value in this run
    status: str
    wall: float        # [s]
    steps: int
    n: int
    pressure: float | None
    z: float | None
    job: dict | None = None      # the job as the worker resolved it
    default: bool = False        # the value is the engine's default
    err_p: float | None = None   # |P - P_ref| / P_ref
    err_z: float | None = None   # |Z - Z_ref| / Z_ref
    within: bool = False
    cheapest: bool = False

    def particle_steps(self):
        return self.steps * self.n


def _field(obj, path):
    for key in path.split("."):
        if not isinstance(obj, dict) or key not in obj:
            return None
        obj = obj[key]
    return obj


def load_calibration(db, target_p=0.01, target_z=0.01):
    """(reference Run, [Run]) or None when the database holds no calibration study."""
    stages = db.execute("SELECT id, name, spec FROM stages WHERE kind = 'grid' "
                        "AND (name = 'reference' OR name LIKE 'knob %') ORDER BY id").fetchall()
    if not any(s["name"] == "reference" for s in stages):
        return None
    reference, runs = None, []
    for st in stages:
        axes = json.loads(st["spec"]).get("axes", {})
        knob = "reference" if st["name"] == "reference" else next(iter(axes), None)
        if knob is None:
            continue
        for r in db.execute(
                "SELECT r.status, r.wall_time, r.steps, r.pressure, r.z, r.raw FROM job_uses u "
                "JOIN results r ON r.job_id = u.job_id WHERE u.stage_id = ? ORDER BY r.job_id",
                (st["id"],)):
            job = json.loads(r["raw"]).get("job", {})
            run = Run(knob, _field(job, knob) if knob != "reference" else None, r["status"],
                      r["wall_time"] or 0.0, r["steps"] or 0, _field(job, "scene.n") or 0,
                      r["pressure"], r["z"], job)
            if knob == "reference":
                reference = run
            else:
                runs.append(run)
    if reference is None or not reference.pressure:
        return None
    # A knob's default is its value in the runs of the other knob stages, which leave it alone.
    for run in runs:
        other = next((o for o in runs if o.knob != run.knob), None)
        run.default = other is not None and _field(other.job, run.knob) == run.value
        if run.pressure is not None and run.z is not None and run.status != "unstable":
            run.err_p = abs(run.pressure - reference.pressure) / reference.pressure
            run.err_z = abs(run.z - reference.z) / reference.z
            run.within = run.err_p <= target_p and run.err_z <= target_z
    for knob in {r.knob for r in runs}:
        ok = [r for r in runs if r.knob == knob and r.within]
        if ok:
            min(ok, key=lambda r: r.wall).cheapest = True
    return reference, runs


def table(reference, runs, target_p, target_z):
    lines = [f"reference: P = {reference.pressure:.6g} Pa, Z = {reference.z:.5f}, "
             f"{reference.steps} steps, {reference.wall:.1f} s",
             f"targets: |dP|/P <= {target_p:g}, |dZ|/Z <= {target_z:g};  "
             "* cheapest within both, d engine default",
             f"{'knob':<24} {'value':>10} {'status':>14} {'steps':>9} {'wall s':>8} "
             f"{'dP/P':>9} {'dZ/Z':>9}"]
    for r in sorted(runs, key=lambda r: (r.knob, str(r.value))):
        mark = ("*" if r.cheapest else " ") + ("d" if r.default else " ") + (
            " new trajectory" if r.knob in TRAJECTORY_KNOBS else "")
        ep = f"{r.err_p:.2e}" if r.err_p is not None else "-"
        ez = f"{r.err_z:.2e}" if r.err_z is not None else "-"
        lines.append(f"{r.knob:<24} {str(r.value):>10} {r.status:>14} {r.steps:>9} "
                     f"{r.wall:>8.2f} {ep:>9} {ez:>9} {mark}")
    return "\n".join(lines)


def plot_calibration(out, db, target_p=0.01, target_z=0.01):
    loaded = load_calibration(db, target_p, target_z)
    if loaded is None:
        out.skip("calibration", "no calibration study (grid stages 'reference' and 'knob ...')")
        return None
    reference, runs = loaded
    knobs = sorted({r.knob for r in runs})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    markers = "osD^vP*X"
    for ax, attr, target, name in ((axes[0], "err_p", target_p, "pressure |dP| / P"),
                                   (axes[1], "err_z", target_z, "coordination |dZ| / Z")):
        for k, knob in enumerate(knobs):
            pts = [r for r in runs if r.knob == knob and getattr(r, attr) is not None]
            if not pts:
                continue
            xs = [r.wall for r in pts]
            ys = [max(getattr(r, attr), ZERO_FLOOR) for r in pts]
            label = knob + (" (new trajectory)" if knob in TRAJECTORY_KNOBS else "")
            ax.plot(xs, ys, markers[k % len(markers)], label=label, ms=6, alpha=0.85)
            for r, x, y in zip(pts, xs, ys):
                ax.annotate(str(r.value), (x, y), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
                if r.cheapest:
                    ax.plot([x], [y], "o", ms=13, mfc="none", mec="k", lw=1)
                if r.default:
                    ax.plot([x], [y], "k+", ms=12)
        ax.axhline(target, color="r", lw=0.8, ls="--")
        ax.axvline(reference.wall, color="gray", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cost: wall time of the run [s] (dotted: reference)")
        ax.set_ylabel(f"error of {name}")
        ax.set_title(f"{name}: dashed = target {target:g}, circle = cheapest within\n"
                     "both targets, + = engine default", fontsize=8)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Speed against accuracy (errors of 0 drawn at {ZERO_FLOOR:g})", fontsize=10)
    out.save(fig, "calibration", rect=(0, 0, 1, 0.95))
    return reference, runs
