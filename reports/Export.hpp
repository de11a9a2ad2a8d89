#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/Trace.hpp"
#include "reports/OutputFile.hpp"

namespace cropline::reports {

// The store's tables for people who analyse elsewhere: per point (every KPI's mean and 95 %
// interval, with the point's study and swept values), per run (every KPI of every run), or
// wide (one row per point: its swept values as columns, then each KPI's mean, low and high).
// Numbers carry ten significant digits, so that 1602.9 prints as 1602.9 and not as the
// 1602.9000000000003 a sum of doubles leaves.
class Export {
 public:
  enum class Format { csv, json };
  // states: each machine's mean share of each state over a point's runs, with their count.
  enum class Table { points, runs, states, wide };

  // Hands the table's text to `put` a block at a time as it is read from the store, so that
  // its length is bounded by the disk and not by memory. With `batch`, only the points that
  // batch ran (ResultStore::rows).
  static void write(const std::string& db_path, Table table, Format format,
                    const OutputFile::Writer& put, std::optional<std::int64_t> batch = {});
  // An activity trace as CSV, a row at a time, so that a long run's trace is written as the
  // run goes rather than held: the header start_s,end_s,resource,activity,item, then a row
  // for each record.
  static std::string trace_csv_header();
  static std::string trace_csv_row(const engine::TraceRecord& r);
};

}  // namespace cropline::reports
