#include "exec/slurm_commands.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>

#include "exec/slurm_state.hpp"
#include "util/all_digits.hpp"

namespace jamlab::orch {
namespace {

int to_int(const std::string& s, const std::string& what) {
  if (!all_digits(s))
    throw std::invalid_argument(fmt::format("{}: '{}': expected digits", what, s));
  return std::stoi(s);
}

bool looks_like_key(const std::string& k) {
  if (k.empty() || !std::isalpha(static_cast<unsigned char>(k[0]))) return false;
  for (char c : k)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != ':' && c != '/')
      return false;
  return true;
}

void read_exit_code(const std::string& text, SlurmJobRecord& r) {
  auto colon = text.find(':');
  std::string a = text.substr(0, colon);
  std::string b = colon == std::string::npos ? "0" : text.substr(colon + 1);
  if (!all_digits(a) || !all_digits(b)) return;
  int sig = std::stoi(b);
  if (sig != 0)
    r.signal = sig;
  else
    r.exit_code = std::stoi(a);
}

}  // namespace

std::string slurm_external_id(const std::string& job_id, std::optional<int> index) {
  return index ? fmt::format("{}_{}", job_id, *index) : job_id;
}

std::pair<std::string, std::optional<int>> parse_external_id(const std::string& id) {
  auto us = id.find('_');
  std::string job = id.substr(0, us);
  if (!all_digits(job))
    throw std::invalid_argument(fmt::format("Slurm job id '{}': expected JOB or JOB_INDEX", id));
  if (us == std::string::npos) return {job, std::nullopt};
  return {job, to_int(id.substr(us + 1), fmt::format("Slurm job id '{}': array index", id))};
}

std::string parse_sbatch_output(const std::string& out) {
  std::string line = out.substr(0, out.find('\n'));
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  std::string id = line.substr(0, line.find(';'));
  if (!all_digits(id))
    throw std::invalid_argument(
        fmt::format("sbatch --parsable printed '{}': expected a job id", out));
  return id;
}

std::vector<int> parse_task_list(const std::string& text) {
  std::vector<int> out;
  std::string list = text.substr(0, text.find('%'));
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    auto dash = part.find('-');
    std::string what = fmt::format("array task list '{}'", text);
    if (dash == std::string::npos) {
      out.push_back(to_int(part, what));
      continue;
    }
    int lo = to_int(part.substr(0, dash), what);
    std::string hi_text = part.substr(dash + 1);
    hi_text = hi_text.substr(0, hi_text.find(':'));  // "0-9:2" steps: the indices are listed anyway
    int hi = to_int(hi_text, what);
    if (hi < lo || hi - lo > 1000000) throw std::invalid_argument(what + ": bad range");
    for (int i = lo; i <= hi; ++i) out.push_back(i);
  }
  if (out.empty()) throw std::invalid_argument(fmt::format("array task list '{}': empty", text));
  return out;
}

std::vector<SlurmJobRecord> parse_scontrol_jobs(const std::string& out) {
  std::vector<SlurmJobRecord> jobs;
  std::stringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::map<std::string, std::string> f;
    std::string key;
    std::stringstream words(line);
    std::string w;
    while (words >> w) {
      auto eq = w.find('=');
      if (eq != std::string::npos && looks_like_key(w.substr(0, eq))) {
        key = w.substr(0, eq);
        f[key] = w.substr(eq + 1);
      } else if (!key.empty()) {
        f[key] += " " + w;
      }
    }
    if (!f.count("JobId") || !f.count("JobState")) continue;
    SlurmJobRecord r;
    r.raw_job_id = f["JobId"];
    r.state = normalize_slurm_state(f["JobState"]);
    r.reason = f.count("Reason") ? f["Reason"] : "";
    if (f.count("ArrayJobId") && f.count("ArrayTaskId")) {
      r.job_id = f["ArrayJobId"];
      r.tasks = parse_task_list(f["ArrayTaskId"]);
    } else {
      r.job_id = r.raw_job_id;
    }
    if (f.count("ExitCode")) read_exit_code(f["ExitCode"], r);
    jobs.push_back(r);
  }
  return jobs;
}

std::vector<SlurmJobRecord> parse_sacct(const std::string& out) {
  std::vector<SlurmJobRecord> jobs;
  std::stringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '|')) cols.push_back(c);
    if (cols.size() < 3 || cols[0].find('.') != std::string::npos) continue;
    SlurmJobRecord r;
    r.raw_job_id = cols[0];
    r.state = normalize_slurm_state(cols[1]);
    auto us = cols[0].find('_');
    r.job_id = cols[0].substr(0, us);
    if (!all_digits(r.job_id)) continue;
    if (us != std::string::npos) {
      std::string t = cols[0].substr(us + 1);
      if (!t.empty() && t.front() == '[') t = t.substr(1, t.size() - 2);
      try {
        r.tasks = parse_task_list(t);
      } catch (const std::invalid_argument&) {
        continue;
      }
    }
    read_exit_code(cols[2], r);
    jobs.push_back(r);
  }
  return jobs;
}

std::vector<std::string> sbatch_argv(const SbatchRequest& r) {
  std::vector<std::string> a = {"sbatch",
                                "--parsable",
                                "--job-name=" + r.job_name,
                                "--chdir=" + r.chdir.string(),
                                "--output=" + r.output.string(),
                                fmt::format("--cpus-per-task={}", r.cpus_per_task)};
  if (r.tasks > 1)
    a.push_back(r.array_limit > 0 ? fmt::format("--array=0-{}%{}", r.tasks - 1, r.array_limit)
                                  : fmt::format("--array=0-{}", r.tasks - 1));
  if (r.signal_lead_s > 0) a.push_back(fmt::format("--signal=B:USR1@{}", r.signal_lead_s));
  // Slurm would requeue a job after a node failure and rerun it in the same attempt: jamlab
  // wants to see NODE_FAIL and retry it as a new, counted attempt (--sbatch-arg=--requeue
  // comes later and wins).
  a.push_back("--no-requeue");
  if (!r.partition.empty()) a.push_back("--partition=" + r.partition);
  if (!r.time_limit.empty()) a.push_back("--time=" + r.time_limit);
  for (const auto& e : r.extra) a.push_back(e);
  a.push_back(r.script.string());
  return a;
}

}  // namespace jamlab::orch
