#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "cli/paper_table.hpp"

namespace jamlab::orch {
namespace {

std::string cell(const std::optional<double>& v, const std::optional<double>& se, int prec) {
  if (!v) return "-";
  if (se && *se > 0) return fmt::format("{:.{}f}±{:.2g}", *v, prec, *se);
  return fmt::format("{:.{}f}", *v, prec);
}

std::string paper(double v, int prec) {
  return fmt::format("({:.{}f})", v, prec);
}

}  // namespace

int report_command(const std::filesystem::path& file) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  Statement q(
      *db,
      "SELECT v.study, v.label, v.system, v.rate, v.phi_c, v.phi_c_width, v.z_c, v.z_c_se,"
      " v.alpha, v.alpha_se, v.beta, v.beta_se, p.force_law, p.friction, v.phi_c_fit,"
      " v.phi_c_fit_se, v.n_points, v.rate_unit, v.version,"
      " (SELECT COUNT(DISTINCT a.worker_sha) FROM job_uses u JOIN results r"
      "  ON r.job_id=u.job_id JOIN attempts a ON a.id=r.attempt_id"
      "  WHERE u.history_id=v.history_id), v.contradictions FROM v_table v JOIN v_phi_c p ON "
      "p.history_id=v.history_id"
      " ORDER BY v.study, v.history_id");
  std::cout
      << "Measured (paper's Table I in parentheses). phi_c: bisection (final bracket width);\n"
         "phi_c fit, Z_c, alpha, beta: joint power-law fit with phi_c free.\n\n";
  std::cout << fmt::format("{:<22} {:>20} {:>22} {:>24} {:>20} {:>20} {:>20}\n", "System", "rate",
                           "phi_c", "phi_c fit", "Z_c", "alpha", "beta");
  while (q.step()) {
    std::string law = q.opt_text(12).value_or("");
    bool emulsion = law.rfind("emulsion", 0) == 0;
    double mu = 0;
    if (!q.is_null(13)) {
      std::string f = q.text(13);
      mu = (f == "infinity" || f == "inf") ? kInf : std::atof(f.c_str());
    }
    double rate = q.opt_real(3).value_or(NAN);
    const std::string unit = q.opt_text(17).value_or("m/s");
    // Table I prints its rates as plain numbers (read as m/s or 1/s, docs/rate-unit.md); a
    // dimensionless rate has no row to compare with.
    const PaperRow* pr = unit == "dimensionless" ? nullptr : paper_row(emulsion, mu, rate);
    std::string sys =
        emulsion ? "Emulsion, mu=0"
                 : (std::isinf(mu) ? "Granular, mu=inf" : fmt::format("Granular, mu={}", mu));
    auto phi_c = q.opt_real(4);
    std::string pc = phi_c ? fmt::format("{:.4f}(w{:.0e})", *phi_c, q.real(5)) : "-";
    std::cout << fmt::format(
        "{:<22} {:>20} {:>14} {:>7} {:>16} {:>7} {:>12} {:>7} {:>12} {:>7} {:>12} {:>7}\n", sys,
        fmt::format("{:.3g} {}", rate, unit), pc, pr ? paper(pr->phi_c, 3) : "",
        cell(q.opt_real(14), q.opt_real(15), 4), pr ? paper(pr->phi_c, 3) : "",
        cell(q.opt_real(6), q.opt_real(7), 2), pr ? paper(pr->z_c, 2) : "",
        cell(q.opt_real(8), q.opt_real(9), 2), pr ? paper(pr->alpha, 2) : "",
        cell(q.opt_real(10), q.opt_real(11), 2), pr ? paper(pr->beta, 2) : "");
    std::cout << fmt::format(
        "    {} [{} v{}]{}{}\n", q.text(1), q.text(0), q.int64(18),
        q.int64(20) > 0 ? fmt::format("  CONTRADICTIONS: {}", q.int64(20)) : "",
        q.int64(19) > 1 ? fmt::format("  MIXED BUILDS: {} worker binaries", q.int64(19)) : "");
  }
  return kExitOk;
}

}  // namespace jamlab::orch
