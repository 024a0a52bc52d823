#include "measure/packing_io.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>

#include "contract/atomic_file.hpp"
#include "measure/line_reader.hpp"
#include "measure/number_text.hpp"
#include "measure/packing_checks.hpp"

namespace jamlab::measure {

namespace {

constexpr std::string_view kContactsHeader =
    "i,j,branch_x,branch_y,branch_z,overlap,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z";

// One extxyz column group; `width` numbers per particle.
struct Column {
  std::string name;
  char type;
  int width;
};

const std::vector<Column>& known_columns() {
  static const std::vector<Column> columns = {
      {"id", 'I', 1},   {"pos", 'R', 3},   {"radius", 'R', 1}, {"mass", 'R', 1},
      {"velo", 'R', 3}, {"omega", 'R', 3}, {"force", 'R', 3}};
  return columns;
}

void put_vec(std::ostream& out, const Vec& v) {
  for (double x : v) out << ' ' << format_double(x);
}

// key=value and key="value with spaces" pairs of the extxyz comment line.
std::map<std::string, std::string> parse_comment_line(const LineReader& reader,
                                                      const std::string& line) {
  std::map<std::string, std::string> pairs;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i == line.size()) return pairs;
    const std::size_t eq = line.find('=', i);
    if (eq == std::string::npos) reader.fail("expected key=value, found '" + line.substr(i) + "'");
    const std::string key = line.substr(i, eq - i);
    if (key.empty() || key.find_first_of(" \t\"") != std::string::npos) {
      reader.fail("bad key '" + key + "'");
    }
    std::string value;
    i = eq + 1;
    if (i < line.size() && line[i] == '"') {
      const std::size_t close = line.find('"', i + 1);
      if (close == std::string::npos) reader.fail("unterminated quote in value of " + key);
      value = line.substr(i + 1, close - i - 1);
      i = close + 1;
    } else {
      const std::size_t end = line.find_first_of(" \t", i);
      value = line.substr(i, end == std::string::npos ? std::string::npos : end - i);
      i = end == std::string::npos ? line.size() : end;
    }
    if (!pairs.emplace(key, value).second) reader.fail("key " + key + " appears twice");
  }
}

const std::string& need_key(const LineReader& reader,
                            const std::map<std::string, std::string>& pairs,
                            const std::string& key) {
  const auto it = pairs.find(key);
  if (it == pairs.end()) reader.fail("missing " + key + "=");
  return it->second;
}

// Column names present in Properties, in file order; checks every group against known_columns.
std::vector<Column> parse_properties(const LineReader& reader, const std::string& text) {
  const auto parts = split(text, ':');
  if (parts.size() % 3 != 0)
    reader.fail("Properties='" + text + "' is not name:type:count triples");
  std::vector<Column> columns;
  for (std::size_t k = 0; k < parts.size(); k += 3) {
    const std::string name(parts[k]);
    const Column* known = nullptr;
    for (const Column& c : known_columns()) {
      if (c.name == name) known = &c;
    }
    if (!known) reader.fail("Properties: unknown column '" + name + "'");
    const std::string type(parts[k + 1]);
    const std::string width(parts[k + 2]);
    if (type != std::string(1, known->type) || width != std::to_string(known->width)) {
      reader.fail("Properties: column " + name + " must be " + name + ":" + known->type + ":" +
                  std::to_string(known->width) + ", found " + name + ":" + type + ":" + width);
    }
    for (const Column& c : columns) {
      if (c.name == name) reader.fail("Properties: column " + name + " appears twice");
    }
    columns.push_back(*known);
  }
  for (const char* required : {"id", "pos", "radius"}) {
    bool found = false;
    for (const Column& c : columns) found = found || c.name == required;
    if (!found) reader.fail(std::string("Properties: required column ") + required + " missing");
  }
  return columns;
}

double parse_cubic_lattice(const LineReader& reader, const std::string& text) {
  const auto parts = split_whitespace(text);
  if (parts.size() != 9)
    reader.fail("Lattice must have 9 numbers, found " + std::to_string(parts.size()));
  double m[9];
  for (int k = 0; k < 9; ++k) m[k] = need_double(reader, parts[k], "Lattice");
  for (int k = 0; k < 9; ++k) {
    if (k % 4 != 0 && m[k] != 0)
      reader.fail("Lattice must be diagonal (a cubic box): '" + text + "'");
  }
  if (m[0] != m[4] || m[0] != m[8])
    reader.fail("Lattice must be cubic (equal edges): '" + text + "'");
  if (!(m[0] > 0) || !std::isfinite(m[0]))
    reader.fail("Lattice edge must be positive: '" + text + "'");
  return m[0];
}

// Only the keys write_extxyz writes: any other is a typo or something this reader would drop.
void check_comment_keys(const LineReader& reader, const std::map<std::string, std::string>& pairs) {
  for (const auto& [key, value] : pairs) {
    static const char* allowed[] = {"Lattice", "Properties", "pbc", "Time", "step", "friction"};
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) reader.fail("unknown key " + key + "=" + value);
  }
}

