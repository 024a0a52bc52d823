"""Zhang & Makse 2005: Table I and the scenes behind it (Sec. III.A), for drawing the paper's
values beside jamlab's. The C++ twin is orchestrator/cli/paper_table.hpp."""
import math

# (system, friction, rate as printed [the paper's "m/s"], phi_c, Z_c, alpha, beta). The
# emulsion row was measured at two rates with the same values.
TABLE1 = [
    ("droplets", 0.0, 1.5e-2, 0.645, 6.01, 1.25, 0.51),
    ("droplets", 0.0, 1.5e-3, 0.645, 6.01, 1.25, 0.51),
    ("glass_mu0.3", 0.3, 2e4, 0.604, 4.52, 1.52, 0.46),
    ("glass_mu0.3", 0.3, 2e3, 0.590, 4.53, 1.46, 0.45),
    ("glass_mu0.3", 0.3, 2e2, 0.581, 4.53, 1.48, 0.46),
    ("glass_mu0.3", 0.3, 2e1, 0.576, 4.54, 1.52, 0.47),
    ("glass_mu_inf", math.inf, 2e2, 0.571, 3.98, 1.66, 0.45),
]
PAPER_N = 10000
# Digits Table I prints: a value is read as +- half its last digit.
RESOLUTION = {"phi_c": 0.0005, "z_c": 0.005, "alpha": 0.005, "beta": 0.005}
# Mean radius [m] and jamlab's reference time t_ref [s] of the presets (engine
# scene_physics: 2R sqrt(rho / G) for glass; the nonlinear droplet contact period).
RADIUS = {"glass": 1e-4, "droplets": 1e-6}
T_REF = {"glass": 5.2523e-8, "droplets": 7.192e-7}


def material_of(system):
    return "droplets" if system == "droplets" else "glass"


def box_edge(n, radius, phi):
    """Edge [m] of the cubic box holding n spheres of radius at volume fraction phi."""
    return (n * 4.0 / 3.0 * math.pi * radius ** 3 / phi) ** (1.0 / 3.0)


def dimensionless(system, rate, reading, t_ref=None, n=PAPER_N, phi=None):
    """gamma t_ref / (2R) of a Table I rate under one reading of its unit: 'm/s' (box-edge
    speed) or '1/s' (strain rate, taken at the box edge of n particles at phi)."""
    mat = material_of(system)
    r, t = RADIUS[mat], t_ref or T_REF[mat]
    speed = rate if reading == "m/s" else rate * box_edge(n, r, phi)
    return speed * t / (2 * r)


def row_dimensionless(row, reading, t_ref=None, n=PAPER_N):
    system, _, rate, phi_c = row[0], row[1], row[2], row[3]
    return dimensionless(system, rate, reading, t_ref, n, phi_c)


def row_for(system, rate):
    """The Table I row of `system` whose rate [m/s, box-edge speed] is nearest `rate` on a log
    scale; None for a system the table does not hold."""
    rows = [r for r in TABLE1 if r[0] == system]
    if not rows or rate is None or rate <= 0:
        return rows[0] if rows else None
    return min(rows, key=lambda r: abs(math.log(rate / r[2])))


def rows_for_histories(infos):
    """history id -> its Table I row, for histories whose rate is a box-edge speed in m/s (the
    table's unit); histories run in another unit are left out rather than matched wrongly."""
    out = {}
    for info in infos:
        protocol = info.spec.get("protocol", {})
        if protocol.get("rate_unit", "m/s") != "m/s":
            continue
        row = row_for(info.system, protocol.get("rate"))
        if row is not None:
            out[info.history.id] = row
    return out


def half_width(lo, hi):
    """Half the width of an interval, the +- a deviation is weighed with; None if open."""
    return (hi - lo) / 2 if lo is not None and hi is not None else None


def outside(measured, err, ref, name):
    """Whether `measured` (+- err, from the seeds or the fit) lies more than two combined
    uncertainties from the paper's `ref`, the paper's printed resolution being the other."""
    if measured is None or ref is None:
        return False
    return abs(measured - ref) > 2 * math.hypot(err or 0.0, RESOLUTION[name])
