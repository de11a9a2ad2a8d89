#include "models/calibration/TrialSchema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/calibration/CsvError.hpp"
#include "models/calibration/EmbeddedData.hpp"

namespace cropline::models {
namespace {

constexpr double kRateTolerancePct = 0.1;

// The checks of one user table against the paper's, each throwing at the offending field.
class Checker {
 public:
  Checker(std::string_view table, const CsvTable& user)
      : table_(table),
        paper_(EmbeddedData::file(std::string(table) + ".csv"), std::string(table)),
        user_(user) {}

  void shape(const std::vector<const char*>& keys) {
    const auto& want = paper_.columns();
    const auto& got = user_.columns();
    for (std::size_t i = 0; i < std::max(want.size(), got.size()); ++i) {
      if (i < want.size() && i < got.size() && want[i] == got[i]) continue;
      const std::size_t col = i < got.size() ? user_.header_column(i) : 1;
      throw CsvError(user_.header_line(), col,
                     fmt::format("expected the columns of models/data/{}.csv, in its order: {}; "
                                 "column {} is {}",
                                 table_, fmt::join(want, ","), i + 1,
                                 i < got.size() ? fmt::format("'{}'", got[i]) : "missing"));
    }
    if (user_.rows() != paper_.rows()) {
      const std::size_t line =
          user_.rows() == 0 ? user_.header_line() : user_.line_of(user_.rows() - 1);
      throw CsvError(line, 1,
                     fmt::format("expected {} rows, one for each row of the paper's table (the "
                                 "same levels, repeated on your machine), found {}",
                                 paper_.rows(), user_.rows()));
    }
    for (std::size_t r = 0; r < user_.rows(); ++r) {
      for (const char* k : keys) {
        const std::string& want_v = paper_.text(r, k);
        const std::string& got_v = user_.text(r, k);
        if (same(want_v, got_v)) continue;
        throw CsvError(user_.line_of(r), user_.column_of(r, k),
                       fmt::format("expected {} '{}' in row {}, as in the paper's table (rows "
                                   "keep the paper's levels and order), found '{}'",
                                   k, want_v, r + 1, got_v));
      }
    }
  }

  // A whole number of trials or outcomes, from `low` to `high`.
  double count(std::size_t r, const char* column, double low, double high,
               const std::string& high_is) {
    const double v = user_.number(r, column);
    if (v != std::floor(v) || v < low || v > high) {
      throw CsvError(user_.line_of(r), user_.column_of(r, column),
                     fmt::format("'{}' must be a whole number from {:.0f} to {:.0f}{}, found '{}'",
                                 column, low, high, high_is, user_.text(r, column)));
    }
    return v;
  }

  // A printed rate in percent that must agree with the counts.
  void rate(std::size_t r, const char* column, double implied_pct, const std::string& from) {
    const double v = user_.number(r, column);
    if (std::abs(v - implied_pct) > kRateTolerancePct) {
      throw CsvError(user_.line_of(r), user_.column_of(r, column),
                     fmt::format("'{}' is {} but {} give {:.2f} %", column, user_.text(r, column),
                                 from, implied_pct));
    }
  }

  void percentage(std::size_t r, const char* column) {
    const double v = user_.number(r, column);
    if (!(v > 0 && v <= 100)) {
      throw CsvError(user_.line_of(r), user_.column_of(r, column),
                     fmt::format("'{}' must be a percentage above 0 and at most 100, found '{}'",
                                 column, user_.text(r, column)));
    }
  }

  std::size_t rows() const { return user_.rows(); }

 private:
  // Keys compare as numbers where both are numbers (20 and 20.0 are one level).
  static bool same(const std::string& a, const std::string& b) {
    if (a == b) return true;
    double x = 0, y = 0;
    const auto ra = std::from_chars(a.data(), a.data() + a.size(), x);
    const auto rb = std::from_chars(b.data(), b.data() + b.size(), y);
    return ra.ec == std::errc() && rb.ec == std::errc() && ra.ptr == a.data() + a.size() &&
           rb.ptr == b.data() + b.size() && x == y;
  }

