#pragma once
// Error kinds the worker tells apart by exit code (docs/worker-contract.md): part of the
// contract, so that every layer of the worker can raise them and the orchestrator can read
// what they mean.
#include <stdexcept>
#include <string>
#include <utility>

#include "contract/unstable_cause.hpp"

namespace jamlab {

// The JSON path of `key` inside `parent` ("scene" + "radius" -> "scene.radius"). A key that is
// empty or holds control characters is shown quoted with escapes (scene["a\u0000b"]), so a
// field name is never blank and never cut short at a NUL.
inline std::string field_path(const std::string& parent, const std::string& key) {
  bool plain = !key.empty();
  for (unsigned char c : key) plain = plain && c >= 0x20 && c != 0x7f;
  if (plain) return parent.empty() ? key : parent + "." + key;
  std::string quoted = "[\"";
  static const char* hex = "0123456789abcdef";
  for (unsigned char c : key) {
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\\')
      quoted += std::string("\\u00") + hex[c >> 4] + hex[c & 15];
    else
      quoted += static_cast<char>(c);
  }
  return parent + quoted + "\"]";
}

// Bad input: the message names the field (a JSON path such as "scene.radius") and the value.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + ": " + problem), field_(field) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// The integration became meaningless; carries the step so the user can see where it failed,
// and the cause (contract/unstable_cause.hpp) that a stability map can chart.
class UnstableError : public std::runtime_error {
 public:
  UnstableError(long long step, contract::UnstableCause cause, const std::string& message)
      : std::runtime_error(message), step_(step), cause_(cause) {}
  long long step() const { return step_; }
  contract::UnstableCause cause() const { return cause_; }

 private:
  long long step_;
  contract::UnstableCause cause_;
};

}  // namespace jamlab
