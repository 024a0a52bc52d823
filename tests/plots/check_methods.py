#!/usr/bin/env python3
"""Physics test of FIRE against damped MD (studies/relaxation-methods.json): run the study into
a fresh database, plot it, and check, from the database with the standard library only:

  - every history is paired: the same overrides but for protocol.relax.method;
  - every bisection converged to its tolerance;
  - in every pair FIRE spent fewer relaxation steps than damped MD (docs/performance.md: 4.7 to 18 times
    fewer when measured), and the two phi_c differ by less than 0.02 (the same packings);
  - far above phi_c (phi = 0.68) both methods find the same jammed state within 0.3 in Z and
    a factor 1.5 in pressure;
  - tools/plot wrote the relaxation_methods figure (PNG and SVG) and listed it.

    check_methods.py --bin BUILD/bin --source SOURCE_DIR [--jobs K] [--keep DIR]
"""
import json
import os
import sqlite3
import sys

from plot_test_support import arguments, figure_problems, finish, plot, run_study

METHOD = "protocol.relax.method"


def histories(db):
    rows = db.execute(
        "SELECT h.id, h.params, b.status, b.lo, b.hi, st.spec FROM histories h "
        "JOIN bisections b ON b.history_id = h.id JOIN stages st ON st.id = h.stage_id").fetchall()
    out = []
    for hid, params, status, lo, hi, spec in rows:
        p = json.loads(params)
        steps = db.execute(
            "SELECT SUM(r.steps - r.compression_steps) FROM bisection_probes bp "
            "JOIN bisections b ON b.id = bp.bisection_id JOIN results r ON r.job_id = bp.job_id "
            "WHERE b.history_id = ?", (hid,)).fetchone()[0]
        at = {round(phi, 6): (c, pr, z) for phi, c, pr, z in db.execute(
            "SELECT r.phi, r.classification, r.pressure, r.z FROM job_uses u "
            "JOIN results r ON r.job_id = u.job_id WHERE u.history_id = ?", (hid,))}
        out.append(dict(id=hid, method=p.get(METHOD, "damped_md"),
                        key=json.dumps({k: v for k, v in p.items() if k != METHOD},
                                       sort_keys=True),
                        status=status, lo=lo, hi=hi, tolerance=json.loads(spec)["tolerance"],
                        steps=steps, at=at))
    return out


def check_pairs(hs):
    problems, groups = [], {}
    for h in hs:
        groups.setdefault(h["key"], {})[h["method"]] = h
        if h["status"] != "converged" or h["hi"] - h["lo"] > h["tolerance"] + 1e-12:
            problems.append(f"history {h['id']}: bisection {h['status']} [{h['lo']}, {h['hi']}]")
    for key, g in groups.items():
        if set(g) != {"damped_md", "fire"}:
            problems.append(f"{key}: methods {sorted(g)}, want damped_md and fire")
            continue
        md, fire = g["damped_md"], g["fire"]
        print(f"{key}: phi_c MD [{md['lo']:.4f}, {md['hi']:.4f}] {md['steps']} steps, "
              f"FIRE [{fire['lo']:.4f}, {fire['hi']:.4f}] {fire['steps']} steps")
        if not fire["steps"] < md["steps"]:
            problems.append(f"{key}: FIRE {fire['steps']} relaxation steps, MD {md['steps']}")
        if abs(0.5 * (fire["lo"] + fire["hi"]) - 0.5 * (md["lo"] + md["hi"])) >= 0.02:
            problems.append(f"{key}: phi_c FIRE {fire['lo']}, MD {md['lo']}")
        a, b = md["at"].get(0.68), fire["at"].get(0.68)
        if a is None or b is None or a[0] != "jammed" or b[0] != "jammed":
            problems.append(f"{key}: phi = 0.68 MD {a}, FIRE {b}, want both jammed")
        elif abs(a[2] - b[2]) > 0.3 or not 1 / 1.5 < b[1] / a[1] < 1.5:
            problems.append(f"{key}: phi = 0.68 MD P={a[1]:.4g} Z={a[2]:.4f}, "
                            f"FIRE P={b[1]:.4g} Z={b[2]:.4f}")
    if len(groups) < 2:
        problems.append(f"{len(groups)} pairs, the study has 6")
    return problems


def main():
    args = arguments(__doc__.splitlines()[0])
    work, db_path = run_study(args, "relaxation-methods", "jamlab-methods-")
    problems = check_pairs(histories(sqlite3.connect(db_path)))
    out = os.path.join(work, "plots")
    problems += figure_problems(out, "relaxation_methods", plot(args, db_path, out))
    return finish(args, work, problems, "relaxation methods paired and plotted")


if __name__ == "__main__":
    sys.exit(main())
