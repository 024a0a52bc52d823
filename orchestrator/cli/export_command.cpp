#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"
#include "store/table_export.hpp"

namespace jamlab::orch {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// False, after saying which names would do, when the database has no such table or view.
bool known_table(Db& db, const std::string& table) {
  if (has_table(db, table)) return true;
  std::string have;
  for (const std::string& name : table_names(db)) have += (have.empty() ? "" : ", ") + name;
  spdlog::error("--table: '{}': no such table or view (have: {})", table, have);
  return false;
}

nlohmann::ordered_json json_value(const TableCell& c) {
  switch (c.kind) {
    case TableCell::Kind::null:
      return nullptr;
    case TableCell::Kind::integer:
      return c.integer;
    case TableCell::Kind::real:
      return c.real;
    default:
      return c.text;
  }
}

// An array of objects, one a row, keyed by column name.
void write_json(TableScan& scan, std::ostream& os) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  while (scan.next()) {
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < scan.columns().size(); ++i)
      row[scan.columns()[i]] = json_value(scan.row()[i]);
    rows.push_back(std::move(row));
  }
  os << rows.dump(2) << "\n";
}

// A header line of column names, then one line a row; NULL is an empty field.
void write_csv(TableScan& scan, std::ostream& os) {
  for (std::size_t i = 0; i < scan.columns().size(); ++i)
    os << (i ? "," : "") << csv_field(scan.columns()[i]);
  os << "\n";
  while (scan.next()) {
    for (std::size_t i = 0; i < scan.row().size(); ++i)
      os << (i ? "," : "") << csv_field(scan.row()[i].text);
    os << "\n";
  }
}

}  // namespace

int export_command(const std::filesystem::path& db_file, const std::string& table,
                   const std::string& format, const std::filesystem::path& out) {
  std::unique_ptr<Db> db = open_existing_or_log(db_file);
  if (!db) return kExitError;
  if (!known_table(*db, table)) return kExitError;
  std::ofstream file;
  if (!out.empty()) {
    file.open(out, std::ios::binary | std::ios::trunc);
    if (!file) {
      spdlog::error("--out: {}: cannot write the file", out.string());
      return kExitError;
    }
  }
  std::ostream& os = out.empty() ? std::cout : file;
  TableScan scan(*db, table);
  if (format == "json")
    write_json(scan, os);
  else
    write_csv(scan, os);
  os.flush();
  if (!os) {
    spdlog::error("--out: {}: write failed", out.empty() ? "stdout" : out.string());
    return kExitError;
  }
  return kExitOk;
}

}  // namespace jamlab::orch
