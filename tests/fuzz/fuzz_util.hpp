#pragma once
// Shared pieces of the seeded mutation fuzzers: a reproducible random stream, a temporary
// directory per test, whole-file I/O and byte-level mutations. No libFuzzer: every run
// executes exactly the same inputs, so a failure reproduces from the seed and the index.
#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace jamlab::fuzz {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  std::uint64_t next() { return gen_(); }
  // Uniform in [0, n); n > 0.
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(gen_() % n); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(gen_) < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[below(v.size())];
  }

 private:
  std::mt19937_64 gen_;
};

// A fresh directory under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& bytes);

// How many times the default executions to run: 10 with JAMLAB_RELIABILITY_LONG=1 (the long
// reliability run, docs/reliability.md), else 1.
int fuzz_scale();

// tests/fuzz/corpus under the source tree (JAMLAB_SOURCE_DIR).
std::filesystem::path corpus_dir();

// One random byte-level edit: flip a bit, overwrite, insert or delete a byte or a range,
// duplicate a range, truncate. The result may be empty.
std::string mutate_bytes(const std::string& in, Rng& rng);

// Line-level edits of a text file: delete, duplicate, swap, or replace one blank- or
// comma-separated token with an extreme value (nan, inf, 1e999, huge integers, ...).
std::string mutate_lines(const std::string& in, char separator, Rng& rng);

// The extreme number spellings used by mutate_lines (also by the job fuzzer for text edits).
const std::vector<std::string>& extreme_number_texts();

// Cuts long inputs for failure messages, escaping non-printable bytes.
std::string printable(const std::string& s, std::size_t max = 600);

// Per-kind tallies printed into the test log.
struct Tally {
  long executions = 0;
  long accepted = 0;
  long rejected = 0;
  long skipped = 0;                   // not executed on purpose (see where it is counted)
  long violations = 0;                // invariant broken: the test fails
  std::vector<std::string> examples;  // the first few violations, with their inputs
  std::map<std::string, long> kinds;  // violations by the start of their description
  // `kind` groups violations in the summary (default: the start of `what`).
  void violation(const std::string& what, const std::string& kind = "");
  void print(const char* kind) const;
};

}  // namespace jamlab::fuzz

#include <exception>

namespace jamlab::fuzz {
// "<demangled type>: <what()>" of an exception caught by reference.
std::string exception_text(const std::exception& e);
}  // namespace jamlab::fuzz
