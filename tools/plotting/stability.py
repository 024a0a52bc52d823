"""The stability map: time-step fraction against compression rate, one panel per grid stage
that has both axes. Each cell is one run: stable, or the failure the worker recorded
(unstable_cause at unstable_step)."""
import json

import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np

# Outcome -> (colour, legend text). 'stable' covers converged and not_converged: the run
# integrated to the end without a guard firing, which is all a stability map asks.
OUTCOMES = {
    "stable": ("#4caf50", "stable"),
    "time_step": ("#ff9800", "time step: omega_max dt >= 2 (guard)"),
    "overlap": ("#e53935", "overlap: xi/R above the law's validity"),
    "runaway": ("#8e24aa", "runaway: > 0.1 R per step"),
    "non_finite": ("#212121", "non-finite numbers"),
    "other": ("#9e9e9e", "failed otherwise (see attempts)"),
}


def load_stability_cells(db):
    """{stage name: [cell dicts]} for grid stages whose axes include dt_fraction and rate."""
    stages = {}
    for st in db.execute("SELECT id, name, spec FROM stages WHERE kind = 'grid' ORDER BY id"):
        axes = json.loads(st["spec"]).get("axes", {})
        if "protocol.dt_fraction" not in axes or "protocol.rate" not in axes:
            continue
        cells = []
        for r in db.execute(
                "SELECT j.spec, j.state, r.status, r.raw FROM job_uses u JOIN jobs j ON j.id = u.job_id "
                "LEFT JOIN results r ON r.job_id = j.id WHERE u.stage_id = ?", (st["id"],)):
            spec = json.loads(r["spec"])
            raw = json.loads(r["raw"]) if r["raw"] else {}
            if r["status"] in ("converged", "not_converged"):
                outcome, step = "stable", None
            elif r["status"] == "unstable":
                outcome = raw.get("unstable_cause") or "other"
                outcome = outcome if outcome in OUTCOMES else "other"
                step = raw.get("unstable_step")
            elif r["state"] == "failed":
                outcome, step = "other", None
            else:
                continue  # not run yet
            scene = spec.get("scene", {})
            resolved = raw.get("job", {}).get("scene", {})  # defaults filled in by the worker
            t_ref, radius = raw.get("t_ref"), resolved.get("radius")
            cells.append({
                "dt_fraction": spec["protocol"]["dt_fraction"],
                "rate": spec["protocol"]["rate"],
                "outcome": outcome, "step": step,
                "law": scene.get("force_law", ""), "material": scene.get("material", ""),
                "friction": scene.get("friction"),
                "gamma": spec["protocol"]["rate"] * t_ref / (2 * radius) if t_ref and radius else None,
            })
        if cells:
            stages[st["name"]] = cells
    return stages


def plot_stability(out, db):
    stages = load_stability_cells(db)
    if not stages:
        out.skip("stability_map", "no grid stage with protocol.dt_fraction and protocol.rate axes")
        return
    names = list(OUTCOMES)
    cmap = mcolors.ListedColormap([OUTCOMES[k][0] for k in names])
    fig, axes = plt.subplots(1, len(stages), figsize=(5.6 * len(stages), 5.2), squeeze=False)
    for ax, (stage, cells) in zip(axes[0], stages.items()):
        rates = sorted({c["rate"] for c in cells})
        dts = sorted({c["dt_fraction"] for c in cells})
        grid = np.full((len(dts), len(rates)), np.nan)
        for c in cells:
            y, x = dts.index(c["dt_fraction"]), rates.index(c["rate"])
            grid[y, x] = names.index(c["outcome"])
            if c["step"] is not None:
                ax.text(x, y, f"{c['step']}", ha="center", va="center", fontsize=7,
                        color="white" if c["outcome"] in ("non_finite", "runaway") else "black")
        ax.imshow(grid, origin="lower", cmap=cmap, vmin=-0.5, vmax=len(names) - 0.5,
                  aspect="auto")
        gammas = {c["rate"]: c["gamma"] for c in cells if c["gamma"]}
        ax.set_xticks(range(len(rates)))
        ax.set_xticklabels([f"{r:g}\n({gammas[r]:.1e})" if r in gammas else f"{r:g}"
                            for r in rates], fontsize=8)
        ax.set_yticks(range(len(dts)))
        ax.set_yticklabels([f"{d:g}" for d in dts])
        ax.set_xlabel("protocol.rate [m/s]  (gamma t_ref / 2R)")
        ax.set_ylabel("protocol.dt_fraction (dt / t_ref)")
        first = cells[0]
        mu = first["friction"]
        ax.set_title(f"{stage}: {first['law']}" + (f", mu={mu:g}" if mu else ""), fontsize=10)
    handles = [plt.Rectangle((0, 0), 1, 1, color=OUTCOMES[k][0]) for k in names]
    fig.legend(handles, [OUTCOMES[k][1] for k in names], loc="lower center", ncol=3, fontsize=8,
               frameon=False)
    fig.suptitle("Stability map (numbers: step at which the run was stopped)", fontsize=10)
    out.save(fig, "stability_map", rect=(0, 0.12, 1, 0.95))
