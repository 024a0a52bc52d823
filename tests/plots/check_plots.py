#!/usr/bin/env python3
"""Physics test of tools/plot: run the quickstart study into a fresh database, plot it, and
check that every expected figure exists, is non-empty and is a valid PNG / SVG.

    check_plots.py --bin BUILD/bin --source SOURCE_DIR [--jobs K] [--keep DIR]

Only the standard library is used here; tools/plot itself runs under /usr/bin/python3
(Debian's matplotlib).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

# quickstart has an emulsion and a granular mu = 0.3 history: every figure is expected
FIGURES = ["pressure_phi", "z_phi", "pressure_time", "force_normal", "force_tangential",
           "gamma_pressure", "plasticity", "rdf", "contact_numbers"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def check_png(path):
    with open(path, "rb") as f:
        head = f.read(8)
    return None if head == PNG_SIGNATURE else f"bad PNG signature {head!r}"


def check_svg(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return f"not XML: {e}"
    tag = root.tag.rsplit("}", 1)[-1]
    return None if tag == "svg" else f"root element is <{tag}>, not <svg>"


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(proc.stdout[-4000:], flush=True)
    return proc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="folder with jamlab and jamlab-worker")
    ap.add_argument("--source", required=True, help="source tree (studies/, tools/)")
    ap.add_argument("--jobs", type=int, help="passed to jamlab run")
    ap.add_argument("--keep", help="use this folder instead of a temporary one and keep it")
    args = ap.parse_args()

    work = args.keep or tempfile.mkdtemp(prefix="jamlab-plots-")
    os.makedirs(work, exist_ok=True)
    db = os.path.join(work, "quickstart.db")
    if os.path.exists(db):
        sys.exit(f"{db} exists already: the test needs a fresh database")
    cmd = [os.path.join(args.bin, "jamlab"), "run",
           os.path.join(args.source, "studies", "quickstart.json"), "--db", db]
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    if run(cmd).returncode != 0:
        sys.exit("jamlab run failed")

    out = os.path.join(work, "plots")
    proc = run([os.path.join(args.source, "tools", "plot"), "--db", db, "--out", out])
    if proc.returncode != 0:
        sys.exit("tools/plot failed")

    problems = []
    for name in FIGURES:
        for ext, check in (("png", check_png), ("svg", check_svg)):
            path = os.path.join(out, f"{name}.{ext}")
            if not os.path.exists(path):
                problems.append(f"{path}: missing")
            elif os.path.getsize(path) == 0:
                problems.append(f"{path}: empty")
            elif (why := check(path)) is not None:
                problems.append(f"{path}: {why}")
            elif path not in proc.stdout:
                problems.append(f"{path}: written but not listed by tools/plot")
    if problems:
        print("FAILED:\n  " + "\n  ".join(problems))
        return 1
    print(f"ok: {2 * len(FIGURES)} figures in {out}")
    if not args.keep:
        import shutil
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
