#include "reports/Export.hpp"

#include <algorithm>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "reports/CsvWriter.hpp"
#include "reports/ResultStore.hpp"
#include "reports/TableText.hpp"

namespace cropline::reports {

namespace {

// The wide table in two readings of the long one: the first finds its columns (each swept
// parameter and KPI where it first appears), the second writes a row for each point. Rows
// of one point come together (the store orders them by scenario), so only one point is held.
void write_wide(ResultStore& store, TableText& text, std::optional<std::int64_t> batch) {
  std::size_t study = 0, hash = 0, swept = 0, name = 0, mean = 0, low = 0, high = 0;
  const auto find_columns = [&](const ResultStore::Columns& columns) {
    const auto col = [&](std::string_view c) {
      return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), c) -
                                      columns.begin());
    };
    study = col("study");
    hash = col("hash");
    swept = col("swept_values");
    name = col("name");
    mean = col("mean");
    low = col("ci_low");
    high = col("ci_high");
  };
  const auto add_new = [](std::vector<std::string>& names, const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  std::vector<std::string> params, kpis;
  std::string last_hash;
  store.rows(ResultStore::Table::points,
             {find_columns,
              [&](const ResultStore::Row& r) {
                if (r[hash] != last_hash) {
                  last_hash = r[hash].get<std::string>();
                  const auto values = nlohmann::json::parse(r[swept].get<std::string>());
                  for (const auto& item : values.items()) add_new(params, item.key());
                }
                add_new(kpis, r[name].get<std::string>());
              }},
             batch);
  ResultStore::Columns columns = {"study", "hash"};
  columns.insert(columns.end(), params.begin(), params.end());
  for (const std::string& k : kpis) {
    for (const char* part : {".mean", ".low", ".high"}) columns.push_back(k + part);
  }
  text.columns(columns);
  nlohmann::json point;  // the point being read, by column name
  ResultStore::Row row(columns.size());
  const auto write_point = [&] {
    if (point.is_null()) return;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      row[c] = point.value(columns[c], nlohmann::json());
    }
    text.row(row);
  };
  store.rows(ResultStore::Table::points,
             {find_columns,
              [&](const ResultStore::Row& r) {
                if (point.is_null() || point["hash"] != r[hash]) {
                  write_point();
                  point = nlohmann::json::object();
                  point["study"] = r[study];
                  point["hash"] = r[hash];
                  const auto values = nlohmann::json::parse(r[swept].get<std::string>());
                  for (const auto& item : values.items()) point[item.key()] = item.value();
                }
                const std::string k = r[name].get<std::string>();
                point[k + ".mean"] = r[mean];
                point[k + ".low"] = r[low];
                point[k + ".high"] = r[high];
              }},
             batch);
  write_point();
}

}  // namespace

void Export::write(const std::string& db_path, Table table, Format format,
                   const OutputFile::Writer& put, std::optional<std::int64_t> batch) {
  ResultStore store(db_path, ResultStore::Access::read);
  TableText text(format, put);
  const ResultStore::RowReader reader = {[&](const ResultStore::Columns& c) { text.columns(c); },
                                         [&](const ResultStore::Row& r) { text.row(r); }};
  store.read_as_one([&] {
    if (table == Table::wide) {
      write_wide(store, text, batch);
    } else {
      store.rows(table == Table::runs     ? ResultStore::Table::runs
                 : table == Table::states ? ResultStore::Table::states
                                          : ResultStore::Table::points,
                 reader, batch);
    }
  });
  text.finish();
}

std::string Export::trace_csv_header() {
  return "start_s,end_s,resource,activity,item\n";
}

std::string Export::trace_csv_row(const engine::TraceRecord& r) {
  return fmt::format("{:.9f},{:.9f},{},{},{}\n", r.start.to_seconds(), r.end.to_seconds(),
                     CsvWriter::text(r.resource), CsvWriter::text(r.activity), r.item);
}

}  // namespace cropline::reports
