#!/usr/bin/env python3
"""tools/plot on what is not a study database answers with one line naming the file, exit 1,
and no Python traceback: a missing file, a text file, an SQLite file of another program.

    check_plot_errors.py --source SOURCE_DIR
"""
import argparse
import os
import sqlite3
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--source", required=True)
    args = ap.parse_args()
    # Removed afterwards: every ctest run used to leave one behind in /tmp.
    with tempfile.TemporaryDirectory(prefix="jamlab-plot-errors-") as work:
        return check(args.source, work)


def check(source, work):
    text = os.path.join(work, "notes.db")
    with open(text, "w") as f:
        f.write("not a database\n")
    other = os.path.join(work, "other.db")
    sqlite3.connect(other).execute("CREATE TABLE t (x)")
    problems = []
    for path in (os.path.join(work, "missing.db"), text, other):
        proc = subprocess.run([os.path.join(source, "tools", "plot"), "--db", path, "--out",
                               os.path.join(work, "out")], capture_output=True, text=True)
        said = (proc.stdout + proc.stderr).strip()
        print(f"{os.path.basename(path)}: exit {proc.returncode}: {said}")
        if proc.returncode != 1 or "Traceback" in said or len(said.splitlines()) != 1 \
                or path not in said:
            problems.append(f"{path}: exit {proc.returncode}, said {said!r}")
    if problems:
        print("FAILED:\n  " + "\n  ".join(problems))
        return 1
    print("ok: every bad database got one line naming it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
