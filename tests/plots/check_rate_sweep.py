#!/usr/bin/env python3
"""Physics test of the compression-rate sweep's CI twin (studies/rate-sweep-ci.json: N = 256,
dimensionless rates 1e-4 and 1e-1, glass beads at mu = 0.3 and mu = infinity, droplets): run
it into a fresh database, plot it, and check from the database with the standard library only:

  - every bisection converged to its tolerance;
  - every job recorded its rate in all three units, consistently: the dimensionless rate is
    the one the study set, and edge speed = strain rate x box edge at the target phi;
  - compressing 1000 times faster jams glass beads looser: phi_c rises by more than 0.01 at
    both frictions (Table I: 0.576 to 0.604 over its rates), and not for the droplets by more
    than 0.01 (the paper: rate-independent);
  - isostaticity at mu = infinity: at the slow rate the free fit's Z_c, rattlers removed, is
    within 0.15 of 4, and below the fast rate's;
  - the droplets' Z_c is within 0.3 of 6 at both rates;
  - tools/plot wrote rate_sweep (PNG and SVG) and listed it;
  - given the database twice (a study run in parts), tools/plot draws the same rate_sweep:
    a history in both counts once;
  - tools/rate-sweep-table prints one row per system and rate, with each history's phi_c.

    check_rate_sweep.py --bin BUILD/bin --source SOURCE_DIR [--jobs K] [--keep DIR]
"""
import json
import math
import os
import sqlite3
import sys

from plot_test_support import arguments, figure_problems, finish, plot, run, run_study


def system(spec):
    scene = spec["scene"]
    if scene.get("material") == "silicone_droplets":
        return "droplets"
    return "glass_mu_inf" if scene.get("friction") == "infinity" else "glass_mu0.3"


def histories(db):
    out = {}
    for hid, spec, status, lo, hi, phi_c, stage in db.execute(
            "SELECT h.id, h.spec, b.status, b.lo, b.hi, b.phi_c, st.spec FROM histories h "
            "JOIN bisections b ON b.history_id = h.id JOIN stages st ON st.id = h.stage_id"):
        spec = json.loads(spec)
        fit = db.execute("SELECT z_c, z_c_se FROM fits WHERE history_id = ? AND mode = 'free' "
                         "AND status = 'ok'", (hid,)).fetchone()
        out[(system(spec), spec["protocol"]["rate"])] = dict(
            id=hid, status=status, lo=lo, hi=hi, phi_c=phi_c, z_c=fit[0] if fit else None,
            tolerance=json.loads(stage)["tolerance"])
    return out


def check_rates(db):
    problems, n = [], 0
    for spec, raw in db.execute("SELECT j.spec, r.raw FROM jobs j JOIN results r ON r.job_id = j.id"):
        spec, r = json.loads(spec), json.loads(raw)
        n += 1
        want = spec["protocol"]["rate"]
        if r.get("rate_unit") != "dimensionless" or not math.isclose(
                r.get("rate_dimensionless", -1), want, rel_tol=1e-12):
            problems.append(f"job {spec}: rate {r.get('rate_dimensionless')} "
                            f"{r.get('rate_unit')}, want {want} dimensionless")
        elif r.get("box") and not math.isclose(r["rate_edge_speed"],
                                               r["rate_strain_rate"] * r["box"], rel_tol=1e-9):
            problems.append(f"job {spec}: edge speed {r['rate_edge_speed']} is not strain rate "
                            f"{r['rate_strain_rate']} x box {r['box']}")
    if n == 0:
        problems.append("no results")
    return problems


