#!/usr/bin/env python3
"""Seed-pooled scaling figures: the pooling against a hand-computed oracle (three planted seeds,
known log-means and standard error), then pressure_seeds and z_seeds drawn from a real
three-seed study (tests/plots/studies/seeds-ci.json, N = 64, seconds on 2 cores).

    check_seed_scaling.py --bin BUILD/bin --source SOURCE_DIR [--jobs K] [--keep DIR]
"""
import os
import subprocess
import sys

from plot_test_support import arguments, figure_problems, finish, plot, run_study

# Runs under /usr/bin/python3 (numpy): seeds at phi_c 0.60, 0.61, 0.62, each with packings at
# dphi = 0.01 and 0.1 whose pressures are 10^(1 + s) and 10^(3 + s) for seed offset s.
ORACLE = r"""
import sys, math
from types import SimpleNamespace as NS
sys.path.insert(0, sys.argv[1])
import numpy as np
from plotting.seed_scaling import _pooled
def seed(phi_c, s):
    packs = [NS(phi=phi_c + d, pressure=10 ** (e + s), z=None) for d, e in ((0.01, 1), (0.1, 3))]
    return NS(phi_c=phi_c, fits={}, jammed=lambda: packs)
offsets = [0.0, 0.1, 0.5]
members = [seed(0.60 + 0.01 * i, s) for i, s in enumerate(offsets)]
edges = np.array([0.005, 0.02, 0.05, 0.2])
mean, se, n = _pooled(members, "pressure", edges)
sd = float(np.std(offsets, ddof=1))
want_mean = [1 + np.mean(offsets), math.nan, 3 + np.mean(offsets)]
assert list(n) == [3, 0, 3], n
assert abs(mean[0] - want_mean[0]) < 1e-12 and abs(mean[2] - want_mean[2]) < 1e-12, mean
assert math.isnan(mean[1]), mean
assert abs(se[0] - sd / math.sqrt(3)) < 1e-12 and abs(se[2] - sd / math.sqrt(3)) < 1e-12, se
assert _pooled(members[:1], "pressure", edges) is None  # one seed: nothing to pool
print("oracle ok")
"""


def main():
    args = arguments(__doc__.splitlines()[0])
    problems = []
    oracle = subprocess.run(["/usr/bin/python3", "-c", ORACLE, os.path.join(args.source, "tools")],
                            capture_output=True, text=True)
    print(oracle.stdout + oracle.stderr)
    if oracle.returncode != 0:
        problems.append("the pooling disagrees with the oracle (above)")
    work, db = run_study(args, "seeds-ci", "jamlab-seed-scaling-", "tests/plots/studies")
    out = os.path.join(work, "plots")
    listing = plot(args, db, out)
    for name in ("pressure_seeds", "z_seeds"):
        problems += figure_problems(out, name, listing)
        path = os.path.join(out, name + ".svg")
        if os.path.exists(path) and "(3 seeds)" not in open(path, encoding="utf-8").read():
            problems.append(f"{name}.svg: no ensemble of 3 seeds in the legend")
    return finish(args, work, problems, "seed-pooled scaling figures")


if __name__ == "__main__":
    sys.exit(main())
