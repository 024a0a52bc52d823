"""Pressure and Z against phi with the power-law fits (paper Fig. 3)."""
import numpy as np

from .common import history_colour, plt, row_legend as _legend, rows_of as _rows


def _series(history, mode):
    fit = history.fits.get(mode)
    jammed = history.jammed()
    phi = np.array([p.phi for p in jammed])
    pres = np.array([p.pressure for p in jammed])
    z = np.array([p.z if p.z is not None else np.nan for p in jammed])
    return fit, phi, pres, z


def _paper_slope(log, x, law, slope, colour, name):
    """The paper's exponent as a dashed line through the middle of the fit: Table I gives the
    slope, not the prefactor, so the slope is what can be compared by eye."""
    mid = float(np.exp(np.mean(np.log(x))))
    log.loglog(x, law(mid) * (x / mid) ** slope, "--", color=colour, lw=0.9, alpha=0.7,
               label=f"paper (Table I): {name} = {slope:.2f}")


def plot_scaling(out, histories, mode, paper_rows=None):
    """paper_rows: history id -> its Table I row (paper.rows_for_histories); each such history
    gets the paper's exponent, phi_c and Z_c drawn dashed beside its own."""
    paper_rows = paper_rows or {}
    usable = [h for h in histories if h.jammed()]
    if not usable:
        out.skip("pressure_phi / z_phi", "no jammed packings")
        return
    rows = _rows(usable)
    for quantity in ("pressure", "z"):
        fig, (lin, log) = plt.subplots(1, 2, figsize=(10, 4))
        anyfit = False
        seen_lin, seen_log, seen_paper = set(), set(), set()
        # Each row's exponents, one per seed, in one legend entry.
        key = "alpha" if quantity == "pressure" else "beta"
        exponents, z_cs = {}, {}
        for h in usable:
            fit = h.fits.get(mode)
            if fit is not None:
                exponents.setdefault(h.label, []).append(f"{fit[key]:.2f}")
                z_cs.setdefault(h.label, []).append(f"{fit['z_c']:.2f}")
        for h in usable:
            c = history_colour(rows[h.label][0])
            fit, phi, pres, z = _series(h, mode)
            y = pres if quantity == "pressure" else z
            lin.plot(phi, y, "o", color=c, label=_legend(h, rows, seen_lin))
            if fit is None:
                continue
            anyfit = True
            phi_c = fit["phi_c"]
            d = phi - phi_c
            d = d[d > 0]
            x = np.geomspace(d.min(), d.max(), 100) if len(d) else None
            if quantity == "pressure":
                law = lambda d: fit["a"] * d ** fit["alpha"]  # noqa: E731
                ylog = pres
            else:
                law = lambda d: fit["b"] * d ** fit["beta"]  # noqa: E731
                ylog = z - fit["z_c"]
            text = f"{key} = {', '.join(exponents[h.label])}" + (
                "" if quantity == "pressure" else f", Z_c = {', '.join(z_cs[h.label])}")
            if x is not None:
                lin.plot(phi_c + x, law(x) + (0 if quantity == "pressure" else fit["z_c"]),
                         "-", color=c, lw=1)
                keep = (phi > phi_c) & (ylog > 0)
                label = _legend(h, rows, seen_log)
                log.loglog(phi[keep] - phi_c, ylog[keep], "o", color=c,
                           label=label if label == "_nolegend_" else f"{label}: {text}")
                log.loglog(x, law(x), "-", color=c, lw=1)
            lin.axvline(phi_c, color=c, ls=":", lw=0.8)
            row = paper_rows.get(h.id)
            if row is not None and x is not None and h.label not in seen_paper:
                seen_paper.add(h.label)
                _, _, _, paper_phi_c, paper_z_c, paper_alpha, paper_beta = row
                if quantity == "pressure":
                    _paper_slope(log, x, law, paper_alpha, c, "alpha")
                    lin.axvline(paper_phi_c, color=c, ls="--", lw=0.8, alpha=0.7)
                else:
                    _paper_slope(log, x, law, paper_beta, c, "beta")
                    lin.axhline(paper_z_c, color=c, ls="--", lw=0.8, alpha=0.7)
        name = "Pressure [Pa]" if quantity == "pressure" else "Z"
        lin.set_xlabel("phi")
        lin.set_ylabel(name)
        lin.legend(fontsize=7)
        paper_line = "phi_c" if quantity == "pressure" else "Z_c"
        lin.set_title(f"{name} against phi (dotted: phi_c of the {mode} fit; dashed: the "
                      f"paper's {paper_line})" if paper_rows else
                      f"{name} against phi (dotted: phi_c of the {mode} fit)", fontsize=9)
        log.set_xlabel(f"phi - phi_c ({mode} fit)")
        log.set_ylabel(name if quantity == "pressure" else "Z - Z_c")
        if anyfit:
            log.legend(fontsize=7)
        log.set_title("log-log, lines: power-law fit" +
                      ("; dashed: the paper's exponent" if paper_rows else ""), fontsize=9)
        out.save(fig, f"{quantity}_phi")


def pressure_scale(db, history):
    """The pressure unit natural to a history's contacts [Pa]: G for grains (Hertz-Mindlin),
    sigma / R for droplets, read from what its jobs ran with; (value, label) or None."""
    row = db.execute(
        "SELECT json_extract(r.raw, '$.job.scene.force_law'), json_extract(r.raw, '$.job.scene.shear_modulus'),"
        " json_extract(r.raw, '$.job.scene.surface_tension'), json_extract(r.raw, '$.job.scene.radius')"
        " FROM job_uses u JOIN results r ON r.job_id = u.job_id WHERE u.history_id = ? LIMIT 1",
        (history.id,)).fetchone()
    if not row or row[0] is None:
        return None
    law, g, sigma, radius = row
    if str(law).startswith("emulsion") and sigma and radius:
        return sigma / radius, "P R / sigma"
    if g:
        return g, "P / G"
    return None


def plot_pressure_natural(out, db, histories, mode):
    """Pressure in the units of each contact law against phi - phi_c, every history on one
    dimensionless plot with its fit (paper Fig. 3a in reduced units)."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    drawn = 0
    labels = set()
    usable = [h for h in histories if h.jammed()]
    rows, seen = _rows(usable), set()
    for h in usable:
        scale = pressure_scale(db, h)
        fit, phi, pres, _ = _series(h, mode)
        if scale is None or fit is None:
            continue
        c = history_colour(rows[h.label][0])
        d = phi - fit["phi_c"]
        keep = d > 0
        label = _legend(h, rows, seen)
        ax.loglog(d[keep], pres[keep] / scale[0], "o", color=c,
                  label=label if label == "_nolegend_" else f"{label} ({scale[1]})")
        x = np.geomspace(d[keep].min(), d[keep].max(), 50) if keep.any() else None
        if x is not None:
            ax.loglog(x, fit["a"] * x ** fit["alpha"] / scale[0], "-", color=c, lw=1)
        labels.add(scale[1])
        drawn += 1
    if not drawn:
        plt.close(fig)
        out.skip("pressure_natural", "no history with a fit and known material constants")
        return
    ax.set_xlabel(f"phi - phi_c ({mode} fit)")
    ax.set_ylabel(" or ".join(sorted(labels)))
    ax.set_title("Pressure in natural units: P / G (grains), P R / sigma (droplets)", fontsize=9)
    ax.legend(fontsize=7)
    out.save(fig, "pressure_natural")
