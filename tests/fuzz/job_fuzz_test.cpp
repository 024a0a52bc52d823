// Seeded mutation fuzzing of the job parser (jamlab::parse_job, jamlab::read_job_file) and of
// the measure block (jamlab::measure::parse_measure_settings).
//
// Invariant: a job is either accepted, and then its resolved() form parses back to the same
// resolved() and holds only sane values, or refused with a jamlab::InputError whose what()
// starts with the field it names. Nothing else may be thrown, nothing may crash or hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "contract/worker_errors.hpp"
#include "core/job.hpp"
#include "fuzz_util.hpp"
#include "measure/measure_settings.hpp"

namespace jamlab::fuzz {
namespace {

using nlohmann::json;

constexpr std::uint64_t kSeed = 20261213;
const int kStructuralMutations = 20000 * fuzz_scale();
const int kTextualMutations = 10000 * fuzz_scale();

std::string dump_safe(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::vector<std::filesystem::path> corpus_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir() / "jobs"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<json> corpus() {
  std::vector<json> jobs;
  for (const auto& f : corpus_files()) jobs.push_back(json::parse(read_file(f.string())));
  return jobs;
}

// The lists stay packed, not one entry a line.
// clang-format off
const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> k = {
      "scene", "protocol", "measure", "material", "force_law", "n", "radius", "polydispersity",
      "kind", "width", "radii", "density", "shear_modulus", "poisson_ratio", "friction",
      "surface_tension", "damping", "rotational_damping", "seed", "phi", "rate", "steps",
      "phi_start", "start", "path", "dt_fraction", "dt", "skin", "log_every",
      "max_overlap_ratio", "checkpoint_phi", "checkpoint_end", "relax", "window", "tolerance",
      "max_steps", "pressure_floor", "kinetic_floor", "method", "force_tolerance",
      "stop_on_creep", "forces", "linear_bins", "linear_max",
      "log_bins", "log_min", "log_max", "plasticity", "bins", "sliding_tolerance", "rdf", "rmax",
      "dr", "coordination", "rattler_removal", "stress", "per_particle"};
  return k;
}

const std::vector<json>& scalar_values() {
  static const std::vector<json> v = [] {
    std::vector<json> out = {
        nullptr, true, false, 0, -0.0, 1, -1, 0.5, 0.74, 0.7399999999999999, 0.7400000000000001,
        0.3, 0.30000000000000004, 0.2, 1e-300, 5e-324, 1e308, -1e308, 4.0, 4.5, 1e19, 1e8,
        100000001, 15625000, 15625001, 1000000, 1000001, 2147483648LL, -2147483649LL,
        std::numeric_limits<long long>::max(), std::numeric_limits<long long>::min(),
        std::numeric_limits<unsigned long long>::max(), 9100000000000000000ULL,
        "NaN", "nan", "Inf", "-Inf", "inf", "infinity", "-infinity", "Infinity", "1e999", "0.6",
        "100", "", " ", "true", "null", "glass_beads", "silicone_droplets", "hertz_mindlin",
        "emulsion_nonlinear", "emulsion_linear", "lognormal", "list", "none", "run",
        "compress_relax", "random", "extxyz", "checkpoint", "GLASS_BEADS", "glass_beads ",
        "\xcf\x80\xe2\x89\x88" "3.14 \xe2\x98\x83 \xf0\x9d\x84\x9e \xc3\xa9",  // pi, snowman, clef
        std::string("nul\0byte", 8), "\xe2\x80\xae" "rtl", "\xef\xbb\xbf" "bom"};
    return out;
  }();
  return v;
}
// clang-format on

json deep(int depth, bool objects) {
  json j = 1;
  for (int d = 0; d < depth; ++d) j = objects ? json{{"a", j}} : json::array({j});
  return j;
}

json interesting_value(Rng& rng) {
  switch (rng.below(10)) {
    case 0:
      return std::string(1 + rng.below(200000), static_cast<char>('a' + rng.below(26)));
    case 1: {  // a long unicode string: multi-byte characters straddle every cut
      std::string s;
      const std::size_t n = 20 + rng.below(200);
      for (std::size_t k = 0; k < n; ++k) s += "\xc3\xa9\xe2\x98\x83";
      return s;
    }
    case 2:
      return deep(1 + static_cast<int>(rng.below(300)), rng.chance(0.5));
    case 3:
      return json::array();
    case 4:
      return json::object();
    case 5: {
      json a = json::array();
      const std::size_t n = rng.below(20);
      for (std::size_t k = 0; k < n; ++k) a.push_back(rng.pick(scalar_values()));
      return a;
    }
    default:
      return rng.pick(scalar_values());
  }
}

void collect(json& j, std::vector<json*>& out) {
  out.push_back(&j);
  if (j.is_object() || j.is_array())
    for (auto& c : j) collect(c, out);
}

json perturb_number(const json& v, Rng& rng) {
  if (v.is_number_integer()) {
    const long long x = v.is_number_unsigned()
                            ? static_cast<long long>(std::min<unsigned long long>(
                                  v.get<unsigned long long>(), 1ULL << 62))
                            : v.get<long long>();
    switch (rng.below(6)) {
      case 0:
        return x + 1;
      case 1:
        return x - 1;
      case 2:
        return -x;
      case 3:
        return x * 1000;
      case 4:
        return 0;
      default:
        return static_cast<double>(x) + 0.5;
    }
  }
  const double x = v.get<double>();
  static const double factors[] = {-1, 0.5, 2, 1e-10, 1e10, 1e300, 0};
  switch (rng.below(4)) {
    case 0:
      return std::nextafter(x, std::numeric_limits<double>::infinity());
    case 1:
      return std::nextafter(x, -std::numeric_limits<double>::infinity());
    case 2:
      return x + 1;
    default: {
      const double y = x * factors[rng.below(7)];
      return std::isfinite(y) ? y : 1e308;
    }
  }
}

std::string random_key(Rng& rng) {
  switch (rng.below(6)) {
    case 0:
      return "";
    case 1:
      return "\xe2\x98\x83";
    case 2:
      return std::string(1000, 'k');
    default:
      return rng.pick(known_keys());
  }
}

// One structural edit somewhere in the tree. `start_file` exists inside the job's base dir.
void mutate_structure(json& root, Rng& rng, const std::string& start_file) {
  std::vector<json*> nodes;
  collect(root, nodes);
  json& node = *nodes[rng.below(nodes.size())];
  switch (rng.below(12)) {
    case 0:  // drop a key
      if (node.is_object() && !node.empty()) {
        auto it = node.begin();
        std::advance(it, static_cast<std::ptrdiff_t>(rng.below(node.size())));
        node.erase(it);
      }
      break;
    case 1:  // rename a key
      if (node.is_object() && !node.empty()) {
        auto it = node.begin();
        std::advance(it, static_cast<std::ptrdiff_t>(rng.below(node.size())));
        const std::string key = it.key();
        json value = it.value();
        node.erase(key);
        std::string renamed;
        switch (rng.below(4)) {
          case 0:
            renamed = key + "_";
            break;
          case 1:
            renamed = key;
            std::transform(renamed.begin(), renamed.end(), renamed.begin(), ::toupper);
            break;
          case 2:
            renamed = " " + key;
            break;
          default:
            renamed = random_key(rng);
            break;
        }
        node[renamed] = value;
      }
      break;
    case 2:  // add a key, known or not
      if (node.is_object()) node[random_key(rng)] = interesting_value(rng);
      break;
    case 3:  // replace by an extreme value
    case 4:
      node = interesting_value(rng);
      break;
    case 5: {  // replace by a copy of another node (a value of the wrong type or place)
      const json other = *nodes[rng.below(nodes.size())];
      node = other;
      break;
    }
    case 6:  // nudge a number across its bound
      if (node.is_number())
        node = perturb_number(node, rng);
      else
        node = interesting_value(rng);
      break;
    case 7:  // wrap in an array or an object (arrays where objects are expected)
      node = rng.chance(0.5) ? json::array({node}) : json{{"kind", node}};
      break;
    case 8:  // swap the type while keeping the text
      if (node.is_number() || node.is_boolean()) {
        node = node.dump();
      } else if (node.is_string()) {
        try {
          node = json::parse(node.get<std::string>());
        } catch (const json::exception&) {
          node = json::array({node});
        }
      } else if (node.is_object()) {
        json a = json::array();
        for (auto& c : node) a.push_back(c);
        node = a;
      } else if (node.is_array()) {
        json o = json::object();
        for (std::size_t k = 0; k < node.size(); ++k) o[std::to_string(k)] = node[k];
        node = o;
      }
      break;
    case 9:  // duplicate or drop an array element
      if (node.is_array() && !node.empty()) {
        if (rng.chance(0.5))
          node.push_back(node[rng.below(node.size())]);
        else
          node.erase(rng.below(node.size()));
      } else if (node.is_object() && node.size() >= 2) {  // swap two values
        auto a = node.begin();
        auto b = node.begin();
        std::advance(a, static_cast<std::ptrdiff_t>(rng.below(node.size())));
        std::advance(b, static_cast<std::ptrdiff_t>(rng.below(node.size())));
        std::swap(a.value(), b.value());
      }
      break;
    case 10: {  // a start file, existing or not
      if (root.is_object() && root.contains("protocol") && root["protocol"].is_object()) {
        json st = {{"kind", rng.chance(0.5) ? "extxyz" : "checkpoint"}};
        switch (rng.below(4)) {
          case 0:
            st["path"] = start_file;
            break;  // relative, exists in base dir
          case 1:
            st["path"] = "missing.bin";
            break;
          case 2:
            st["path"] = "";
            break;
          default:
            break;
        }
        root["protocol"]["start"] = st;
      }
      break;
    }
    default: {  // set a known key on a known section to an extreme value
      static const char* sections[] = {"scene", "protocol", "measure"};
      const char* sec = sections[rng.below(3)];
      if (root.is_object() && root.contains(sec) && root[sec].is_object())
        root[sec][rng.pick(known_keys())] = interesting_value(rng);
      break;
    }
  }
}

bool utf8_valid(const std::string& s) {
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::exception&) {
    return false;
  }
}

bool all_numbers_finite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_object() || j.is_array())
    for (const auto& c : j)
      if (!all_numbers_finite(c)) return false;
  return true;
}

