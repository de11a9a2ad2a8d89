#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/ConfidenceInterval.hpp"
#include "models/line/LineResult.hpp"

namespace cropline::models {

// The names of the KPIs, for code that asks for one (the report, the optimiser's default);
// everything else about them is in KpiVocabulary.
namespace kpi {
inline constexpr std::string_view throughput_per_h = "throughput_per_h";
inline constexpr std::string_view wip = "wip";
inline constexpr std::string_view time_in_system_s = "time_in_system_s";
inline constexpr std::string_view completed = "completed";
inline constexpr std::string_view scrapped = "scrapped";
inline constexpr std::string_view units_per_h = "units_per_h";
inline constexpr std::string_view reworked = "reworked";
inline constexpr std::string_view failed_to = "failed_to";  // failed_to.<destination>
inline constexpr std::string_view attempts_per_h = "attempts_per_h";
inline constexpr std::string_view good_per_h = "good_per_h";
inline constexpr std::string_view success_rate = "success_rate";
inline constexpr std::string_view cycle_time_s = "cycle_time_s";
inline constexpr std::string_view failures = "failures";      // failures.<kind>
inline constexpr std::string_view quality = "quality";        // quality.<outcome>
inline constexpr std::string_view buffer = "buffer";          // buffer.<name>.<statistic>
inline constexpr std::string_view crew = "crew";              // crew.<name>.utilisation
inline constexpr std::string_view items = "items";            // items.<source or sink>
inline constexpr std::string_view item_class = "class";       // class.<attribute>.<value>
inline constexpr std::string_view resolution = "resolution";  // resolution.<fitted KPI>
}  // namespace kpi

// One KPI (or family of KPIs, such as failures.<kind>) as the results carry it.
struct KpiDefinition {
  enum class Scope { every_line, crop_cells };
  // How the values of the replications combine: every KPI is a mean over replications with a
  // Student t interval; a share is also bounded to [0, 1].
  enum class Kind { level, share };

  std::string_view name;
  std::string_view unit;
  std::string_view description;
  Scope scope;
  Kind kind;
  bool family = false;  // the name is a prefix: failures.not_picked, quality.lossless
};

// The one declaration of the KPIs: what the runner computes, what [output] kpis, a stopping
// rule and the optimiser's constraints may name, what the report shows and docs/kpis.md lists.
class KpiVocabulary {
 public:
  static std::span<const KpiDefinition> all();
  // The definition a name belongs to: a KPI by its name, a family member by its prefix
  // ("failures.not_grasped" -> failures); nullptr for an unknown name.
  static const KpiDefinition* find(std::string_view name);
  // The names a scenario's [output] kpis may list: every KPI and family.
  static std::vector<std::string> names();
  // The member of a family a name is ("not_picked" of failures.not_picked), if it is one.
  static std::optional<std::string_view> member(std::string_view name, std::string_view family);

  // The KPIs of one run, in vocabulary order (families in the order of their members),
  // restricted to `wanted` (names from names(); every KPI when empty). Crop-cell KPIs only for
  // a line with a crop cell; a KPI undefined in the run (a mean of nothing) is absent.
  static std::vector<std::pair<std::string, double>> values(const LineResult& r,
                                                            const std::vector<std::string>& wanted);

  // The values a KPI can take: every KPI is at least 0; a share (and a quality outcome that is
  // one) at most 1, a percentage at most 100. Intervals are clipped to it.
  static std::pair<double, double> range(std::string_view name);

  // A KPI's interval over runs, widened by twice the mean of its runs' resolutions (the
  // standard errors of the fit it comes from, resolution.<name>) where it has them: the window
  // resolves a fixed cycle only so finely, and the interval must hold the exact value.
  static engine::ConfidenceInterval resolved(engine::ConfidenceInterval ci,
                                             std::span<const double> resolutions);
  // The same for KPI `name`, its resolutions looked up among every KPI's values by run.
  static engine::ConfidenceInterval resolved(
      engine::ConfidenceInterval ci, const std::string& name,
      const std::map<std::string, std::vector<std::pair<std::uint64_t, double>>>& by_name);

  // The glossary as Markdown (docs/kpis.md is this text; a test keeps them equal).
  static std::string markdown();
};

}  // namespace cropline::models
