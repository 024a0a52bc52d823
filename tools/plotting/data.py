"""Read a jamlab SQLite database: histories, their packings, fits and distributions."""
import json
import os
import sqlite3
from dataclasses import dataclass, field


@dataclass
class Packing:
    job_id: int
    phi: float
    pressure: float
    z: float
    classification: str
    status: str
    role: str
    work_dir: str | None
    measurements: dict = field(default_factory=dict)


@dataclass
class History:
    id: int
    study: str
    version: int
    label: str          # short legend label, e.g. "Granular, mu=0.3, 20 m/s"
    params: dict
    spec: dict           # the history's job spec without phi (histories.spec)
    material: str        # scene.material (or force_law) of the history's jobs
    phi_c: float | None  # bisection's phi_c
    packings: list       # every done job of the history (probes and scaling), by phi
    fits: dict           # mode -> fit row (dict), only status 'ok'
    probes: list         # (phi, jammed, job_id) of the bisection

    def jammed(self):
        return [p for p in self.packings if p.classification == "jammed"]

    def packing(self, job_id):
        return next((p for p in self.packings if p.job_id == job_id), None)


def connect(path):
    if not os.path.exists(path):
        raise SystemExit(f"no such database: {path}")
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    try:
        db.execute("SELECT 1 FROM v_table LIMIT 1").fetchall()
    except sqlite3.DatabaseError as e:
        raise SystemExit(f"{path}: not a jamlab study database ({e})")
    return db


def load_parts(paths, study=None):
    """[(db, histories)] for a study run into several databases, each opened read only;
    histories only of `study` when given."""
    parts = []
    for path in paths:
        db = connect(path)
        histories = load_histories(db)
        if study:
            histories = [h for h in histories if h.study == study]
        parts.append((db, histories))
    return parts


def _label(row):
    system = row["system"] or row["label"]
    rate = row["rate"]
    unit = row["rate_unit"] if "rate_unit" in row.keys() and row["rate_unit"] else "m/s"
    return f"{system}, {rate:g} {unit}" if rate is not None else system


def load_histories(db):
    """Every bisection history with its packings, fits and probes."""
    rows = db.execute(
        "SELECT t.*, h.params, h.spec FROM v_table t JOIN histories h ON h.id = t.history_id "
        "ORDER BY t.study, t.version, t.history_id").fetchall()
    histories = []
    versions = {}
    for row in rows:
        versions.setdefault(row["study"], set()).add(row["version"])
    for row in rows:
        hid = row["history_id"]
        label = _label(row)
        if len(versions[row["study"]]) > 1:  # two versions of a study must not share a legend
            label += f" (v{row['version']})"
        histories.append(History(
            id=hid, study=row["study"], version=row["version"], label=label,
            params=json.loads(row["params"]), spec=json.loads(row["spec"]),
            material=_material(row["spec"]), phi_c=row["phi_c"],
            packings=_packings(db, hid), fits=_fits(db, hid), probes=_probes(db, hid)))
    return histories


def _material(spec):
    scene = json.loads(spec).get("scene", {})
    return str(scene.get("material") or scene.get("force_law") or "")


def _packings(db, history_id):
    rows = db.execute(
        "SELECT DISTINCT r.job_id, r.phi, r.pressure, r.z, r.classification, r.status, u.role, "
        "  (SELECT a.work_dir FROM attempts a WHERE a.id = r.attempt_id) AS work_dir "
        "FROM job_uses u JOIN results r ON r.job_id = u.job_id "
        "WHERE u.history_id = ? AND r.phi IS NOT NULL ORDER BY r.phi", (history_id,)).fetchall()
    packings = []
    for r in rows:
        m = {k: v for k, v in db.execute(
            "SELECT name, value FROM measurements WHERE job_id = ?", (r["job_id"],))}
        m.update(_raw_scalars(db, r["job_id"]))
        packings.append(Packing(r["job_id"], r["phi"], r["pressure"], r["z"],
                                r["classification"], r["status"], r["role"], r["work_dir"], m))
    return packings


def _raw_scalars(db, job_id):
    """Scalars of result.json's measurements, dotted, including those inside histogram
    objects (contact_numbers.fit.mean, rdf.mean_diameter) that the measurements table omits."""
    row = db.execute("SELECT raw FROM results WHERE job_id = ?", (job_id,)).fetchone()
    try:
        root = json.loads(row[0]).get("measurements") or {}
    except (TypeError, ValueError, AttributeError):
        return {}
    flat = {}

    def walk(obj, prefix):
        for k, v in obj.items():
            name = f"{prefix}{k}"
            if isinstance(v, dict):
                walk(v, name + ".")
            elif isinstance(v, (int, float)) and not isinstance(v, bool):
                flat[name] = float(v)
    walk(root, "")
    return flat


def _fits(db, history_id):
    fits = {}
    for r in db.execute("SELECT * FROM fits WHERE history_id = ? AND status = 'ok'", (history_id,)):
        fits[r["mode"]] = dict(r)
    return fits


def _probes(db, history_id):
    return [tuple(r) for r in db.execute(
        "SELECT p.phi, p.jammed, p.job_id FROM bisection_probes p "
        "JOIN bisections b ON b.id = p.bisection_id WHERE b.history_id = ? AND p.jammed IS NOT NULL "
        "ORDER BY p.phi", (history_id,))]


def distribution(db, job_id, kind):
    """(edges, values, counts) of one stored histogram, or None."""
    r = db.execute('SELECT edges, "values", counts FROM distributions WHERE job_id = ? AND kind = ?',
                   (job_id, kind)).fetchone()
    if r is None:
        return None
    counts = json.loads(r["counts"]) if r["counts"] else None
    return json.loads(r["edges"]), json.loads(r["values"]), counts


def bracket_packings(history):
    """The highest unjammed and the lowest jammed probe of the bisection: (below, above)."""
    unjammed = [p for p in history.probes if p[1] == 0]
    jammed = [p for p in history.probes if p[1] == 1]
    below = history.packing(max(unjammed)[2]) if unjammed else None
    above = history.packing(min(jammed)[2]) if jammed else None
    return below, above


def near_phi_c(history):
    """The jammed packing closest to phi_c (the lowest jammed phi)."""
    jammed = history.jammed()
    return jammed[0] if jammed else None


def read_thermo(work_dir):
    """thermo.csv of an attempt as a dict of columns, or None when it is missing."""
    if not work_dir:
        return None
    path = os.path.join(work_dir, "thermo.csv")
    if not os.path.exists(path):
        return None
    import csv
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None
    return {k: [float(r[k]) for r in rows] for k in rows[0]}