struct JobTallies {
  Tally job;
  Tally measure;
  long message_not_utf8 = 0;  // InputError messages that cannot be echoed into result.json
  std::string message_not_utf8_example;
};

void check_input_error(const InputError& e, Tally& t, const std::string& input, JobTallies& all) {
  const std::string what = e.what();
  if (what.empty() || e.field().empty() || what.rfind(e.field() + ": ", 0) != 0)
    t.violation("InputError field='" + printable(e.field(), 100) + "' what='" +
                    printable(what, 200) + "' on " + printable(input),
                e.field().empty() ? "InputError with an empty field"
                                  : "InputError what() does not start with its field");
  if (!utf8_valid(what)) {
    if (all.message_not_utf8++ == 0)
      all.message_not_utf8_example = printable(what, 200) + " on " + printable(input, 300);
  }
}

void check_measure(const json& block, JobTallies& all) {
  Tally& t = all.measure;
  ++t.executions;
  try {
    (void)measure::parse_measure_settings(block);
    ++t.accepted;
  } catch (const InputError& e) {
    ++t.rejected;
    check_input_error(e, t, dump_safe(block), all);
    if (e.field().rfind("measure", 0) != 0)
      t.violation("field '" + e.field() + "' outside measure on " + printable(dump_safe(block)));
  } catch (const std::exception& e) {
    t.violation("threw " + exception_text(e) + " on " + printable(dump_safe(block)));
  } catch (...) {
    t.violation("threw a non-std exception on " + printable(dump_safe(block)));
  }
}