  std::string table_;
  CsvTable paper_;
  const CsvTable& user_;
};

void fixed_trials(Checker& c, const char* successes, double trials) {
  for (std::size_t r = 0; r < c.rows(); ++r) {
    const double s = c.count(r, successes, 0, trials, " (the paper's grabs a level)");
    c.rate(r, "success_rate_pct", 100 * s / trials,
           fmt::format("{:.0f} successes of {:.0f}", s, trials));
  }
}

using Check = std::function<void(Checker&)>;

const std::vector<std::pair<std::string, Check>>& checks() {
  static const std::vector<std::pair<std::string, Check>> all = {
      {"kale_grab_success_by_position",
       [](Checker& c) {
         c.shape({"position"});
         fixed_trials(c, "successes_if_60", 60);
       }},
      {"kale_grab_success_by_inclination",
       [](Checker& c) {
         c.shape({"inclination_min_deg", "inclination_max_deg"});
         fixed_trials(c, "successes_if_120", 120);
       }},
      {"kale_grab_success_by_finger_speed",
       [](Checker& c) {
         c.shape({"finger_speed_deg_s"});
         for (std::size_t r = 0; r < c.rows(); ++r) {
           const double n = c.count(r, "trials", 1, 1e6, "");
           const double s = c.count(r, "successes", 0, n, " (the trials)");
           c.rate(r, "success_rate_pct", 100 * s / n,
                  fmt::format("{:.0f} successes of {:.0f}", s, n));
         }
       }},
      {"broccoli_success_by_diameter",
       [](Checker& c) {
         c.shape({"group", "diameter_min_mm", "diameter_max_mm"});
         for (std::size_t r = 0; r < c.rows(); ++r) {
           const double n = c.count(r, "picks", 1, 1e6, "");
           const double s = c.count(r, "successes", 0, n, " (the picks)");
           c.count(r, "failures", n - s, n - s, " (picks less successes)");
           c.rate(r, "success_rate_pct", 100 * s / n,
                  fmt::format("{:.0f} successes of {:.0f}", s, n));
           c.count(r, "height_over_12cm", 0, n, " (the picks)");
         }
       }},
      {"seedling_transplant_performance",
       [](Checker& c) {
         c.shape({"tray_cells", "crop"});
         for (std::size_t r = 0; r < c.rows(); ++r) {
           const double fed = c.count(r, "fed", 1, 1e7, "");
           double failed = 0;
           for (const char* m : {"pickup_failures", "soil_lump_breakage", "seedling_damage",
                                 "discharge_failures"}) {
             failed += c.count(r, m, 0, fed - failed,
                               " (the seedlings fed less the failures "
                               "before it in the row)");
           }
           c.rate(r, "success_ratio_pct", 100 * (fed - failed) / fed,
                  fmt::format("{:.0f} fed and {:.0f} failed", fed, failed));
         }
       }},
      {"seedling_orthogonal_L9",
       [](Checker& c) {
         c.shape({"test", "frequency_per_min", "grasp_force_n", "penetration_depth_mm"});
         for (std::size_t r = 0; r < c.rows(); ++r) c.percentage(r, "integrity_rate_pct");
       }},
  };
  return all;
}

}  // namespace

const std::vector<std::string>& TrialSchema::tables() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, check] : checks()) out.push_back(name);
    return out;
  }();
  return names;
}

bool TrialSchema::replaceable(std::string_view table) {
  const auto& t = tables();
  return std::find(t.begin(), t.end(), table) != t.end();
}

void TrialSchema::check(std::string_view table, const CsvTable& user) {
  for (const auto& [name, run] : checks()) {
    if (name != table) continue;
    Checker c(table, user);
    run(c);
    return;
  }
  throw std::invalid_argument(fmt::format("no trial schema for table '{}'", table));
}

}  // namespace cropline::models
