#include "measure/line_reader.hpp"

#include <cmath>
#include <stdexcept>

#include "measure/number_text.hpp"
#include "measure/packing_io.hpp"

namespace jamlab::measure {

LineReader::LineReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw std::runtime_error(path + ": cannot open for reading");
}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

void LineReader::fail(const std::string& problem) const {
  throw FileFormatError(path_, number_, problem);
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) parts.push_back(text.substr(start, i - start));
  }
  return parts;
}

double need_double(const LineReader& reader, std::string_view text, const std::string& what) {
  const auto value = parse_double(text);
  if (!value) reader.fail(what + ": '" + std::string(text) + "' is not a number");
  return *value;
}

double need_finite(const LineReader& reader, std::string_view text, const std::string& what) {
  const double value = need_double(reader, text, what);
  if (!std::isfinite(value)) reader.fail(what + ": '" + std::string(text) + "' is not finite");
  return value;
}

std::int64_t need_int(const LineReader& reader, std::string_view text, const std::string& what) {
  const auto value = parse_int(text);
  if (!value) reader.fail(what + ": '" + std::string(text) + "' is not an integer");
  return *value;
}

}  // namespace jamlab::measure
