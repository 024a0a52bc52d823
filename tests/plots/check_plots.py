#!/usr/bin/env python3
"""Physics test of tools/plot: run the quickstart study into a fresh database, plot it, and
check that every expected figure exists, is non-empty and is a valid PNG / SVG; then render
`jamlab report --html` in headless Chromium (skipped, saying so, without chromium).

    check_plots.py --bin BUILD/bin --source SOURCE_DIR [--jobs K] [--keep DIR]

Only the standard library is used here; tools/plot itself runs under /usr/bin/python3
(Debian's matplotlib).
"""
import os
import sys

from browser_check import report_problems
from plot_test_support import arguments, figure_problems, finish, plot, run_study

# quickstart has an emulsion and a granular mu = 0.3 history: every figure is expected
# The paper's exponents each history's scaling figures must carry (Table I rows: droplets at
# 0.015 m/s, glass beads at mu = 0.3 and 20 m/s).
PAPER_LINES = {"pressure_phi": ["paper (Table I): alpha = 1.25", "paper (Table I): alpha = 1.52"],
               "z_phi": ["paper (Table I): beta = 0.51", "paper (Table I): beta = 0.47"]}
FIGURES = ["pressure_phi", "z_phi", "pressure_natural", "pressure_time", "force_normal", "force_tangential", "force_pooled",
           "gamma_pressure", "plasticity", "rdf", "contact_numbers"]


def main():
    args = arguments(__doc__.splitlines()[0])
    work, db = run_study(args, "quickstart", "jamlab-plots-")
    out = os.path.join(work, "plots")
    listing = plot(args, db, out)
    problems = [p for name in FIGURES for p in figure_problems(out, name, listing)]
    for name, lines in PAPER_LINES.items():
        path = os.path.join(out, name + ".svg")
        svg = open(path, encoding="utf-8").read() if os.path.exists(path) else ""
        problems += [f"{name}.svg: no line '{t}'" for t in lines if t not in svg]
    # The HTML report of the same database, rendered in a browser.
    html_problems, note = report_problems(os.path.join(args.bin, "jamlab"), db, work)
    print(note)
    problems += html_problems
    return finish(args, work, problems, f"{2 * len(FIGURES)} figures in {out}; {note}")


if __name__ == "__main__":
    sys.exit(main())
