#include "fuzz_util.hpp"

#include <cxxabi.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

namespace jamlab::fuzz {

TempDir::TempDir(const std::string& tag) {
  static std::uint64_t counter = 0;
  std::random_device rd;
  // The fuzzers rewrite one small file thousands of times: on a disk file system that can
  // wait on writeback (ext4 flushes a truncated-and-rewritten file on close), so prefer the
  // RAM-backed /dev/shm unless TMPDIR asks for a place.
  std::error_code ec;
  const std::filesystem::path base = !std::getenv("TMPDIR") &&
                                             std::filesystem::is_directory("/dev/shm", ec) &&
                                             access("/dev/shm", W_OK) == 0
                                         ? std::filesystem::path("/dev/shm")
                                         : std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto p = base / ("jamlab-fuzz-" + tag + "-" + std::to_string(rd()) + "-" +
                           std::to_string(counter++));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

int fuzz_scale() {
  const char* v = std::getenv("JAMLAB_RELIABILITY_LONG");
  return v && *v && std::string(v) != "0" ? 10 : 1;
}

std::filesystem::path corpus_dir() {
  return std::filesystem::path(JAMLAB_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
}

std::string mutate_bytes(const std::string& in, Rng& rng) {
  std::string s = in;
  const int kind = static_cast<int>(rng.below(8));
  if (s.empty()) {
    s.push_back(static_cast<char>(rng.below(256)));
    return s;
  }
  const std::size_t at = rng.below(s.size());
  switch (kind) {
    case 0:  // flip one bit
      s[at] = static_cast<char>(s[at] ^ (1 << rng.below(8)));
      break;
    case 1:  // overwrite one byte
      s[at] = static_cast<char>(rng.below(256));
      break;
    case 2:  // insert one byte
      s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), static_cast<char>(rng.below(256)));
      break;
    case 3:  // delete one byte
      s.erase(at, 1);
      break;
    case 4: {  // delete a range
      const std::size_t len = 1 + rng.below(std::min<std::size_t>(64, s.size() - at));
      s.erase(at, len);
      break;
    }
    case 5: {  // duplicate a range
      const std::size_t len = 1 + rng.below(std::min<std::size_t>(64, s.size() - at));
      s.insert(rng.below(s.size() + 1), s.substr(at, len));
      break;
    }
    case 6:  // truncate
      s.resize(at);
      break;
    default: {  // flip a few bits in a word
      for (std::size_t k = 0; k < 8 && at + k < s.size(); ++k)
        if (rng.chance(0.5)) s[at + k] = static_cast<char>(s[at + k] ^ (1 << rng.below(8)));
      break;
    }
  }
  return s;
}

const std::vector<std::string>& extreme_number_texts() {
  static const std::vector<std::string> v = {"nan",
                                             "-nan",
                                             "NaN",
                                             "inf",
                                             "-inf",
                                             "infinity",
                                             "Infinity",
                                             "1e999",
                                             "-1e999",
                                             "1e-999",
                                             "0",
                                             "-0",
                                             "-0.0",
                                             "-1",
                                             "1e308",
                                             "-1e308",
                                             "4.9e-324",
                                             "1e-320",
                                             "9223372036854775807",
                                             "9223372036854775808",
                                             "-9223372036854775808",
                                             "18446744073709551615",
                                             "18446744073709551616",
                                             "99999999999999999999999999",
                                             "2147483648",
                                             "4294967296",
                                             "1000000",
                                             "1e18",
                                             "0x10",
                                             "+1",
                                             "1,5",
                                             "",
                                             "1.",
                                             ".5",
                                             "1e",
                                             "--1",
                                             "１"};
  return v;
}

namespace {

// Splits into lines keeping whether the text ended with a newline.
std::vector<std::string> lines_of(const std::string& s, bool& trailing_newline) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : s) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  trailing_newline = cur.empty();
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string join(const std::vector<std::string>& lines, bool trailing_newline) {
  std::string s;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    s += lines[k];
    if (k + 1 < lines.size() || trailing_newline) s += '\n';
  }
  return s;
}

}  // namespace

std::string mutate_lines(const std::string& in, char separator, Rng& rng) {
  bool trailing = true;
  std::vector<std::string> lines = lines_of(in, trailing);
  if (lines.empty()) return mutate_bytes(in, rng);
  const std::size_t k = rng.below(lines.size());
  switch (rng.below(7)) {
    case 0:
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k));
      break;
    case 1:
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(rng.below(lines.size() + 1)),
                   lines[k]);
      break;
    case 2:
      std::swap(lines[k], lines[rng.below(lines.size())]);
      break;
    case 3:
      lines[k] += '\r';
      break;
    case 4:
      trailing = !trailing;
      break;
    default: {  // replace one token by an extreme value
      std::string& line = lines[k];
      std::vector<std::pair<std::size_t, std::size_t>> tokens;  // begin, length
      std::size_t i = 0;
      auto is_sep = [&](char c) {
        return separator == ' ' ? (c == ' ' || c == '\t' || c == '"' || c == '=') : c == separator;
      };
      while (i < line.size()) {
        while (i < line.size() && is_sep(line[i])) ++i;
        const std::size_t b = i;
        while (i < line.size() && !is_sep(line[i])) ++i;
        if (i > b) tokens.emplace_back(b, i - b);
      }
      if (tokens.empty()) {
        line = rng.pick(extreme_number_texts());
      } else {
        const auto [b, len] = tokens[rng.below(tokens.size())];
        line.replace(b, len, rng.pick(extreme_number_texts()));
      }
      break;
    }
  }
  return join(lines, trailing);
}

std::string printable(const std::string& s, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && out.size() < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (out.size() >= max) out += "...(" + std::to_string(s.size()) + " bytes)";
  return out;
}

void Tally::violation(const std::string& what, const std::string& kind) {
  ++violations;
  ++kinds[kind.empty() ? what.substr(0, std::min<std::size_t>(what.size(), 56)) : kind];
  if (examples.size() < 8) examples.push_back(what);
}

void Tally::print(const char* kind) const {
  std::printf("[fuzz] %-28s executions=%ld accepted=%ld rejected=%ld skipped=%ld violations=%ld\n",
              kind, executions, accepted, rejected, skipped, violations);
  for (const auto& [kind, count] : kinds)
    std::printf("[fuzz]   %6ld x %s...\n", count, printable(kind, 80).c_str());
  for (const auto& e : examples) std::printf("[fuzz]   violation: %s\n", e.c_str());
  std::fflush(stdout);
}

std::string exception_text(const std::exception& e) {
  int status = 0;
  char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  std::string type = status == 0 && name ? name : typeid(e).name();
  std::free(name);
  return type + ": " + printable(e.what(), 300);
}

}  // namespace jamlab::fuzz
