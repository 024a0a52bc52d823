#pragma once
// Strict line-by-line parsing for jamlab's text files: every failure names file and line.
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace jamlab::measure {

class LineReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  explicit LineReader(const std::string& path);
  // False at end of file. Strips a trailing '\r' so files edited on Windows still read.
  bool next(std::string& line);
  // Throws FileFormatError at the current line.
  [[noreturn]] void fail(const std::string& problem) const;
  long number() const { return number_; }

 private:
  std::string path_;
  std::ifstream in_;
  long number_ = 0;
};

// Fields between separators, empty ones included.
std::vector<std::string_view> split(std::string_view text, char separator);
// Runs of non-blank characters (blank: space or tab).
std::vector<std::string_view> split_whitespace(std::string_view text);

// The whole field as a number, else reader.fail("<what>: '<text>' is not a number").
double need_double(const LineReader& reader, std::string_view text, const std::string& what);
// A finite number, else reader.fail("<what>: '<text>' is not finite").
double need_finite(const LineReader& reader, std::string_view text, const std::string& what);
std::int64_t need_int(const LineReader& reader, std::string_view text, const std::string& what);

}  // namespace jamlab::measure
