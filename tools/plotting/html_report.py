"""One self-contained HTML file for a study database: Table I beside the paper's values,
every figure inline, fit verdicts and contradictions, and the provenance of the numbers."""
import base64
import datetime
import html
import math
import os
import sqlite3
import tempfile

from . import paper
from .common import Output
from .isostatic import ensemble_fit
from .methods import compare as compare_methods
from .seeds import system_of

CAPTIONS = {
    "pressure_phi": "Pressure against phi - phi_c with the power-law fit (paper Fig. 3a)",
    "z_phi": "Z - Z_c against phi - phi_c with the power-law fit (paper Fig. 3b)",
    "pressure_seeds": "Pressure against phi - phi_c pooled over each ensemble's seeds, error bars "
                      "from the seed-to-seed scatter",
    "z_seeds": "Z - Z_c against phi - phi_c pooled over each ensemble's seeds, error bars from "
               "the seed-to-seed scatter",
    "pressure_natural": "Pressure in natural units (P / G for grains, P R / sigma for droplets)",
    "pressure_time": "Pressure against time across phi_c (paper Fig. 1)",
    "force_normal": "Distribution of normal forces P(f_n), pooled over a history's packings",
    "force_tangential": "Distribution of tangential forces P(f_t), pooled over a history's packings",
    "force_pooled": "P(f_n) and P(f_t) pooled over each history's packings, log-spaced bins",
    "gamma_pressure": "Participation number Gamma against pressure",
    "plasticity": "Distribution of the plasticity index P(Sigma)",
    "rdf": "Radial distribution function g(r)",
    "contact_numbers": "Distribution of contacts per particle P(z)",
    "rate_sweep": "phi_c and Z_c against the compression rate",
    "friction_sweep": "phi_c and Z_c against friction",
    "finite_size": "phi_c and the jamming window against N",
    "relaxation_methods": "FIRE against damped MD on the same compressed packings: phi_c "
                          "against the bisection's cost, and pressure and Z at the same phi",
}
def _fmt(v, prec, err=None):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if err:
        return f"{v:.{prec}f} &plusmn; {err:.{max(prec - 1, 1)}f}"
    return f"{v:.{prec}f}"


def _dev_cell(measured, err, ref, name):
    """The deviation from the paper, marked when it exceeds twice the combined uncertainty of
    the seeds (or the fit) and the paper's printed resolution."""
    if measured is None or ref is None:
        return "<td>-</td>"
    dev = measured - ref
    off = paper.outside(measured, err, ref, name)
    mark = " class='off' title='outside 2 combined uncertainties'" if off else ""
    return f"<td{mark}>{dev:+.{3 if name == 'phi_c' else 2}f}{' &#x2717;' if off else ''}</td>"


def _rows(db, study):
    where = "WHERE e.study = ?" if study else ""
    args = (study,) if study else ()
    q = f"""SELECT e.study, e.version, e.label, e.material, e.force_law, e.friction, e.rate,
                   e.rate_unit, e.n, e.n_seeds, e.phi_c_mean, e.phi_c_ci68, e.phi_half,
                   e.window_width, e.window_unresolved, e.z_c, e.z_c_lo, e.z_c_hi, e.alpha,
                   e.alpha_lo, e.alpha_hi, e.beta, e.beta_lo, e.beta_hi, e.contradictions,
                   e.ensemble_id, e.fit_quality, e.fit_causes
            FROM v_ensembles e {where}
            ORDER BY e.study, e.version,
                     (SELECT MIN(f.ensemble_id) FROM v_ensembles f WHERE f.study = e.study
                      AND f.version = e.version AND f.stage = e.stage),
                     e.rate DESC, e.ensemble_id"""
    return db.execute(q, args).fetchall()