// The comment line (line 2): sets the box, the friction, the time and the step of `file`, and
// returns the columns of the particle lines.
std::vector<Column> read_comment_line(const LineReader& reader, const std::string& line,
                                      ExtxyzFile& file) {
  const auto pairs = parse_comment_line(reader, line);
  check_comment_keys(reader, pairs);
  Packing& p = file.packing;
  p.box = parse_cubic_lattice(reader, need_key(reader, pairs, "Lattice"));
  const auto columns = parse_properties(reader, need_key(reader, pairs, "Properties"));
  if (need_key(reader, pairs, "pbc") != "T T T") reader.fail("pbc must be \"T T T\"");
  file.extras.time = need_finite(reader, need_key(reader, pairs, "Time"), "Time");
  file.extras.step = need_int(reader, need_key(reader, pairs, "step"), "step");
  p.friction = need_double(reader, need_key(reader, pairs, "friction"), "friction");
  if (!(p.friction >= 0))
    reader.fail("friction must be >= 0 or inf, found " + pairs.at("friction"));
  return columns;
}

// Every particle line holds at least two bytes per field: a count beyond what the file can
// hold is corrupt, and must be refused before it sizes any array.
void check_count_fits(const LineReader& reader, const std::string& path, std::int64_t count) {
  std::error_code size_error;
  const auto file_bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && static_cast<std::uintmax_t>(count) > file_bytes / 2)
    reader.fail("particle count " + std::to_string(count) + " cannot fit in a file of " +
                std::to_string(file_bytes) + " bytes");
}

// Room for n particles in every array the columns fill; the others stay empty.
void size_arrays(ExtxyzFile& file, const std::vector<Column>& columns, std::size_t n) {
  Packing& p = file.packing;
  p.position.resize(n);
  p.radius.resize(n);
  for (const Column& c : columns) {
    if (c.name == "mass") p.mass.resize(n);
    if (c.name == "velo") p.velocity.resize(n);
    if (c.name == "omega") file.extras.omega.resize(n);
    if (c.name == "force") file.extras.force.resize(n);
  }
}

// The fields of one particle line, taken in Properties order.
struct ParticleFields {
  const LineReader& reader;
  std::vector<std::string_view> fields;
  std::size_t f = 0;

  std::string_view next() { return fields[f++]; }

  // A start file feeds the integrator: NaN or inf anywhere would only surface later as a
  // confusing "unstable" run.
  Vec vec(const std::string& what) {
    Vec v;
    for (double& x : v) x = need_finite(reader, next(), what);
    return v;
  }
};

// Column c of particle i, from its next fields.
void read_column(const Column& c, std::size_t i, ParticleFields& in, ExtxyzFile& file) {
  const LineReader& reader = in.reader;
  Packing& p = file.packing;
  if (c.name == "id") {
    const std::int64_t id = need_int(reader, in.next(), "id");
    if (id != static_cast<std::int64_t>(i)) {
      reader.fail("id " + std::to_string(id) + " where " + std::to_string(i) +
                  " was expected (ids must be 0..N-1 in order)");
    }
  } else if (c.name == "pos") {
    p.position[i] = in.vec("pos");
    for (double x : p.position[i])
      if (!std::isfinite(x))
        reader.fail("position of particle " + std::to_string(i) + " is not finite");
  } else if (c.name == "radius") {
    p.radius[i] = need_double(reader, in.next(), "radius");
    if (!(p.radius[i] > 0) || !std::isfinite(p.radius[i]))
      reader.fail("radius of particle " + std::to_string(i) + " must be finite and > 0");
  } else if (c.name == "mass") {
    p.mass[i] = need_finite(reader, in.next(), "mass");
  } else if (c.name == "velo") {
    p.velocity[i] = in.vec("velo");
  } else if (c.name == "omega") {
    file.extras.omega[i] = in.vec("omega");
  } else if (c.name == "force") {
    file.extras.force[i] = in.vec("force");
  }
}

// Particle i from its line, which must hold exactly `width` fields.
void read_particle(const LineReader& reader, const std::string& line, std::size_t i,
                   const std::vector<Column>& columns, std::size_t width, ExtxyzFile& file) {
  ParticleFields in{reader, split_whitespace(line)};
  if (in.fields.size() != width) {
    reader.fail("expected " + std::to_string(width) + " fields, found " +
                std::to_string(in.fields.size()));
  }
  for (const Column& c : columns) read_column(c, i, in, file);
}

}  // namespace

