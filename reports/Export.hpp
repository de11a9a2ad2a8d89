#pragma once

#include <string>

#include "engine/Trace.hpp"

namespace cropline::reports {

// The store's tables for people who analyse elsewhere: per point (every KPI's mean and 95 %
// interval, with the point's study and swept values) or per run (every KPI of every run).
class Export {
 public:
  enum class Format { csv, json };
  enum class Table { points, runs };

  static std::string write(const std::string& db_path, Table table, Format format);
  // An activity trace as CSV: start_s,end_s,resource,activity,item.
  static std::string trace_csv(const engine::Trace& trace);
};

}  // namespace cropline::reports