void check_accepted(const JobSpec& spec, const std::string& base, Tally& t,
                    const std::string& input) {
  const SceneSpec& s = spec.scene;
  const ProtocolSpec& p = spec.protocol;
  auto bad = [&](const std::string& why) { t.violation(why + " accepted in " + printable(input)); };
  if (s.n < 1) bad("n = " + std::to_string(s.n));
  if (!(s.radius > 0) || !std::isfinite(s.radius)) bad("radius " + std::to_string(s.radius));
  if (!(s.density > 0) || !std::isfinite(s.density)) bad("density " + std::to_string(s.density));
  if (s.friction < 0 || std::isnan(s.friction)) bad("friction " + std::to_string(s.friction));
  for (double r : s.radii)
    if (!(r > 0) || !std::isfinite(r)) bad("list radius " + std::to_string(r));
  if (p.kind == "compress_relax" && !(p.phi > 0 && p.phi < 0.74))
    bad("phi " + std::to_string(p.phi));
  json r;
  try {
    r = spec.resolved();
  } catch (const std::exception& e) {
    t.violation("resolved() threw " + exception_text(e) + " for " + printable(input));
    return;
  }
  if (!all_numbers_finite(r))
    t.violation("non-finite number in resolved " + printable(dump_safe(r)) + " accepted in " +
                    printable(input),
                "accepted with a non-finite number in resolved()");
  // Idempotence, through text as result.json carries it.
  try {
    const json back = json::parse(r.dump());
    const JobSpec again = parse_job(back, base);
    const json r2 = again.resolved();
    if (r2 != r || r2.dump() != r.dump())
      t.violation("resolved() not idempotent: " + printable(r.dump(), 400) + " became " +
                      printable(r2.dump(), 400),
                  "resolved() not idempotent");
  } catch (const std::exception& e) {
    t.violation("resolved job refused: " + exception_text(e) + " resolved " +
                printable(dump_safe(r)));
  }
}