def check_physics(hs):
    problems = []
    for key, h in sorted(hs.items()):
        print(f"{key}: phi_c {h['phi_c']} [{h['lo']}, {h['hi']}] {h['status']}, Z_c {h['z_c']}")
        if h["status"] != "converged" or h["hi"] - h["lo"] > h["tolerance"] + 1e-12:
            problems.append(f"{key}: bisection {h['status']} [{h['lo']}, {h['hi']}]")
    want = [(s, r) for s in ("glass_mu0.3", "glass_mu_inf", "droplets") for r in (1e-4, 0.1)]
    missing = [k for k in want if k not in hs or hs[k]["phi_c"] is None]
    if missing:
        return problems + [f"no phi_c for {missing}"]
    for s in ("glass_mu0.3", "glass_mu_inf"):
        rise = hs[(s, 0.1)]["phi_c"] - hs[(s, 1e-4)]["phi_c"]
        if not rise > 0.01:
            problems.append(f"{s}: phi_c rises by {rise:.4f} from rate 1e-4 to 1e-1, want > 0.01")
    drop_rise = abs(hs[("droplets", 0.1)]["phi_c"] - hs[("droplets", 1e-4)]["phi_c"])
    if not drop_rise < 0.01:
        problems.append(f"droplets: phi_c moves by {drop_rise:.4f} with rate, want < 0.01")
    slow, fast = hs[("glass_mu_inf", 1e-4)]["z_c"], hs[("glass_mu_inf", 0.1)]["z_c"]
    if slow is None or abs(slow - 4) > 0.15:
        problems.append(f"mu = infinity, rate 1e-4: Z_c {slow}, want within 0.15 of 4")
    elif fast is None or not slow < fast:
        problems.append(f"mu = infinity: Z_c {slow} at rate 1e-4, {fast} at 1e-1, want it lower")
    for r in (1e-4, 0.1):
        z = hs[("droplets", r)]["z_c"]
        if z is None or abs(z - 6) > 0.3:
            problems.append(f"droplets, rate {r}: Z_c {z}, want within 0.3 of 6")
    return problems


def check_parts(args, work, db_path, single):
    """The sweep figure of the database given twice, as a study run in two parts that share
    every history, must be the figure of the database alone."""
    twin = os.path.join(work, "twin.db")
    with sqlite3.connect(db_path) as src, sqlite3.connect(twin) as dst:
        src.backup(dst)
    out = os.path.join(work, "plots-parts")
    plot(args, [db_path, twin], out)
    with open(os.path.join(single, "rate_sweep.png"), "rb") as a, \
            open(os.path.join(out, "rate_sweep.png"), "rb") as b:
        if a.read() != b.read():
            return ["rate_sweep.png of the database given twice differs from that of it alone: "
                    "histories in both parts were counted twice"]
    return []


def check_table(args, db_path, hs):
    """tools/rate-sweep-table's rows against the bisections (one seed: phi_c is the history's)."""
    proc = run([os.path.join(args.source, "tools", "rate-sweep-table"), "--db", db_path])
    if proc.returncode != 0:
        return [f"tools/rate-sweep-table failed: {proc.stdout}"]
    rows = [line for line in proc.stdout.splitlines() if line.startswith("| ") and
            not line.startswith("| rate")]
    problems = []
    if len(rows) != len(hs):
        problems.append(f"tools/rate-sweep-table printed {len(rows)} rows for {len(hs)} histories:"
                        f"\n{proc.stdout}")
    printed = sorted(line.split("|")[3].split()[0] for line in rows)
    want = sorted(f"{h['phi_c']:.4f}" for h in hs.values() if h["phi_c"] is not None)
    if printed != want:
        problems.append(f"tools/rate-sweep-table phi_c {printed}, the bisections' {want}")
    return problems


def main():
    args = arguments(__doc__.splitlines()[0])
    work, db_path = run_study(args, "rate-sweep-ci", "jamlab-rate-sweep-")
    db = sqlite3.connect(db_path)
    problems = check_rates(db) + check_physics(histories(db))
    out = os.path.join(work, "plots")
    problems += figure_problems(out, "rate_sweep", plot(args, db_path, out))
    problems += check_parts(args, work, db_path, out)
    problems += check_table(args, db_path, histories(db))
    return finish(args, work, problems, "rate sweep measured, consistent and plotted")


if __name__ == "__main__":
    sys.exit(main())
