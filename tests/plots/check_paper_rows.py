"""Which Table I row a history is drawn against: the nearest rate of its own system on a log
scale, and none for a history whose rate is not a box-edge speed in m/s (the table's unit)."""
import argparse
import os
import sys
from types import SimpleNamespace

ap = argparse.ArgumentParser()
ap.add_argument("--source", required=True)
args = ap.parse_args()
sys.path.insert(0, os.path.join(args.source, "tools"))

from plotting import paper  # noqa: E402  (paper.py needs only the standard library)


def info(hid, system, rate, unit=None):
    protocol = {"rate": rate} if unit is None else {"rate": rate, "rate_unit": unit}
    return SimpleNamespace(history=SimpleNamespace(id=hid), system=system,
                           spec={"protocol": protocol})


problems = []
rows = paper.rows_for_histories([
    info(1, "glass_mu0.3", 25.0),               # nearest 2e1
    info(2, "glass_mu0.3", 900.0),              # nearest 2e3 on a log scale (log 900/2e3 < log 900/2e2)
    info(3, "droplets", 0.015, "m/s"),
    info(4, "glass_mu0.3", 2e-4, "dimensionless"),  # another unit: not matched
    info(5, "glass_mu0.1", 20.0),               # a system the table does not hold
    info(6, "glass_mu_inf", 1.0),               # the only mu = inf row, whatever the rate
])
want = {1: 2e1, 2: 2e3, 3: 1.5e-2, 6: 2e2}
got = {k: r[2] for k, r in rows.items()}
if got != want:
    problems.append(f"rows by history: got {got}, want {want}")
if paper.row_for("glass_mu0.3", 2e2)[5] != 1.48:
    problems.append("the 2e2 m/s mu = 0.3 row should have alpha = 1.48")
for p in problems:
    print("FAIL:", p)
print("ok" if not problems else f"{len(problems)} problem(s)")
sys.exit(1 if problems else 0)
