#include "store/table_export.hpp"

namespace jamlab::orch {

bool has_table(Db& db, const std::string& name) {
  Statement q(db, "SELECT name FROM sqlite_master WHERE type IN ('table', 'view') AND name=?");
  q.bind(1, name);
  return q.step();
}

std::vector<std::string> table_names(Db& db) {
  Statement q(db,
              "SELECT name FROM sqlite_master WHERE type IN ('table', 'view')"
              " AND name NOT LIKE 'sqlite_%' ORDER BY name");
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.text(0));
  return out;
}

TableScan::TableScan(Db& db, const std::string& table)
    : query_(db, "SELECT * FROM \"" + table + "\"") {
  for (int i = 0; i < query_.columns(); ++i) columns_.push_back(query_.column_name(i));
  row_.resize(columns_.size());
}

bool TableScan::next() {
  if (!query_.step()) return false;
  for (int i = 0; i < static_cast<int>(row_.size()); ++i) {
    TableCell& c = row_[i];
    // The type is read before the text: converting a value to text may change what SQLite
    // reports as its type.
    switch (query_.type(i)) {
      case SQLITE_NULL:
        c.kind = TableCell::Kind::null;
        break;
      case SQLITE_INTEGER:
        c.kind = TableCell::Kind::integer;
        c.integer = query_.int64(i);
        break;
      case SQLITE_FLOAT:
        c.kind = TableCell::Kind::real;
        c.real = query_.real(i);
        break;
      default:
        c.kind = TableCell::Kind::text;
    }
    c.text = c.kind == TableCell::Kind::null ? std::string() : query_.text(i);
  }
  return true;
}

}  // namespace jamlab::orch
