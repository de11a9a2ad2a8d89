#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace cropline::reports {

// One self-contained HTML file for a batch of a results store: its provenance, the KPI table
// per point with 95 % intervals, throughput and good items per hour against each swept
// parameter (error bars), the Gantt chart of one cycle per crop cell, machine state shares,
// the failure Pareto per study, and the calibration against the papers. Charts are Vega-Lite
// specifications rendered by the inlined Vega libraries, with tooltips; the file needs no
// network. Without a batch id, the latest batch.
class Report {
 public:
  static std::string html(const std::string& db_path, std::optional<std::int64_t> batch = {});
};

}  // namespace cropline::reports
