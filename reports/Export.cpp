#include "reports/Export.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/CsvWriter.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {

namespace {

// Ten significant digits, as JSON: the shortest text for what the value carries.
nlohmann::json rounded(double x) {
  if (!std::isfinite(x)) return nullptr;
  return nlohmann::json::parse(fmt::format("{:.10g}", x));
}

// One row per point: study, hash, each swept parameter, then <kpi>.mean, .low and .high.
ResultStore::Rows widen(const ResultStore::Rows& long_rows) {
  const auto col = [&](std::string_view name) {
    return static_cast<std::size_t>(
        std::find(long_rows.columns.begin(), long_rows.columns.end(), name) -
        long_rows.columns.begin());
  };
  const std::size_t study = col("study"), hash = col("hash"), swept = col("swept_values"),
                    name = col("name"), mean = col("mean"), low = col("ci_low"),
                    high = col("ci_high");
  std::vector<std::string> params, kpis, order;
  std::map<std::string, nlohmann::json> points;  // by hash
  for (const auto& r : long_rows.values) {
    const std::string h = r[hash].get<std::string>();
    auto [it, fresh] = points.try_emplace(h, nlohmann::json::object());
    nlohmann::json& p = it->second;
    if (fresh) {
      order.push_back(h);
      p["study"] = r[study];
      p["hash"] = r[hash];
      const nlohmann::json values = nlohmann::json::parse(r[swept].get<std::string>());
      for (const auto& [k, v] : values.items()) {
        if (std::find(params.begin(), params.end(), k) == params.end()) params.push_back(k);
        p[k] = v;
      }
    }
    const std::string k = r[name].get<std::string>();
    if (std::find(kpis.begin(), kpis.end(), k) == kpis.end()) kpis.push_back(k);
    p[k + ".mean"] = r[mean];
    p[k + ".low"] = r[low];
    p[k + ".high"] = r[high];
  }
  ResultStore::Rows out;
  out.columns = {"study", "hash"};
  out.columns.insert(out.columns.end(), params.begin(), params.end());
  for (const std::string& k : kpis) {
    for (const char* part : {".mean", ".low", ".high"}) out.columns.push_back(k + part);
  }
  for (const std::string& h : order) {
    const nlohmann::json& p = points.at(h);
    std::vector<nlohmann::json> row;
    for (const std::string& c : out.columns) row.push_back(p.value(c, nlohmann::json()));
    out.values.push_back(std::move(row));
  }
  return out;
}

}  // namespace

std::string Export::write(const std::string& db_path, Table table, Format format) {
  ResultStore store(db_path, ResultStore::Access::read);
  const ResultStore::Rows rows = table == Table::points ? store.point_rows()
                                 : table == Table::runs ? store.run_rows()
                                                        : widen(store.point_rows());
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
          out += rounded(v.get<double>()).dump();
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
      const nlohmann::json& v = row[c];
      j[rows.columns[c]] = rows.columns[c] == "swept_values"
                               ? nlohmann::json::parse(v.get<std::string>())
                           : v.is_number_float() ? rounded(v.get<double>())
                                                 : v;
    }
    out.push_back(std::move(j));
  }
  return out.dump(2) + "\n";
}

std::string Export::trace_csv_header() {
  return "start_s,end_s,resource,activity,item\n";
}

std::string Export::trace_csv_row(const engine::TraceRecord& r) {
  return fmt::format("{:.9f},{:.9f},{},{},{}\n", r.start.to_seconds(), r.end.to_seconds(),
                     CsvWriter::text(r.resource), CsvWriter::text(r.activity), r.item);
}

}  // namespace cropline::reports
