#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "cli/paper_table.hpp"

extern char** environ;

namespace jamlab::orch {
namespace {

std::string cell(const std::optional<double>& v, const std::optional<double>& se, int prec) {
  if (!v) return "-";
  if (se && *se > 0) return fmt::format("{:.{}f}±{:.2g}", *v, prec, *se);
  return fmt::format("{:.{}f}", *v, prec);
}

// A value with its 68 % bootstrap interval: 4.31[4.25,4.40].
std::string ranged(const std::optional<double>& v, const std::optional<double>& lo,
                   const std::optional<double>& hi, int prec) {
  if (!v) return "-";
  if (!lo || !hi) return fmt::format("{:.{}f}", *v, prec);
  return fmt::format("{:.{}f}[{:.{}f},{:.{}f}]", *v, prec, *lo, prec, *hi, prec);
}

std::string paper(double v, int prec) {
  return fmt::format("({:.{}f})", v, prec);
}

struct SystemRow {
  std::string name;
  const PaperRow* paper = nullptr;
  std::string rate;
};

// The system's name and Table I row from its force law, friction and rate.
SystemRow system_of(const Statement& q, int law_col, int friction_col, int rate_col, int unit_col) {
  std::string law = q.opt_text(law_col).value_or("");
  bool emulsion = law.rfind("emulsion", 0) == 0;
  double mu = 0;
  if (!q.is_null(friction_col)) {
    std::string f = q.text(friction_col);
    mu = (f == "infinity" || f == "inf") ? kInf : std::atof(f.c_str());
  }
  double rate = q.opt_real(rate_col).value_or(NAN);
  const std::string unit = q.opt_text(unit_col).value_or("m/s");
  SystemRow r;
  r.name = emulsion ? "Emulsion, mu=0"
                    : (std::isinf(mu) ? "Granular, mu=inf" : fmt::format("Granular, mu={}", mu));
  // Table I prints its rates as plain numbers (read as m/s or 1/s, docs/rate-unit.md); a
  // dimensionless rate has no row to compare with.
  r.paper = unit == "dimensionless" ? nullptr : paper_row(emulsion, mu, rate);
  r.rate = fmt::format("{:.3g} {}", rate, unit);
  return r;
}

// One row per ensemble: phi_c over the seeds, the jamming window, the pooled fit.
void print_ensembles(Db& db) {
  Statement q(db,
              "SELECT e.study, e.version, e.label, e.force_law, e.friction, e.rate, e.rate_unit,"
              " e.n, e.n_seeds, e.phi_c_mean, e.phi_c_ci68, e.phi_c_sd, e.phi_half,"
              " e.phi_half_ci68, e.window_width, e.window_unresolved, e.z_c, e.z_c_lo, e.z_c_hi,"
              " e.alpha, e.alpha_lo, e.alpha_hi, e.beta, e.beta_lo, e.beta_hi, e.contradictions,"
              " e.seeds FROM v_ensembles e ORDER BY e.study, e.version, (SELECT MIN(m.history_id)"
              " FROM ensemble_members m WHERE m.ensemble_id = e.ensemble_id)");
  bool header = false;
  while (q.step()) {
    if (!header) {
      std::cout << "Over seeds (68 % intervals: phi_c mean ± t·se over seeds; phi_1/2 where "
                   "P(jammed) = 1/2, window from\nP = 0.16 to 0.84; Z_c, alpha, beta pooled, "
                   "bootstrap over seeds and packings; paper in parentheses):\n\n";
      std::cout << fmt::format(
          "{:<18} {:>12} {:>6} {:>5} {:>22} {:>8} {:>20} {:>10} {:>22} {:>22} "
          "{:>22}\n",
          "System", "rate", "N", "seeds", "phi_c (sd)", "", "phi_1/2", "window", "Z_c", "alpha",
          "beta");
      header = true;
    }
    SystemRow s = system_of(q, 3, 4, 5, 6);
    std::string pc = q.is_null(9)
                         ? "-"
                         : fmt::format("{:.4f}±{:.1g} ({:.1g})", q.real(9),
                                       q.opt_real(10).value_or(0), q.opt_real(11).value_or(0));
    std::string window =
        q.is_null(14) ? "-" : fmt::format("{}{:.2g}", q.int64(15) ? "<" : "", q.real(14));
    std::cout << fmt::format(
        "{:<18} {:>12} {:>6} {:>5} {:>22} {:>8} {:>20} {:>10} {:>22} {:>22} {:>22}\n", s.name,
        s.rate, q.opt_int64(7).value_or(0), q.int64(8), pc, s.paper ? paper(s.paper->phi_c, 3) : "",
        cell(q.opt_real(12), q.opt_real(13), 4), window,
        ranged(q.opt_real(16), q.opt_real(17), q.opt_real(18), 2),
        ranged(q.opt_real(19), q.opt_real(20), q.opt_real(21), 2),
        ranged(q.opt_real(22), q.opt_real(23), q.opt_real(24), 2));
    std::string per_seed;
    for (const auto& m : nlohmann::json::parse(q.text(26)))
      per_seed += fmt::format(
          "{}{}: {}", per_seed.empty() ? "" : ", ", m["seed"].dump(),
          m["phi_c"].is_number() ? fmt::format("{:.4f}", m["phi_c"].get<double>()) : "-");
    std::cout << fmt::format(
        "    {} [{} v{}] phi_c per seed {}{}\n", q.text(2), q.text(0), q.int64(1), per_seed,
        q.int64(25) > 0 ? fmt::format("  CONTRADICTIONS: {}", q.int64(25)) : "");
  }
  if (header) std::cout << "\n";
}

// One row per history: the bisection, then the free and the fixed-phi_c fits side by side.
void print_histories(Db& db) {
  Statement q(
      db,
      "SELECT v.study, v.label, v.rate, v.phi_c, v.phi_c_width, p.force_law, p.friction,"
      " v.rate_unit, v.version, v.phi_c_fit, v.phi_c_fit_se, v.z_c, v.z_c_se, v.alpha,"
      " v.alpha_se, v.beta, v.beta_se, v.z_c_fixed, v.z_c_fixed_se, v.alpha_fixed,"
      " v.alpha_fixed_se, v.beta_fixed, v.beta_fixed_se, v.fit_quality, v.fit_causes,"
      " (SELECT COUNT(DISTINCT a.worker_sha) FROM job_uses u JOIN results r"
      "  ON r.job_id=u.job_id JOIN attempts a ON a.id=r.attempt_id"
      "  WHERE u.history_id=v.history_id), v.contradictions FROM v_table v JOIN v_phi_c p ON "
      "p.history_id=v.history_id ORDER BY v.study, v.history_id");
  std::cout << "Per history (paper's Table I in parentheses). phi_c: bisection (final bracket "
               "width); then the joint\npower-law fit with phi_c free, and with phi_c fixed at "
               "the bisection's.\n\n";
  std::cout << fmt::format(
      "{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} | {:>13} "
      "{:>12} {:>12}\n",
      "System", "rate", "phi_c", "", "free: phi_c", "Z_c", "alpha", "beta", "fixed: Z_c", "alpha",
      "beta");
  while (q.step()) {
    SystemRow s = system_of(q, 5, 6, 2, 7);
    auto phi_c = q.opt_real(3);
    std::string pc = phi_c ? fmt::format("{:.4f}(w{:.0e})", *phi_c, q.real(4)) : "-";
    const PaperRow* pr = s.paper;
    std::cout << fmt::format(
        "{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} | {:>13} {:>12} {:>12}\n", s.name,
        s.rate, pc, pr ? paper(pr->phi_c, 3) : "", cell(q.opt_real(9), q.opt_real(10), 4),
        cell(q.opt_real(11), q.opt_real(12), 2), cell(q.opt_real(13), q.opt_real(14), 2),
        cell(q.opt_real(15), q.opt_real(16), 2), cell(q.opt_real(17), q.opt_real(18), 2),
        cell(q.opt_real(19), q.opt_real(20), 2), cell(q.opt_real(21), q.opt_real(22), 2));
    if (pr)
      std::cout << fmt::format("{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} |\n", "",
                               "", "", "", "paper:", paper(pr->z_c, 2), paper(pr->alpha, 2),
                               paper(pr->beta, 2));
    std::string verdict =
        q.is_null(23) ? ""
        : q.text(23) == "consistent"
            ? "  fits consistent"
            : "  " +
                  fmt::format("{}: ", q.text(23) == "failed" ? "FIT FAILED" : "ILL-CONDITIONED") +
                  q.opt_text(24).value_or("");
    std::cout << fmt::format(
        "    {} [{} v{}]{}{}{}\n", q.text(1), q.text(0), q.int64(8), verdict,
        q.int64(26) > 0 ? fmt::format("  CONTRADICTIONS: {}", q.int64(26)) : "",
        q.int64(25) > 1 ? fmt::format("  MIXED BUILDS: {} worker binaries", q.int64(25)) : "");
  }
}

}  // namespace

int report_command(const std::filesystem::path& file) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  print_ensembles(*db);
  print_histories(*db);
  return kExitOk;
}

