#pragma once

#include <string>

namespace cropline::reports {

// The store's tables for people who analyse elsewhere: per point (every KPI's mean and 95 %
// interval, with the point's study and swept values) or per run (every KPI of every run).
class Export {
 public:
  enum class Format { csv, json };
  enum class Table { points, runs };

  static std::string write(const std::string& db_path, Table table, Format format);
};

}  // namespace cropline::reports
