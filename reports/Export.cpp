#include "reports/Export.hpp"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <nlohmann/json.hpp>

namespace cropline::reports {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string Export::write(const std::string& db_path, Table table, Format format) {
  SQLite::Database db(db_path, SQLite::OPEN_READONLY);
  const char* sql =
      table == Table::points
          ? "SELECT s.study, s.hash, s.swept_values, p.name, p.n, p.mean, p.stddev, p.half_width, "
            "p.ci_low, p.ci_high FROM point_kpis p JOIN scenarios s ON s.id = p.scenario_id "
            "ORDER BY s.study, s.id, p.name"
          : "SELECT study, hash, swept_values, replication, seed, name, value FROM run_kpis "
            "ORDER BY study, hash, replication, name";
  SQLite::Statement q(db, sql);
  const int n = q.getColumnCount();
  if (format == Format::csv) {
    std::string out;
    for (int c = 0; c < n; ++c) {
      if (c) out += ',';
      out += q.getColumnName(c);
    }
    out += '\n';
    while (q.executeStep()) {
      for (int c = 0; c < n; ++c) {
        const SQLite::Column col = q.getColumn(c);
        std::string v;
        if (col.isNull()) {
          v = "";
        } else if (col.isFloat()) {
          v = nlohmann::json(col.getDouble()).dump();  // shortest text that reads back exactly
        } else {
          v = col.getString();
        }
        if (c) out += ',';
        out += csv_field(v);
      }
      out += '\n';
    }
    return out;
  }
  nlohmann::json rows = nlohmann::json::array();
  while (q.executeStep()) {
    nlohmann::json row;
    for (int c = 0; c < n; ++c) {
      const SQLite::Column col = q.getColumn(c);
      const std::string name = q.getColumnName(c);
      if (col.isNull()) {
        row[name] = nullptr;
      } else if (col.isFloat()) {
        row[name] = col.getDouble();
      } else if (col.isInteger()) {
        row[name] = col.getInt64();
      } else if (name == "swept_values") {
        row[name] = nlohmann::json::parse(col.getString());
      } else {
        row[name] = col.getString();
      }
    }
    rows.push_back(std::move(row));
  }
  return rows.dump(2) + "\n";
}

}  // namespace cropline::reports
