"""The finite-size fit recovers a planted limit: phi_c(N) = 0.645 - 0.3 N^-0.6 with seed
noise, read through a v_ensembles table as the schema defines it, and finite_size.png is drawn."""
import argparse
import os
import random
import sqlite3
import subprocess
import sys
import tempfile

ap = argparse.ArgumentParser()
ap.add_argument("--source", required=True)
args = ap.parse_args()
sys.path.insert(0, os.path.join(args.source, "tools"))

PY = "/usr/bin/python3"
if subprocess.run([PY, "-c", "import matplotlib, numpy"], capture_output=True).returncode:
    print("SKIP: /usr/bin/python3 lacks matplotlib (Debian python3-matplotlib)")
    sys.exit(0)

PHI_INF, A, X = 0.645, 0.3, 0.6
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "fs.db")
    db = sqlite3.connect(path)
    # Only what the plot reads, with v_table present so that tools/plot accepts the file.
    db.executescript("""
      CREATE TABLE v_table (x);
      CREATE TABLE studies (name, version);
      INSERT INTO studies VALUES ('fs', 1);
      CREATE TABLE v_ensembles (study, version, material, force_law, friction, rate, n, n_seeds,
        phi_c_mean, phi_c_ci68, window_width, window_unresolved, phi_half, phi_half_ci68,
        contradictions);
    """)
    rnd = random.Random(4)
    for n in (500, 1000, 2000, 4000, 10000):
        err = 0.02 * n ** -0.5
        phi = PHI_INF - A * n ** -X + rnd.gauss(0, err)
        db.execute("INSERT INTO v_ensembles VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                   ("fs", 1, "silicone_droplets", "emulsion_nonlinear", 0, 0.015, n, 3, phi, err,
                    0.2 * n ** -0.5, 0, phi, err, 1 if n == 500 else 0))
    db.commit()
    db.close()

    code = f"""
import sys; sys.path.insert(0, {os.path.join(args.source, 'tools')!r})
from plotting.common import Output
from plotting.finite_size import load_ensembles, fit_limit, fit_width, plot_finite_size
import sqlite3
db = sqlite3.connect({path!r})
groups = load_ensembles(db)
assert len(groups) == 1, groups
pts = list(groups.values())[0]
fit = fit_limit(pts)
w = fit_width(pts)
plot_finite_size(Output({os.path.join(tmp, 'plots')!r}), db)
print(fit['phi_inf'], fit['se'], fit['x'], w['y'])
"""
    out = subprocess.run([PY, "-c", code], capture_output=True, text=True)
    if out.returncode:
        print(out.stdout, out.stderr)
        sys.exit(1)
    phi_inf, se, x, y = map(float, out.stdout.split()[-4:])
    print(f"phi_c(inf) = {phi_inf:.5f} +- {se:.5f} (planted {PHI_INF}), x = {x:.2f}, width exponent {y:.2f}")
    ok = abs(phi_inf - PHI_INF) <= 3 * se and se < 0.01 and abs(y - 0.5) < 0.05
    drawn = os.path.exists(os.path.join(tmp, "plots", "finite_size.png"))
    sys.exit(0 if ok and drawn else 1)
