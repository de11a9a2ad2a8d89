#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/Time.hpp"
#include "models/line/RunOptions.hpp"

namespace cropline::scenarios {

// How a scenario is run: an observation window of a horizon or an item count after a
// warm-up, repeated over independent replications of one master seed.
struct RunSpec {
  std::optional<engine::Time> horizon;
  std::optional<std::uint64_t> items;
  engine::Time warmup;
  std::uint64_t replications = 10;
  std::uint64_t seed = 1;
  // A nested design for the uncertainty the calibration data leave: `outer_draws` draws of
  // the calibrated parameters from their posterior, `replications` runs at each; run r uses
  // draw r mod outer_draws, so that adding replications adds runs at every draw.
  bool parameter_uncertainty = false;
  std::uint64_t outer_draws = 40;
  // Every crop cell succeeds at every attempt and no machine breaks down, so that a cell's
  // run can be checked against its analytic cycle (see scheduling/).
  bool deterministic = false;
  // Fitted from the user's own trials ([calibration]); the papers' when null.
  std::shared_ptr<const models::CalibrationSet> calibrations;

  // Whether the run's end, the warm-up and then the horizon, is a time of the clock: each is
  // below 2^63 ns, but their sum need not be.
  bool ends_within_the_clock() const {
    return !horizon || warmup.ticks() <= engine::Time::max().ticks() - horizon->ticks();
  }
  // The observation window as a user would write it: "8 h after a warm-up of 5 min".
  std::string window() const;
  // A duration in the largest of h, min and s that holds it whole ("90 min"), otherwise in
  // seconds to the nanosecond.
  static std::string duration(engine::Time t);
  // How many runs `replications` replications are: one each, or one at every posterior draw.
  std::uint64_t runs(std::uint64_t replications_per_draw) const {
    return parameter_uncertainty ? replications_per_draw * outer_draws : replications_per_draw;
  }
  std::uint64_t runs() const { return runs(replications); }
  // The options of run r: its posterior draw, of every parameter group or of those given.
  models::RunOptions options(std::uint64_t run = 0, models::ParameterGroups groups =
                                                        models::ParameterGroups::all()) const {
    return {deterministic, parameter_uncertainty, parameter_uncertainty ? run % outer_draws : 0,
            groups, calibrations};
  }
};

}  // namespace cropline::scenarios
