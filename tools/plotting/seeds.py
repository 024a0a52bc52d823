"""Histories that differ only in scene.seed, pooled into one point with its seed spread."""
import json
import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class HistoryInfo:
    history: object      # data.History
    spec: dict           # the history's job (histories.spec): seed filled in
    system: str          # droplets | glass_mu0.3 | glass_mu_inf | glass_mu<mu>
    friction: float      # mu (0 for droplets, inf for infinity)
    seed: int
    n: int
    rate_dimensionless: float | None  # gamma t_ref / (2R) at the packing nearest phi_c
    t_ref: float | None
    db: object = None    # the database the history was read from


@dataclass
class Pooled:
    """One quantity over seeds: mean, sample standard deviation, standard error."""
    values: list = field(default_factory=list)

    @property
    def n(self):
        return len(self.values)

    @property
    def mean(self):
        return float(np.mean(self.values)) if self.values else math.nan

    @property
    def sd(self):
        return float(np.std(self.values, ddof=1)) if self.n > 1 else math.nan

    @property
    def se(self):
        return self.sd / math.sqrt(self.n) if self.n > 1 else math.nan


def friction_of(scene):
    if scene.get("force_law", "").startswith("emulsion") or scene.get("material") == "silicone_droplets":
        return 0.0
    mu = scene.get("friction", 0.0)
    return math.inf if mu == "infinity" else float(mu)


def system_of(scene):
    if scene.get("force_law", "").startswith("emulsion") or scene.get("material") == "silicone_droplets":
        return "droplets"
    mu = friction_of(scene)
    return "glass_mu_inf" if math.isinf(mu) else f"glass_mu{mu:g}"


def describe(db, histories):
    """HistoryInfo for each history, reading its spec and the rate its jobs recorded."""
    infos = []
    for h in histories:
        row = db.execute("SELECT spec FROM histories WHERE id = ?", (h.id,)).fetchone()
        spec = json.loads(row[0]) if row else {}
        scene = spec.get("scene", {})
        near = min(h.jammed(), key=lambda p: p.phi) if h.jammed() else (
            h.packings[-1] if h.packings else None)
        rate, t_ref = None, None
        if near is not None:
            raw = db.execute("SELECT raw FROM results WHERE job_id = ?", (near.job_id,)).fetchone()
            try:
                r = json.loads(raw[0])
                rate, t_ref = r.get("rate_dimensionless"), r.get("t_ref")
            except (TypeError, ValueError):
                pass
        infos.append(HistoryInfo(h, spec, system_of(scene), friction_of(scene),
                                 int(scene.get("seed", 0)), int(scene.get("n", 0)), rate, t_ref,
                                 db))
    return infos


def z_c_of(history):
    """Z_c of the free fit, else of the fixed one; None without a fit."""
    for mode in ("free", "fixed"):
        fit = history.fits.get(mode)
        if fit and fit.get("z_c") is not None:
            return fit["z_c"]
    return None


def pool(infos, key):
    """Group HistoryInfos that share key(info) (everything but the seed); returns
    {key: {"phi_c": Pooled, "z_c": Pooled, "infos": [...]}}."""
    groups = {}
    for info in infos:
        g = groups.setdefault(key(info), {"phi_c": Pooled(), "z_c": Pooled(), "infos": []})
        g["infos"].append(info)
        if info.history.phi_c is not None:
            g["phi_c"].values.append(info.history.phi_c)
        z = z_c_of(info.history)
        if z is not None:
            g["z_c"].values.append(z)
    return groups
