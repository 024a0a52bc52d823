#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "cli/paper_table.hpp"
#include "store/report_queries.hpp"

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

std::string cell(const EstimateSe& e, int prec) {
  return cell(e.value, e.se, prec);
}

std::string ranged(const EstimateRange& e, int prec) {
  return ranged(e.value, e.lo, e.hi, prec);
}

// The system's name and Table I row from its force law, friction and rate.
SystemRow system_of(const SystemColumns& c) {
  const std::string law = c.force_law.value_or("");
  const bool emulsion = law.rfind("emulsion", 0) == 0;
  double mu = 0;
  if (c.friction) {
    const std::string& f = *c.friction;
    mu = (f == "infinity" || f == "inf") ? kInf : std::atof(f.c_str());
  }
  const double rate = c.rate.value_or(NAN);
  const std::string unit = c.rate_unit.value_or("m/s");
  SystemRow r;
  r.name = emulsion ? "Emulsion, mu=0"
                    : (std::isinf(mu) ? "Granular, mu=inf" : fmt::format("Granular, mu={}", mu));
  // Table I prints its rates as plain numbers (read as m/s or 1/s, docs/rate-unit.md); a
  // dimensionless rate has no row to compare with.
  r.paper = unit == "dimensionless" ? nullptr : paper_row(emulsion, mu, rate);
  r.rate = fmt::format("{:.3g} {}", rate, unit);
  return r;
}

void print_ensemble_header() {
  std::cout << "Over seeds (68 % intervals: phi_c mean ± t·se over seeds; phi_1/2 where "
               "P(jammed) = 1/2, window from\nP = 0.16 to 0.84; Z_c, alpha, beta fitted to all "
               "seeds' packings, each seed about its own phi_c,\nbootstrap over seeds and "
               "packings: phi_c fixed at the mean on the first line, free on the second, with\n"
               "the verdict on the two forms; paper in parentheses):\n\n";
  std::cout << fmt::format(
      "{:<18} {:>12} {:>6} {:>5} {:>22} {:>8} {:>20} {:>10} {:>22} {:>22} "
      "{:>22}\n",
      "System", "rate", "N", "seeds", "phi_c (sd)", "", "phi_1/2", "window", "Z_c", "alpha",
      "beta");
}

// The pooled values beside the paper's phi_c.
void print_ensemble_values(const EnsembleReportRow& e) {
  const SystemRow s = system_of(e.system);
  const std::string pc = e.phi_c_mean
                             ? fmt::format("{:.4f}±{:.1g} ({:.1g})", *e.phi_c_mean,
                                           e.phi_c_ci68.value_or(0), e.phi_c_sd.value_or(0))
                             : "-";
  const std::string window =
      e.window_width ? fmt::format("{}{:.2g}", e.window_unresolved ? "<" : "", *e.window_width)
                     : "-";
  std::cout << fmt::format(
      "{:<18} {:>12} {:>6} {:>5} {:>22} {:>8} {:>20} {:>10} {:>22} {:>22} {:>22}\n", s.name, s.rate,
      e.n.value_or(0), e.n_seeds, pc, s.paper ? paper(s.paper->phi_c, 3) : "", cell(e.phi_half, 4),
      window, ranged(e.z_c, 2), ranged(e.alpha, 2), ranged(e.beta, 2));
}

// The pooled fit with phi_c free, and the verdict the rules of a history's fits give the pair.
void print_ensemble_free_fit(const EnsembleReportRow& e) {
  const std::string verdict = !e.fit_quality ? "-"
                              : *e.fit_quality == "ill-conditioned"
                                  ? "ILL-CONDITIONED: " + e.fit_causes.value_or("")
                                  : *e.fit_quality;
  std::cout << fmt::format("    pooled, phi_c free: phi_c {}  Z_c {}  alpha {}  beta {}  fit {}\n",
                           ranged(e.phi_c_free, 4), ranged(e.z_c_free, 2), ranged(e.alpha_free, 2),
                           ranged(e.beta_free, 2), verdict);
}

// The ensemble's label, and phi_c of each of its seeds.
void print_ensemble_seeds(const EnsembleReportRow& e) {
  std::string per_seed;
  for (const auto& m : e.seeds)
    per_seed +=
        fmt::format("{}{}: {}", per_seed.empty() ? "" : ", ", m["seed"].dump(),
                    m["phi_c"].is_number() ? fmt::format("{:.4f}", m["phi_c"].get<double>()) : "-");
  std::cout << fmt::format(
      "    {} [{} v{}] phi_c per seed {}{}{}\n", e.label, e.study, e.version, per_seed,
      e.contradictions > 0 ? fmt::format("  CONTRADICTIONS: {}", e.contradictions) : "",
      e.ill_conditioned_members > 0
          ? fmt::format("  ILL-CONDITIONED: {} of {} seeds fit ill-conditioned alone (see per "
                        "history)",
                        e.ill_conditioned_members, e.n_seeds)
          : "");
}

// Rows of one study only, when a study is named.
template <class Row>
std::vector<Row> of_study(std::vector<Row> rows, const std::string& study) {
  if (!study.empty()) std::erase_if(rows, [&](const Row& r) { return r.study != study; });
  return rows;
}