// One parse_job execution with the full invariant; the measure block is checked as well.
void check_job(const json& j, const std::string& base, JobTallies& all) {
  Tally& t = all.job;
  ++t.executions;
  const std::string input = dump_safe(j);
  if (j.is_object() && j.contains("measure")) check_measure(j["measure"], all);
  try {
    const JobSpec spec = parse_job(j, base);
    ++t.accepted;
    check_accepted(spec, base, t, input);
  } catch (const InputError& e) {
    ++t.rejected;
    check_input_error(e, t, input, all);
  } catch (const std::exception& e) {
    t.violation("parse_job threw " + exception_text(e) + " on " + printable(input));
  } catch (...) {
    t.violation("parse_job threw a non-std exception on " + printable(input));
  }
}

TEST(JobFuzz, CorpusJobsAreValidAndIdempotent) {
  TempDir dir("jobs");
  const auto files = corpus_files();
  ASSERT_GE(files.size(), 6u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const JobSpec spec = read_job_file(f.string());
    const JobSpec again = parse_job(json::parse(spec.resolved().dump()), dir.path().string());
    EXPECT_EQ(again.resolved(), spec.resolved());
    EXPECT_NO_THROW(measure::parse_measure_settings(spec.measure));
  }
}

TEST(JobFuzz, StructuralMutationsKeepTheInvariant) {
  TempDir dir("jobs");
  write_file(dir.file("start.extxyz"), "not really a packing\n");  // parse_job checks existence
  const std::string base = dir.path().string();
  const std::vector<json> seeds = corpus();
  Rng rng(kSeed);
  JobTallies all;
  for (int k = 0; k < kStructuralMutations; ++k) {
    json j = rng.pick(seeds);
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits; ++e) mutate_structure(j, rng, "start.extxyz");
    check_job(j, base, all);
  }
  all.job.print("parse_job structural");
  all.measure.print("parse_measure_settings");
  std::printf("[fuzz] InputError messages that are not valid UTF-8: %ld %s\n", all.message_not_utf8,
              all.message_not_utf8_example.c_str());
  EXPECT_EQ(all.job.violations, 0);
  EXPECT_EQ(all.measure.violations, 0);
  EXPECT_GT(all.job.accepted, 100) << "the mutations should leave some jobs valid";
}

// Writes `j` as JSON text with one object member emitted twice (the second time with another
// value): nlohmann::json cannot hold duplicate keys, so they are made in the text.
void emit(const json& j, std::string& out, int& counter, int target, Rng& rng) {
  if (j.is_object()) {
    const int id = counter++;
    out += '{';
    bool first = true;
    std::size_t k = 0;
    const std::size_t dup = j.empty() ? 0 : rng.below(j.size());
    for (auto it = j.begin(); it != j.end(); ++it, ++k) {
      const int copies = (id == target && k == dup) ? 2 : 1;
      for (int c = 0; c < copies; ++c) {
        if (!first) out += ',';
        first = false;
        out += json(it.key()).dump() + ':';
        if (c == 1)
          out += dump_safe(interesting_value(rng));
        else
          emit(it.value(), out, counter, target, rng);
      }
    }
    out += '}';
  } else if (j.is_array()) {
    out += '[';
    for (std::size_t k = 0; k < j.size(); ++k) {
      if (k) out += ',';
      emit(j[k], out, counter, target, rng);
    }
    out += ']';
  } else {
    out += dump_safe(j);
  }
}

