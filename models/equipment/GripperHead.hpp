#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "engine/RandomStream.hpp"
#include "engine/Time.hpp"

namespace cropline::models {

// K grippers at a pitch on one head (K = 1 on the three published machines; the kale paper
// proposes several at the 100 mm hole pitch). All grippers close together; each gripper's
// outcome is drawn from the item's outcome model. What happens after a failed grasp:
// - retry: the failed grippers grasp again, up to max_retries more rounds, each round taking
//   the grasp time and the retry time (re-opening, re-positioning);
// - skip: the failed items are left where they are;
// - stop_for_clearing: the head stops for the clearing time, once per grasp that failed, and
//   the failed items are removed.
class GripperHead {
 public:
  enum class FailurePolicy { retry, skip, stop_for_clearing };

  struct Spec {
    std::string name;
    std::size_t grippers = 1;
    double pitch_m = 0.1;
    engine::Time grasp_time;
    engine::Time release_time;
    FailurePolicy policy = FailurePolicy::skip;
    std::size_t max_retries = 0;
    engine::Time clearing_time;
    engine::Time retry_time;  // added to each round after the first
  };

  // Outcome of one gripper's attempt: 0 for success, else a failure kind (1, 2, ...).
  using OutcomeModel =
      std::function<std::size_t(std::size_t gripper, std::size_t attempt, engine::RandomStream&)>;

  // A grasp of `items` items (at most K) as planned before it runs: outcomes and time.
  struct Grasp {
    std::vector<std::size_t> outcome;   // per item: 0 success, else the last failure kind
    std::vector<std::size_t> attempts;  // per item
    engine::Time duration;              // grasp rounds plus clearing
    std::size_t rounds = 0;
    bool cleared = false;
    std::size_t successes() const;
  };

  explicit GripperHead(Spec spec);

  Grasp grasp(std::size_t items, const OutcomeModel& model, engine::RandomStream& rng) const {
    Grasp g;
    grasp_into(items, model, rng, g);
    return g;
  }
  // The same into a Grasp the caller keeps, with any callable as the model: a cell's hot loop
  // reuses one Grasp, and allocates nothing once its vectors have their size.
  template <class Model>
  void grasp_into(std::size_t items, const Model& model, engine::RandomStream& rng,
                  Grasp& g) const {
    check(items);
    g.outcome.assign(items, 1);
    g.attempts.assign(items, 0);
    g.duration = engine::Time::zero();
    g.rounds = 0;
    g.cleared = false;
    const std::size_t max_rounds = spec_.policy == FailurePolicy::retry ? 1 + spec_.max_retries : 1;
    for (std::size_t round = 0; round < max_rounds; ++round) {
      bool any = false;
      // Grippers draw in order, so a run is repeatable and K = 1 draws like a single gripper.
      for (std::size_t k = 0; k < items; ++k) {
        if (g.outcome[k] == 0) continue;
        any = true;
        g.outcome[k] = model(k, g.attempts[k]++, rng);
      }
      if (!any) break;
      ++g.rounds;
      g.duration += spec_.grasp_time;
      if (round > 0) g.duration += spec_.retry_time;
    }
    if (spec_.policy == FailurePolicy::stop_for_clearing && g.successes() < items) {
      g.cleared = true;
      g.duration += spec_.clearing_time;
    }
  }
  // A plain outcome model: each attempt succeeds with probability p, else fails with kind 1.
  static OutcomeModel bernoulli(double p);

  const Spec& spec() const { return spec_; }

 private:
  void check(std::size_t items) const;

  Spec spec_;
};

}  // namespace cropline::models
