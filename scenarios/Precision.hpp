#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace cropline::scenarios {

// A precision to run to (`run --half-width`, `compare --half-width`): a KPI's 95 % half-width
// at most `half_width`, in the KPI's unit, with at most `max_replications` replications.
// Replications are added in rounds, and run r is the same run however many are run.
struct Precision {
  std::string kpi;
  double half_width = 0;
  std::uint64_t max_replications = 1000;

  // What came of it.
  struct Outcome {
    std::string kpi;
    double half_width = 0;
    std::uint64_t max_replications = 0;
    bool reached = false;
    nlohmann::json json() const;
    // "  run to {what}good_per_h +- 0.5: reached with 36 replications\n", or not reached.
    std::string text(std::string_view what, std::uint64_t replications) const;
  };

  // Throws InputError for a KPI the vocabulary does not have (with a suggestion), a
  // half-width that is not a positive number, and a maximum outside 2 .. the replication
  // limit; `what` is what is run to it ("", "the difference ").
  void check(std::string_view what) const;
  // The first round: the scenario's replications, but at least two for an interval.
  std::uint64_t first_round(std::uint64_t replications) const;
  // The round after `n` replications gave a half-width of `now` at `level`, for a first round
  // of `step`: the fewest replications whose Student t interval the spread that `now` implies
  // would bring within the target, at least `step` more, at most `max_replications`.
  std::uint64_t next_round(std::uint64_t n, std::uint64_t step, double now,
                           double level = 0.95) const;
  Outcome outcome(bool reached) const { return {kpi, half_width, max_replications, reached}; }
};

}  // namespace cropline::scenarios
