#pragma once
// Any table or view of the database, row by row with its values as SQLite holds them, for
// `jamlab export`. The name goes into SQL text, so only names the database itself lists are
// read.
#include <cstdint>
#include <string>
#include <vector>

#include "db/db.hpp"

namespace jamlab::orch {

// True when the database has a table or view of this name.
bool has_table(Db& db, const std::string& name);
// The tables and views, by name, less SQLite's own.
std::vector<std::string> table_names(Db& db);

struct TableCell {
  enum class Kind { null, integer, real, text };  // a blob reads as text
  Kind kind = Kind::null;
  std::int64_t integer = 0;
  double real = 0;
  std::string text;  // SQLite's text of the value, whatever its kind; empty for null
};

// SELECT * over one table or view, one row at a time, so a large table never sits in memory.
class TableScan {
 public:
  // Throws DbError when the table does not exist; check has_table first.
  TableScan(Db& db, const std::string& table);

  const std::vector<std::string>& columns() const { return columns_; }
  // Reads the next row into row(); false after the last.
  bool next();
  const std::vector<TableCell>& row() const { return row_; }

 private:
  Statement query_;
  std::vector<std::string> columns_;
  std::vector<TableCell> row_;
};

}  // namespace jamlab::orch
