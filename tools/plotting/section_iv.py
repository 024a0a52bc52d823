"""The figures of the paper's Sec. IV for a set of histories, as tools/plot and the HTML report
both draw them."""
from . import paper
from .forces import plot_forces, plot_forces_pooled, plot_participation
from .scaling import plot_pressure_natural, plot_scaling
from .seed_scaling import first_seeds, plot_seed_scaling
from .seeds import describe as describe_histories
from .structure import plot_contact_numbers, plot_plasticity, plot_rdf
from .timeseries import plot_pressure_time


def draw_section_iv(out, db, histories, fit_mode):
    """Scaling, Gamma and the pooled force distributions with every seed (one colour per row),
    scaling pooled over the seeds, and the figures of single packings for each row's first
    seed: a panel or a curve per seed would repeat each row two or three times over."""
    plot_scaling(out, histories, fit_mode,
                 paper.rows_for_histories(describe_histories(db, histories)))
    plot_seed_scaling(out, db, histories)
    plot_pressure_natural(out, db, histories, fit_mode)
    one_each = first_seeds(db, histories)
    plot_pressure_time(out, one_each)
    plot_forces(out, db, one_each)
    plot_forces_pooled(out, histories)
    plot_participation(out, histories)
    plot_plasticity(out, db, one_each)
    plot_rdf(out, db, one_each)
    plot_contact_numbers(out, db, one_each)
