"""The HTML report in headless Chromium: every image decodes, the table has every history, and
no value reads NaN. Standard library only."""
import os
import re
import shutil
import sqlite3
import subprocess

CHROMIUM = ("chromium", "chromium-browser", "google-chrome")


def find_chromium():
    for name in CHROMIUM:
        path = shutil.which(name)
        if path:
            return path
    return None


def render(browser, page, screenshot=None):
    """The DOM after the page's scripts ran (and a screenshot when asked)."""
    base = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--virtual-time-budget=10000"]
    url = "file://" + os.path.abspath(page)
    if screenshot:
        subprocess.run(base + ["--window-size=1280,1500", f"--screenshot={screenshot}", url],
                       capture_output=True, timeout=180)
    proc = subprocess.run(base + ["--dump-dom", url], capture_output=True, text=True, timeout=180)
    return proc.stdout


def report_problems(jamlab, db, out_dir, screenshot=None):
    """(problems, note): runs `jamlab report --html`, renders it and checks it."""
    page = os.path.join(out_dir, "report.html")
    proc = subprocess.run([jamlab, "report", "--db", db, "--html", page], capture_output=True,
                          text=True)
    if proc.returncode != 0:
        return [f"jamlab report --html exited {proc.returncode}: {proc.stderr[-2000:]}"], ""
    browser = find_chromium()
    if not browser:
        return [], "SKIP browser check: no chromium on the PATH (Debian package chromium)"
    dom = render(browser, page, screenshot)
    problems = []
    m = re.search(r'id="selfcheck" data-figures="(\d+)" data-decoded="(\d+)"', dom)
    if not m:
        problems.append("the report's figure check did not run (no data-figures on #selfcheck)")
    elif int(m.group(1)) == 0 or m.group(1) != m.group(2):
        problems.append(f"figures: {m.group(1)} in the page, {m.group(2)} decoded")
    con = sqlite3.connect(db)
    labels = [r[0] for r in con.execute("SELECT label FROM v_table")]
    ensembles = con.execute("SELECT COUNT(*) FROM v_ensembles").fetchone()[0]
    table = re.search(r"<table class=\"t1\">(.*?)</table>", dom, re.S)
    rows = len(re.findall(r"<tr>", table.group(1))) - 1 if table else -1
    if rows != ensembles or ensembles == 0:
        problems.append(f"Table I has {rows} rows, the database {ensembles} ensembles")
    for label in labels:
        if label not in dom:
            problems.append(f"history {label!r} is missing from the report")
    text = re.sub(r"<script.*?</script>|<[^>]+>|data:image/[^'\"]+", " ", dom, flags=re.S)
    if re.search(r"\bnan\b", text, re.I):
        problems.append("a value reads NaN: " + re.search(r".{0,60}\bnan\b.{0,20}", text, re.I).group(0))
    return problems, f"report rendered in {os.path.basename(browser)}: {m.group(1) if m else '?'} figures"