// One row per ensemble: phi_c over the seeds, the jamming window, the pooled fit.
void print_ensembles(Db& db, const std::string& study) {
  const std::vector<EnsembleReportRow> ensembles = of_study(ensemble_report_rows(db), study);
  if (ensembles.empty()) return;
  print_ensemble_header();
  for (const EnsembleReportRow& e : ensembles) {
    print_ensemble_values(e);
    print_ensemble_free_fit(e);
    print_ensemble_seeds(e);
  }
  std::cout << "\n";
}

void print_history_header() {
  std::cout << "Per history (paper's Table I in parentheses). phi_c: bisection (final bracket "
               "width); then the joint\npower-law fit with phi_c free, and with phi_c fixed at "
               "the bisection's.\n\n";
  std::cout << fmt::format(
      "{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} | {:>13} "
      "{:>12} {:>12}\n",
      "System", "rate", "phi_c", "", "free: phi_c", "Z_c", "alpha", "beta", "fixed: Z_c", "alpha",
      "beta");
}

// The measured values, and under them the paper's where Table I has the system.
void print_history_values(const HistoryReportRow& h) {
  const SystemRow s = system_of(h.system);
  const std::string pc = h.phi_c ? fmt::format("{:.4f}(w{:.0e})", *h.phi_c, h.phi_c_width) : "-";
  const PaperRow* pr = s.paper;
  std::cout << fmt::format(
      "{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} | {:>13} {:>12} {:>12}\n", s.name,
      s.rate, pc, pr ? paper(pr->phi_c, 3) : "", cell(h.phi_c_fit, 4), cell(h.z_c, 2),
      cell(h.alpha, 2), cell(h.beta, 2), cell(h.z_c_fixed, 2), cell(h.alpha_fixed, 2),
      cell(h.beta_fixed, 2));
  if (pr)
    std::cout << fmt::format("{:<18} {:>12} {:>16} {:>7} {:>18} | {:>13} {:>12} {:>12} |\n", "", "",
                             "", "", "paper:", paper(pr->z_c, 2), paper(pr->alpha, 2),
                             paper(pr->beta, 2));
}

// The history's label, with whether its fits agree and what makes them suspect.
void print_history_verdict(const HistoryReportRow& h) {
  std::string verdict;
  if (h.fit_quality)
    verdict = *h.fit_quality == "consistent"
                  ? "  fits consistent"
                  : "  " +
                        fmt::format("{}: ",
                                    *h.fit_quality == "failed" ? "FIT FAILED" : "ILL-CONDITIONED") +
                        h.fit_causes.value_or("");
  std::cout << fmt::format(
      "    {} [{} v{}]{}{}{}\n", h.label, h.study, h.version, verdict,
      h.contradictions > 0 ? fmt::format("  CONTRADICTIONS: {}", h.contradictions) : "",
      h.worker_builds > 1 ? fmt::format("  MIXED BUILDS: {} worker binaries", h.worker_builds)
                          : "");
}

// One row per history: the bisection, then the free and the fixed-phi_c fits side by side.
void print_histories(Db& db, const std::string& study) {
  const std::vector<HistoryReportRow> histories = of_study(history_report_rows(db), study);
  print_history_header();
  for (const HistoryReportRow& h : histories) {
    print_history_values(h);
    print_history_verdict(h);
  }
}

// The names of the studies in the database, for an error that lists them.
std::vector<std::string> study_names(Db& db) {
  Statement q(db, "SELECT DISTINCT name FROM studies ORDER BY id");
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.text(0));
  return out;
}

// Whether `study` is empty or names a study of the database; logs the error when not.
bool known_study(const std::filesystem::path& file, const std::string& study) {
  if (study.empty()) return true;
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return false;
  const std::vector<std::string> names = study_names(*db);
  if (std::find(names.begin(), names.end(), study) != names.end()) return true;
  spdlog::error("report --study: no study '{}' in {} (it holds: {})", study, file.string(),
                fmt::join(names, ", "));
  return false;
}

}  // namespace

int report_command(const std::filesystem::path& file, const std::string& study) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
  if (!db) return kExitError;
  if (!known_study(file, study)) return kExitBadStudy;
  print_ensembles(*db, study);
  print_histories(*db, study);
  return kExitOk;
}

// The HTML report draws its figures with the matplotlib code tools/plot uses, so it is that
// script's job; this finds it ($JAMLAB_TOOLS, else the source tree this binary was built from)
// and passes the arguments on.
int html_report_command(const std::filesystem::path& db, const std::filesystem::path& out,
                        const std::string& study) {
  if (!std::filesystem::exists(db)) {
    spdlog::error("no such database: {}", db.string());
    return kExitBadStudy;
  }
  if (!known_study(db, study)) return kExitBadStudy;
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
                             const_cast<char*>(o.c_str())};
  if (!study.empty()) {
    argv.push_back(const_cast<char*>("--study"));
    argv.push_back(const_cast<char*>(study.c_str()));
  }
  argv.push_back(nullptr);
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
