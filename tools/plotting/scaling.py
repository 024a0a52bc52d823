"""Pressure and Z against phi with the power-law fits (paper Fig. 3)."""
import numpy as np

from .common import history_colour, plt


def _series(history, mode):
    fit = history.fits.get(mode)
    jammed = history.jammed()
    phi = np.array([p.phi for p in jammed])
    pres = np.array([p.pressure for p in jammed])
    z = np.array([p.z if p.z is not None else np.nan for p in jammed])
    return fit, phi, pres, z


def plot_scaling(out, histories, mode):
    usable = [h for h in histories if h.jammed()]
    if not usable:
        out.skip("pressure_phi / z_phi", "no jammed packings")
        return
    for quantity in ("pressure", "z"):
        fig, (lin, log) = plt.subplots(1, 2, figsize=(10, 4))
        anyfit = False
        for i, h in enumerate(usable):
            c = history_colour(i)
            fit, phi, pres, z = _series(h, mode)
            y = pres if quantity == "pressure" else z
            lin.plot(phi, y, "o", color=c, label=h.label)
            if fit is None:
                continue
            anyfit = True
            phi_c = fit["phi_c"]
            d = phi - phi_c
            d = d[d > 0]
            x = np.geomspace(d.min(), d.max(), 100) if len(d) else None
            if quantity == "pressure":
                law = lambda d: fit["a"] * d ** fit["alpha"]  # noqa: E731
                text = f"alpha = {fit['alpha']:.2f}"
                ylog = pres
            else:
                law = lambda d: fit["b"] * d ** fit["beta"]  # noqa: E731
                text = f"beta = {fit['beta']:.2f}, Z_c = {fit['z_c']:.2f}"
                ylog = z - fit["z_c"]
            if x is not None:
                lin.plot(phi_c + x, law(x) + (0 if quantity == "pressure" else fit["z_c"]),
                         "-", color=c, lw=1)
                keep = (phi > phi_c) & (ylog > 0)
                log.loglog(phi[keep] - phi_c, ylog[keep], "o", color=c,
                           label=f"{h.label}: {text}")
                log.loglog(x, law(x), "-", color=c, lw=1)
            lin.axvline(phi_c, color=c, ls=":", lw=0.8)
        name = "Pressure [Pa]" if quantity == "pressure" else "Z"
        lin.set_xlabel("phi")
        lin.set_ylabel(name)
        lin.legend(fontsize=7)
        lin.set_title(f"{name} against phi (dotted: phi_c of the {mode} fit)", fontsize=9)
        log.set_xlabel(f"phi - phi_c ({mode} fit)")
        log.set_ylabel(name if quantity == "pressure" else "Z - Z_c")
        if anyfit:
            log.legend(fontsize=7)
        log.set_title("log-log, lines: power-law fit", fontsize=9)
        out.save(fig, f"{quantity}_phi")
