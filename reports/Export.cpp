#include "reports/Export.hpp"

#include <nlohmann/json.hpp>

#include "reports/ResultStore.hpp"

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
  ResultStore store(db_path, ResultStore::Access::read);
  const ResultStore::Rows rows = table == Table::points ? store.point_rows() : store.run_rows();
  const std::size_t n = rows.columns.size();
  if (format == Format::csv) {
    std::string out;
    for (std::size_t c = 0; c < n; ++c) {
      if (c) out += ',';
      out += rows.columns[c];
    }
    out += '\n';
    for (const auto& row : rows.values) {
      for (std::size_t c = 0; c < n; ++c) {
        const nlohmann::json& v = row[c];
        // Reals as the shortest text that reads back exactly.
        const std::string text = v.is_null() ? "" : v.is_string() ? v.get<std::string>() : v.dump();
        if (c) out += ',';
        out += csv_field(text);
      }
      out += '\n';
    }
    return out;
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& row : rows.values) {
    nlohmann::json j;
    for (std::size_t c = 0; c < n; ++c) {
      j[rows.columns[c]] = rows.columns[c] == "swept_values"
                               ? nlohmann::json::parse(row[c].get<std::string>())
                               : row[c];
    }
    out.push_back(std::move(j));
  }
  return out.dump(2) + "\n";
}

}  // namespace cropline::reports
