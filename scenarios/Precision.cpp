#include "scenarios/Precision.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "scenarios/Suggestion.hpp"

namespace cropline::scenarios {

nlohmann::json Precision::Outcome::json() const {
  return {{"kpi", kpi},
          {"half_width", half_width},
          {"max_replications", max_replications},
          {"reached", reached}};
}

std::string Precision::Outcome::text(std::string_view what, std::uint64_t replications) const {
  return fmt::format("  run to {}{} +- {:g}: {} {} replications{}\n", what, kpi, half_width,
                     reached ? "reached with" : "NOT reached within", replications,
                     reached ? "" : " (--max-replications)");
}

void Precision::check(std::string_view what) const {
  if (!models::KpiVocabulary::find(kpi)) {
    const auto guess = Suggestion::closest(kpi, models::KpiVocabulary::names());
    throw InputError(fmt::format("unknown KPI '{}' to run {}to a precision{}", kpi, what,
                                 guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
  }
  if (!(half_width > 0) || !std::isfinite(half_width)) {
    throw InputError(fmt::format("the half-width to run '{}' to must be a positive number", kpi));
  }
  if (max_replications < 2 || max_replications > std::uint64_t(models::Limits::kReplications)) {
    throw InputError(
        fmt::format("the most replications to run to a precision must be 2 to {}, not {}",
                    models::Limits::kReplications, max_replications));
  }
}

std::uint64_t Precision::first_round(std::uint64_t replications) const {
  return std::min(std::max<std::uint64_t>(2, replications), max_replications);
}

std::uint64_t Precision::next_round(std::uint64_t n, std::uint64_t step, double now,
                                    double level) const {
  const std::uint64_t least = std::min(max_replications, n + step);
  if (!std::isfinite(now) || n < 2 || least >= max_replications) return least;
  // The spread of one run that `now` implies, t(n - 1) s / sqrt(n) = now; then the fewest runs
  // whose interval, t(m - 1) s / sqrt(m), is within the target. That falls with m, so the
  // fewest is found by halving.
  const auto width = [&](std::uint64_t m) {
    return engine::ConfidenceInterval::t_quantile(level, m - 1) / std::sqrt(double(m));
  };
  const double spread = now / width(n);
  std::uint64_t lo = least, hi = max_replications;
  if (spread * width(hi) > half_width) return hi;
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (spread * width(mid) <= half_width) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

}  // namespace cropline::scenarios
