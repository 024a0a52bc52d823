#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/open_database.hpp"

namespace jamlab::orch {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

int export_command(const std::filesystem::path& db_file, const std::string& table,
                   const std::string& format, const std::filesystem::path& out) {
  std::unique_ptr<Db> db = open_existing_or_log(db_file);
  if (!db) return kExitError;
  // The name goes into SQL text, so it must be one the database itself lists.
  Statement known(*db, "SELECT name FROM sqlite_master WHERE type IN ('table', 'view') AND name=?");
  known.bind(1, table);
  if (!known.step()) {
    Statement all(*db,
                  "SELECT group_concat(name, ', ') FROM (SELECT name FROM sqlite_master WHERE type"
                  " IN ('table', 'view') AND name NOT LIKE 'sqlite_%' ORDER BY name)");
    all.step();
    spdlog::error("--table: '{}': no such table or view (have: {})", table, all.text(0));
    return kExitError;
  }
  std::ofstream file;
  if (!out.empty()) {
    file.open(out, std::ios::binary | std::ios::trunc);
    if (!file) {
      spdlog::error("--out: {}: cannot write the file", out.string());
      return kExitError;
    }
  }
  std::ostream& os = out.empty() ? std::cout : file;
  Statement q(*db, "SELECT * FROM \"" + table + "\"");
  if (format == "json") {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    while (q.step()) {
      nlohmann::ordered_json row = nlohmann::ordered_json::object();
      for (int i = 0; i < q.columns(); ++i) {
        const std::string name = q.column_name(i);
        switch (q.type(i)) {
          case SQLITE_NULL:
            row[name] = nullptr;
            break;
          case SQLITE_INTEGER:
            row[name] = q.int64(i);
            break;
          case SQLITE_FLOAT:
            row[name] = q.real(i);
            break;
          default:
            row[name] = q.text(i);
        }
      }
      rows.push_back(std::move(row));
    }
    os << rows.dump(2) << "\n";
  } else {
    for (int i = 0; i < q.columns(); ++i) os << (i ? "," : "") << csv_field(q.column_name(i));
    os << "\n";
    while (q.step()) {
      for (int i = 0; i < q.columns(); ++i) {
        std::string v;
        if (!q.is_null(i)) v = q.text(i);
        os << (i ? "," : "") << csv_field(v);
      }
      os << "\n";
    }
  }
  os.flush();
  if (!os) {
    spdlog::error("--out: {}: write failed", out.empty() ? "stdout" : out.string());
    return kExitError;
  }
  return kExitOk;
}

}  // namespace jamlab::orch