def table_one(db, study):
    out = ["<table class='t1'><tr><th>system</th><th>rate</th><th>N</th><th>seeds</th>"
           "<th>phi_c</th><th>paper</th><th>dev</th><th>Z_c</th><th>paper</th><th>dev</th>"
           "<th>alpha</th><th>paper</th><th>dev</th><th>beta</th><th>paper</th><th>dev</th>"
           "<th>window</th><th>pooled fit</th><th>alpha, Z_c = 6</th><th>contra&shy;dictions</th></tr>"]
    count = 0
    for r in _rows(db, study):
        (st, ver, label, mat, law, fr, rate, unit, n, ns, pc, pc_ci, _ph, win, unres, zc, zlo,
         zhi, al, alo, ahi, be, blo, bhi, contra, _eid, quality, causes) = r
        scene = {"material": mat or "", "force_law": law or "", "friction": fr if fr is not None else 0}
        system = system_of(scene)
        ref = paper.row_for(system, rate) if unit != "dimensionless" else None
        cells = [f"<td>{html.escape(system)}<br><small>{html.escape(label)} [{html.escape(st)} v{ver}]</small></td>",
                 f"<td>{rate if rate is not None else '-'} {html.escape(unit or '')}</td>",
                 f"<td>{n}</td><td>{ns}</td>", f"<td>{_fmt(pc, 4, pc_ci)}</td>"]
        for val, err, idx, name, prec in ((pc, pc_ci, 3, "phi_c", 4),
                                           (zc, paper.half_width(zlo, zhi), 4, "z_c", 2),
                                           (al, paper.half_width(alo, ahi), 5, "alpha", 2),
                                           (be, paper.half_width(blo, bhi), 6, "beta", 2)):
            if name != "phi_c":
                cells.append(f"<td>{_fmt(val, prec, err)}</td>")
            cells.append(f"<td>{ref[idx] if ref else '-'}</td>")
            cells.append(_dev_cell(val, err, ref[idx] if ref else None, name))
        cells.append(f"<td>{'&lt;' if unres else ''}{_fmt(win, 4)}</td>")
        # The verdict on the pooled fit's two forms (phi_c fixed and free); causes on hover.
        bad = quality not in (None, "consistent")
        cells.append(f"<td{' class=off' if bad else ''} title='{html.escape(causes or '')}'>"
                     f"{html.escape(quality or '-')}</td>")
        # Frictionless only: alpha with phi* pinned by isostaticity (docs/statistics.md).
        iso = ensemble_fit(db, _eid)
        cells.append("<td title='phi* = {:.4f}'>{:.2f} [{:.2f}, {:.2f}]</td>".format(
            iso["phi_star"], iso["alpha"], iso["alpha_lo"], iso["alpha_hi"]) if iso else "<td>-</td>")
        cells.append(f"<td{' class=off' if contra else ''}>{contra}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
        count += 1
    out.append("</table>")
    return "\n".join(out), count


def methods_table(db, histories):
    """Histories relaxed both ways (FIRE and damped MD, the same packings): each method's
    answer and cost, then FIRE - MD; empty when the database has no such pair."""
    found = compare_methods(db, histories)
    if not found:
        return ""
    out = ["<table><tr><th>history</th><th>relax</th><th>phi_c</th><th>Z_c</th><th>alpha</th>"
           "<th>beta</th><th>jobs</th><th>steps</th><th>worker time [min]</th>"
           "<th>not converged</th></tr>"]
    for c in found:
        for method, r in c.results.items():
            out.append(f"<tr><td>{html.escape(c.scene)}</td><td>{method}</td>"
                       f"<td>{_fmt(r.phi_c, 4, r.half_width)}</td><td>{_fmt(r.z_c, 2)}</td>"
                       f"<td>{_fmt(r.alpha, 2)}</td><td>{_fmt(r.beta, 2)}</td><td>{r.jobs}</td>"
                       f"<td>{r.steps:,}</td><td>{r.worker_s / 60:.1f}</td>"
                       f"<td{' class=off' if r.not_converged else ''}>{r.not_converged}</td></tr>")
        diffs = "".join("<td>-</td>" if d is None else f"<td>{d:+.{digits}f}</td>"
                        for d, digits in c.differences())
        ratio = c.cost_ratio()
        out.append(f"<tr><td>{html.escape(c.scene)}</td><td>FIRE - MD</td>{diffs}<td></td><td></td>"
                   f"<td>{'-' if ratio is None else f'{ratio:.2f}x'}</td><td></td></tr>")
    out.append("</table>")
    return "\n".join(out)


def verdicts(db, study):
    where = "WHERE study = ?" if study else ""
    rows = db.execute(f"SELECT label, study, version, fit_quality, fit_causes, contradictions "
                      f"FROM v_table {where} ORDER BY study, history_id",
                      (study,) if study else ()).fetchall()
    out = ["<table><tr><th>history</th><th>fits</th><th>why</th><th>contradictions</th></tr>"]
    for label, st, ver, q, causes, contra in rows:
        cls = "" if q in (None, "consistent") else " class='off'"
        out.append(f"<tr><td>{html.escape(label)} [{html.escape(st)} v{ver}]</td>"
                   f"<td{cls}>{html.escape(q or 'no fit')}</td><td>{html.escape(causes or '')}</td>"
                   f"<td>{contra}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def provenance(db, study):
    where = "WHERE s.name = ?" if study else ""
    out = ["<table><tr><th>study</th><th>version</th><th>study file hash</th><th>created</th>"
           "<th>N</th><th>seeds</th><th>jobs</th><th>worker time [s]</th><th>elapsed [s]</th>"
           "<th>particle-steps</th><th>worker builds</th></tr>"]
    for sid, name, ver, h, created in db.execute(
            f"SELECT s.id, s.name, s.version, s.content_hash, s.created_at FROM studies s {where}"
            " ORDER BY s.name, s.version", (study,) if study else ()):
        stats = db.execute(
            """SELECT group_concat(DISTINCT v.n), COUNT(DISTINCT v.seed), COUNT(DISTINCT r.job_id),
                      SUM(r.wall_time), SUM(r.steps * v.n),
                      (julianday(MAX(a.ended_at)) - julianday(MIN(a.started_at))) * 86400
               FROM v_results v JOIN results r ON r.job_id = v.job_id
               JOIN attempts a ON a.id = r.attempt_id
               WHERE v.study = ? AND v.version = ?""", (name, ver)).fetchone()
        builds = db.execute(
            """SELECT group_concat(DISTINCT substr(a.worker_sha, 1, 12)) FROM attempts a
               JOIN results r ON r.attempt_id = a.id JOIN v_job_uses u ON u.job_id = r.job_id
               WHERE u.study = ? AND u.version = ?""", (name, ver)).fetchone()[0]
        ns, seeds, jobs, wall, psteps, elapsed = stats
        out.append(f"<tr><td>{html.escape(name)}</td><td>{ver}</td><td><code>{h[:16]}</code></td>"
                   f"<td>{created}</td><td>{ns or '-'}</td><td>{seeds}</td><td>{jobs}</td>"
                   f"<td>{_fmt(wall, 0)}</td><td>{_fmt(elapsed, 0)}</td>"
                   f"<td>{psteps or 0:.3g}</td><td><code>{html.escape(builds or '-')}</code></td></tr>")
    commits = [r[0] for r in db.execute("SELECT DISTINCT git_commit FROM builds ORDER BY id")]
    out.append("</table>")
    out.append(f"<p>Builds that wrote this database: commits <code>{html.escape(', '.join(commits))}</code>.</p>")
    return "\n".join(out)


def figures(db, histories, fit_mode):
    """Every figure tools/plot draws, as (name, PNG bytes)."""
    from .finite_size import plot_finite_size
    from .methods import plot_methods
    from .section_iv import draw_section_iv
    from .sweeps import plot_friction_sweep, plot_rate_sweep
    with tempfile.TemporaryDirectory() as tmp:
        out = Output(tmp)
        if histories:
            draw_section_iv(out, db, histories, fit_mode)
            plot_rate_sweep(out, [(db, histories)])
            plot_friction_sweep(out, [(db, histories)])
            plot_methods(out, db, histories)
        plot_finite_size(out, db)
        result = []
        for path in out.files:
            if path.endswith(".png"):
                with open(path, "rb") as f:
                    result.append((os.path.splitext(os.path.basename(path))[0], f.read()))
        return result, out.skipped


STYLE = """body{font-family:sans-serif;max-width:1400px;margin:2em auto;color:#222}
table{border-collapse:collapse;margin:1em 0;font-size:13px}td,th{border:1px solid #bbb;padding:3px 6px;text-align:right}
td:first-child{text-align:left}.off{background:#fde0dc}figure{margin:1.5em 0}img{max-width:100%}
small{color:#666}code{font-size:12px}"""

# The reader sees at the foot whether every figure decoded; the browser test reads the same.
SELF_CHECK = """<script>
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var bad = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  var p = document.getElementById('selfcheck');
  p.textContent = imgs.length + ' figures, ' + (imgs.length - bad.length) + ' decoded';
  p.setAttribute('data-figures', imgs.length);
  p.setAttribute('data-decoded', imgs.length - bad.length);
});
</script>"""


def write_report(db_path, out_path, study=None, fit_mode="free"):
    from .data import connect, load_histories
    db = connect(db_path)
    try:
        db.execute("SELECT fit_quality FROM v_ensembles LIMIT 1").fetchall()
    except sqlite3.OperationalError:
        raise SystemExit(f"{db_path}: the database predates schema 009 (pooled fit verdicts); "
                         "`jamlab run` its study again first")
    histories = load_histories(db)
    if study:
        histories = [h for h in histories if h.study == study]
    t1, rows = table_one(db, study)
    figs, skipped = figures(db, histories, fit_mode)
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>jamlab report: "
             f"{html.escape(os.path.basename(db_path))}</title><style>{STYLE}</style></head><body>",
             f"<h1>jamlab report</h1><p>{html.escape(db_path)}, written "
             f"{datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}. "
             "Beside Zhang &amp; Makse, PRE 72, 011301 (2005), Table I and Sec. IV.</p>",
             "<h2>Table I</h2><p>phi_c: mean over seeds, 68 % interval (Student t); Z_c, alpha, "
             "beta: pooled fit over seeds with its 68 % bootstrap interval. dev = measured - paper; "
             "a &#x2717; marks a deviation beyond twice the combined uncertainty of the seeds and "
             "the paper's printed digits. window: the jamming window, &lt; where it is below the "
             "resolution of the probes (docs/statistics.md).</p>", t1,
             "<h2>Fits and contradictions, per history</h2>", verdicts(db, study)]
    methods = methods_table(db, histories)
    if methods:
        parts += ["<h2>FIRE against damped MD</h2><p>Histories that differ only in the "
                  "relaxation method relax the same compressed packings: phi_c from the bisection "
                  "(&plusmn; half its bracket), Z_c, alpha and beta from the free fit, and what each "
                  "cost; the last row of each pair is FIRE - damped MD, and FIRE's worker time as a "
                  "share of MD's.</p>", methods]
    parts.append("<h2>Figures</h2>")
    for name, png in figs:
        caption = CAPTIONS.get(name, name.replace("_", " "))
        data = base64.b64encode(png).decode("ascii")
        parts.append(f"<figure id='{html.escape(name)}'><img alt='{html.escape(caption)}' "
                     f"src='data:image/png;base64,{data}'><figcaption>{html.escape(caption)}"
                     "</figcaption></figure>")
    if skipped:
        parts.append("<p><small>Not drawn: " + "; ".join(
            html.escape(f"{n} ({why})") for n, why in skipped) + "</small></p>")
    parts += ["<h2>Provenance</h2>", provenance(db, study),
              "<p id='selfcheck'>(figure check runs when the page loads)</p>", SELF_CHECK,
              "</body></html>"]
    with open(out_path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts))
    return rows, len(figs)
