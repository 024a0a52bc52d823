#include <spdlog/spdlog.h>

#include <iostream>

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

int export_command(const std::filesystem::path& file, const std::string& table) {
  std::unique_ptr<Db> db = open_existing_or_log(file);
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
  Statement q(*db, "SELECT * FROM \"" + table + "\"");
  for (int i = 0; i < q.columns(); ++i) std::cout << (i ? "," : "") << csv_field(q.column_name(i));
  std::cout << "\n";
  while (q.step()) {
    for (int i = 0; i < q.columns(); ++i) {
      std::string v;
      if (!q.is_null(i)) v = q.text(i);
      std::cout << (i ? "," : "") << csv_field(v);
    }
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace jamlab::orch
