#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace jamlab::orch {

// All problems found in a study, each "json.path: value: problem", so one run of
// `jamlab run` shows everything to fix.
class StudyError : public std::runtime_error {
 public:
  explicit StudyError(std::vector<std::string> problems)
      : std::runtime_error(join(problems)), problems_(std::move(problems)) {}
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  static std::string join(const std::vector<std::string>& p) {
    std::string s = "invalid study:";
    for (const auto& x : p) s += "\n  " + x;
    return s;
  }
  std::vector<std::string> problems_;
};

}  // namespace jamlab::orch