std::string replace_number_token(const std::string& s, Rng& rng) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < s.size(); ++i)
    if ((s[i] >= '0' && s[i] <= '9') &&
        (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1]))))
      starts.push_back(i);
  if (starts.empty()) return s;
  std::size_t b = starts[rng.below(starts.size())];
  if (b > 0 && s[b - 1] == '-') --b;
  std::size_t e = b;
  while (e < s.size() && std::strchr("+-.eE0123456789", s[e])) ++e;
  static const std::vector<std::string> json_numbers = {"1e999",
                                                        "-1e999",
                                                        "1e-999",
                                                        "NaN",
                                                        "Infinity",
                                                        "-Infinity",
                                                        "18446744073709551616",
                                                        "-9223372036854775809",
                                                        "99999999999999999999999999999",
                                                        "1e18",
                                                        "0.0000",
                                                        "-0",
                                                        "01",
                                                        "1.e5",
                                                        "0x1F",
                                                        "1e+308",
                                                        "2e308"};
  std::string out = s;
  out.replace(b, e - b,
              rng.chance(0.7) ? rng.pick(json_numbers) : rng.pick(extreme_number_texts()));
  return out;
}

std::string insert_token(const std::string& s, Rng& rng) {
  static const std::vector<std::string> tokens = {"{",
                                                  "}",
                                                  "[",
                                                  "]",
                                                  ",",
                                                  ":",
                                                  "\"",
                                                  "\\u0000",
                                                  "\\ud800",
                                                  "\\udc00\\ud800",
                                                  "\xff",
                                                  "\xc3",
                                                  "\xc3\xa9",
                                                  "null",
                                                  "true",
                                                  "/*c*/",
                                                  "//c\n",
                                                  "\t",
                                                  std::string(1, '\0'),
                                                  "\"n\":1,",
                                                  "\"scene\":{},",
                                                  "\xef\xbb\xbf"};
  std::string out = s;
  const std::string& t = rng.pick(tokens);
  out.insert(rng.below(out.size() + 1), t);
  return out;
}

TEST(JobFuzz, TextualMutationsKeepTheInvariant) {
  TempDir dir("jobs-text");
  write_file(dir.file("start.extxyz"), "not really a packing\n");
  const std::string base = dir.path().string();
  const std::string job_path = dir.file("job.json");
  const std::vector<json> seeds = corpus();
  Rng rng(kSeed + 1);
  JobTallies all;
  Tally file;  // read_job_file on the same text: the worker's entry point
  long parse_errors = 0, parse_other = 0;
  std::string parse_other_example;
  for (int k = 0; k < kTextualMutations; ++k) {
    const json& seed = rng.pick(seeds);
    std::string text;
    if (rng.chance(0.3)) {
      int counter = 0;
      emit(seed, text, counter, static_cast<int>(rng.below(6)), rng);
    } else {
      text = seed.dump(rng.chance(0.5) ? 2 : -1);
    }
    const int edits = 1 + static_cast<int>(rng.below(3));
    for (int e = 0; e < edits; ++e) {
      switch (rng.below(4)) {
        case 0:
          text = replace_number_token(text, rng);
          break;
        case 1:
          text = insert_token(text, rng);
          break;
        default:
          text = mutate_bytes(text, rng);
          break;
      }
    }
    // Through nlohmann::json::parse first: a parse error is a valid rejection.
    try {
      const json j = json::parse(text);
      check_job(j, base, all);
    } catch (const json::parse_error&) {
      ++parse_errors;
    } catch (const json::exception& e) {
      // nlohmann reports a number overflow (1e999) as out_of_range, not parse_error.
      if (parse_other++ == 0)
        parse_other_example = exception_text(e) + " on " + printable(text, 200);
    }
    // And the way the worker reads it: read_job_file must turn everything into InputError.
    write_file(job_path, text);
    ++file.executions;
    try {
      const JobSpec spec = read_job_file(job_path);
      ++file.accepted;
    } catch (const InputError& e) {
      ++file.rejected;
      check_input_error(e, file, text, all);
    } catch (const std::exception& e) {
      file.violation("read_job_file threw " + exception_text(e) + " on " + printable(text));
    } catch (...) {
      file.violation("read_job_file threw a non-std exception on " + printable(text));
    }
  }
  std::printf(
      "[fuzz] json::parse on %d mutated texts: parse_error=%ld other json::exception=%ld %s\n",
      kTextualMutations, parse_errors, parse_other, parse_other_example.c_str());
  all.job.print("parse_job textual");
  all.measure.print("parse_measure_settings textual");
  file.print("read_job_file textual");
  EXPECT_EQ(all.job.violations, 0);
  EXPECT_EQ(all.measure.violations, 0);
  EXPECT_EQ(file.violations, 0);
}

}  // namespace
}  // namespace jamlab::fuzz
