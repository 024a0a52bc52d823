"""What the plot tests share: arguments, a fresh study database, and checks of written figures.
Standard library only; tools/plot itself runs under /usr/bin/python3 (Debian's matplotlib)."""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def arguments(description):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--bin", required=True, help="folder with jamlab and jamlab-worker")
    ap.add_argument("--source", required=True, help="source tree (studies/, tools/)")
    ap.add_argument("--jobs", type=int, help="passed to jamlab run")
    ap.add_argument("--keep", help="use this folder instead of a temporary one and keep it")
    return ap.parse_args()


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(proc.stdout[-4000:], flush=True)
    return proc


def run_study(args, study, prefix, folder="studies"):
    """Runs FOLDER/STUDY.json (FOLDER under the source tree) into a fresh database; returns
    (work folder, database path)."""
    work = args.keep or tempfile.mkdtemp(prefix=prefix)
    os.makedirs(work, exist_ok=True)
    db = os.path.join(work, study + ".db")
    if os.path.exists(db):
        sys.exit(f"{db} exists already: the test needs a fresh database")
    cmd = [os.path.join(args.bin, "jamlab"), "run",
           os.path.join(args.source, folder, study + ".json"), "--db", db]
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    if run(cmd).returncode != 0:
        sys.exit("jamlab run failed")
    return work, db


def plot(args, db, out):
    """Runs tools/plot on one database, or on a list of them; returns what it printed (the
    paths it wrote)."""
    dbs = [db] if isinstance(db, str) else db
    proc = run([os.path.join(args.source, "tools", "plot"), *(a for d in dbs for a in ("--db", d)),
                "--out", out])
    if proc.returncode != 0:
        sys.exit("tools/plot failed")
    return proc.stdout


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


def figure_problems(out, name, listing):
    """What is wrong with figure NAME's PNG and SVG in OUT, given tools/plot's output."""
    problems = []
    for ext, check in (("png", check_png), ("svg", check_svg)):
        path = os.path.join(out, f"{name}.{ext}")
        if not os.path.exists(path):
            problems.append(f"{path}: missing")
        elif os.path.getsize(path) == 0:
            problems.append(f"{path}: empty")
        elif (why := check(path)) is not None:
            problems.append(f"{path}: {why}")
        elif path not in listing:
            problems.append(f"{path}: written but not listed by tools/plot")
    return problems


def finish(args, work, problems, ok):
    """Prints the verdict, removes the temporary folder on success; the exit status."""
    if problems:
        print("FAILED:\n  " + "\n  ".join(problems))
        return 1
    print(f"ok: {ok}")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0
