#pragma once
// Text form of numbers in jamlab's files: the shortest decimal that reads back as the same
// double, so that writing a packing and reading it again gives bit-identical values.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace jamlab::measure {

// Shortest round-trip form ("0.1", "1e-07", "inf", "-inf", "nan").
std::string format_double(double value);

// The whole of `text` must be a number (or inf / nan); otherwise nullopt.
std::optional<double> parse_double(std::string_view text);
std::optional<std::int64_t> parse_int(std::string_view text);

}  // namespace jamlab::measure