// The HTML report draws its figures with the matplotlib code tools/plot uses, so it is that
// script's job; this finds it ($JAMLAB_TOOLS, else the source tree this binary was built from)
// and passes the arguments on.
int html_report_command(const std::filesystem::path& db, const std::filesystem::path& out) {
  if (!std::filesystem::exists(db)) {
    spdlog::error("no such database: {}", db.string());
    return kExitBadStudy;
  }
  const char* env = std::getenv("JAMLAB_TOOLS");
  const std::filesystem::path tools = env ? env : JAMLAB_SOURCE_DIR "/tools";
  const std::filesystem::path script = tools / "report-html";
  if (!std::filesystem::exists(script)) {
    spdlog::error("report --html needs {} (set JAMLAB_TOOLS to the tools/ folder of jamlab)",
                  script.string());
    return kExitError;
  }
  const std::string s = script.string(), d = db.string(), o = out.string();
  std::vector<char*> argv = {const_cast<char*>("/usr/bin/python3"),
                             const_cast<char*>(s.c_str()),
                             const_cast<char*>("--db"),
                             const_cast<char*>(d.c_str()),
                             const_cast<char*>("--out"),
                             const_cast<char*>(o.c_str()),
                             nullptr};
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    spdlog::error("report --html: cannot run /usr/bin/python3 (Debian python3-matplotlib)");
    return kExitError;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? kExitOk : kExitError;
}

}  // namespace jamlab::orch
