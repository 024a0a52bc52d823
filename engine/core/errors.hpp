#pragma once
// Error kinds the worker tells apart by exit code (docs/worker-contract.md).
#include <stdexcept>
#include <string>

namespace jamlab {

// Bad input: the message names the field (a JSON path such as "scene.radius") and the value.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + ": " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// The integration became meaningless (NaN, overlap beyond the model's validity, runaway
// kinetic energy); carries the step so the user can see where it failed.
class UnstableError : public std::runtime_error {
 public:
  UnstableError(long long step, const std::string& cause)
      : std::runtime_error(cause), step_(step) {}
  long long step() const { return step_; }

 private:
  long long step_;
};

}  // namespace jamlab