void write_extxyz(const std::string& path, const Packing& packing, const ExtxyzExtras& extras) {
  check_packing(packing);
  const std::size_t n = packing.size();
  if (!extras.omega.empty() && extras.omega.size() != n) {
    throw std::invalid_argument("write_extxyz: omega has " + std::to_string(extras.omega.size()) +
                                " entries for " + std::to_string(n) + " particles");
  }
  if (!extras.force.empty() && extras.force.size() != n) {
    throw std::invalid_argument("write_extxyz: force has " + std::to_string(extras.force.size()) +
                                " entries for " + std::to_string(n) + " particles");
  }
  const bool has_mass = !packing.mass.empty();
  const bool has_velocity = !packing.velocity.empty();
  const bool has_omega = !extras.omega.empty();
  const bool has_force = !extras.force.empty();
  contract::write_file_atomically(path, [&](std::ostream& out) {
    const std::string l = format_double(packing.box);
    out << n << '\n';
    out << "Lattice=\"" << l << " 0.0 0.0 0.0 " << l << " 0.0 0.0 0.0 " << l << "\" ";
    out << "Properties=id:I:1:pos:R:3:radius:R:1";
    if (has_mass) out << ":mass:R:1";
    if (has_velocity) out << ":velo:R:3";
    if (has_omega) out << ":omega:R:3";
    if (has_force) out << ":force:R:3";
    out << " pbc=\"T T T\" Time=" << format_double(extras.time) << " step=" << extras.step
        << " friction=" << format_double(packing.friction) << '\n';
    for (std::size_t i = 0; i < n; ++i) {
      out << i;
      put_vec(out, packing.position[i]);
      out << ' ' << format_double(packing.radius[i]);
      if (has_mass) out << ' ' << format_double(packing.mass[i]);
      if (has_velocity) put_vec(out, packing.velocity[i]);
      if (has_omega) put_vec(out, extras.omega[i]);
      if (has_force) put_vec(out, extras.force[i]);
      out << '\n';
    }
  });
}

ExtxyzFile read_extxyz(const std::string& path) {
  LineReader reader(path);
  std::string line;
  if (!reader.next(line)) reader.fail("empty file, expected the particle count");
  const std::int64_t count = need_int(reader, line, "particle count");
  if (count < 0) reader.fail("negative particle count " + line);
  if (!reader.next(line)) reader.fail("missing the comment line (Lattice=..., Properties=...)");
  ExtxyzFile file;
  const auto columns = read_comment_line(reader, line, file);
  check_count_fits(reader, path, count);
  const auto n = static_cast<std::size_t>(count);
  std::size_t width = 0;
  for (const Column& c : columns) width += c.width;
  size_arrays(file, columns, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!reader.next(line)) {
      reader.fail("file ends after " + std::to_string(i) + " of " + std::to_string(n) +
                  " particle lines");
    }
    read_particle(reader, line, i, columns, width, file);
  }
  while (reader.next(line)) {
    if (!split_whitespace(line).empty()) {
      reader.fail("unexpected content after the " + std::to_string(n) +
                  " particle lines (only one frame is supported)");
    }
  }
  return file;
}

void write_contacts_csv(const std::string& path, const Packing& packing) {
  check_packing(packing);
  contract::write_file_atomically(path, [&](std::ostream& out) {
    out << kContactsHeader << '\n';
    for (const Contact& c : packing.contacts) {
      out << c.i << ',' << c.j;
      for (double x : c.branch) out << ',' << format_double(x);
      out << ',' << format_double(c.overlap);
      for (double x : c.fn) out << ',' << format_double(x);
      for (double x : c.ft) out << ',' << format_double(x);
      out << '\n';
    }
  });
}

void read_contacts_csv(const std::string& path, Packing& packing) {
  LineReader reader(path);
  std::string line;
  if (!reader.next(line)) reader.fail("empty file, expected the header");
  if (line != kContactsHeader) {
    reader.fail("header must be '" + std::string(kContactsHeader) + "', found '" + line + "'");
  }
  const auto n = static_cast<std::int64_t>(packing.size());
  std::vector<Contact> contacts;
  while (reader.next(line)) {
    const auto fields = split(line, ',');
    if (fields.size() != 12) {
      reader.fail("expected 12 comma-separated fields, found " + std::to_string(fields.size()));
    }
    Contact c;
    c.i = need_int(reader, fields[0], "i");
    c.j = need_int(reader, fields[1], "j");
    if (c.i < 0 || c.i >= n || c.j < 0 || c.j >= n || c.i == c.j) {
      reader.fail("contact joins particles " + std::to_string(c.i) + " and " + std::to_string(c.j) +
                  ", but there are " + std::to_string(n) + " particles (0-based, ends distinct)");
    }
    static const char* names[] = {"branch_x", "branch_y", "branch_z", "overlap", "fn_x",
                                  "fn_y",     "fn_z",     "ft_x",     "ft_y",    "ft_z"};
    double v[10];
    for (int k = 0; k < 10; ++k) v[k] = need_finite(reader, fields[2 + k], names[k]);
    c.branch = {v[0], v[1], v[2]};
    c.overlap = v[3];
    c.fn = {v[4], v[5], v[6]};
    c.ft = {v[7], v[8], v[9]};
    contacts.push_back(c);
  }
  packing.contacts = std::move(contacts);
}

}  // namespace jamlab::measure
