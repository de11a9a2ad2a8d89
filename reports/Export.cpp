#include "reports/Export.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/CsvWriter.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {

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
        if (c) out += ',';
        if (v.is_string()) {
          out += CsvWriter::text(v.get<std::string>());
        } else if (v.is_number_float()) {
          out += CsvWriter::number(v.get<double>());
        } else if (!v.is_null()) {
          out += v.dump();
        }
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

std::string Export::trace_csv(const engine::Trace& trace) {
  std::string out = "start_s,end_s,resource,activity,item\n";
  for (const auto& r : trace.records()) {
    out += fmt::format("{:.9f},{:.9f},{},{},{}\n", r.start.to_seconds(), r.end.to_seconds(),
                       CsvWriter::text(r.resource), CsvWriter::text(r.activity), r.item);
  }
  return out;
}

}  // namespace cropline::reports
