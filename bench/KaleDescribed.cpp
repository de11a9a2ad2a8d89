// The kale harvester as a workcell description (KaleHarvester::describe) against the
// hand-written cell it replaces: each reference kale scenario run both ways, one after the
// other in each pair, for the same simulated time. Prints the kale attempts per CPU-second
// (this thread's CPU, loading excluded) of each and the median of the per-pair ratios,
// described / hand-written, with their range.
//
// Usage: kale_described [PAIRS] [HOURS] [SCENARIO [hand|described]]   (defaults 11 and 200)
// With a scenario and a side, runs only that side of that scenario PAIRS times: one cell's
// cost alone, for a profiler.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "bench/ThreadCpu.hpp"
#include "models/cells/KaleHarvester.hpp"
#include "models/cells/Workcell.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace {

using namespace cropline;

// Attempts per CPU-second of one replication.
double rate(const scenarios::Scenario& s) {
  const double start = bench::thread_cpu_s();
  const models::LineResult r = scenarios::ScenarioRunner::run_replication(s, 0);
  return static_cast<double>(r.attempts) / (bench::thread_cpu_s() - start);
}

// The same scenario with each kale harvester replaced by its description.
scenarios::Scenario described(scenarios::Scenario s) {
  for (models::ComponentSpecPtr& c : s.line.components) {
    if (const auto* k = models::LineSpec::get<models::KaleHarvester>(c)) {
      c = models::make_spec<models::Workcell>(models::KaleHarvester::describe(*k));
    }
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) try {
  const int pairs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 11;
  const double hours = argc > 2 ? std::max(1.0, std::atof(argv[2])) : 200;
  const std::string only = argc > 3 ? argv[3] : "";
  const std::string side = argc > 4 ? argv[4] : "";
  if (!side.empty() && side != "hand" && side != "described") {
    std::fprintf(stderr, "kale_described: the side is 'hand' or 'described', not '%s'\n",
                 side.c_str());
    return 2;
  }
  for (const char* name :
       {"kale_pipeline.toml", "kale_pipeline_k4.toml", "kale_pipeline_two_arms.toml"}) {
    if (!only.empty() && only != name) continue;
    scenarios::Scenario hand =
        scenarios::ScenarioLoader::load_file(std::string(CROPLINE_SCENARIOS_DIR) + "/" + name);
    hand.run.warmup = engine::Time::zero();
    hand.run.horizon = engine::Time::seconds(hours * 3600);
    hand.run.items.reset();
    const scenarios::Scenario desc = described(hand);
    if (!side.empty()) {
      for (int p = 0; p < pairs; ++p) {
        std::printf("%s %s: %.2f M attempts/CPU-s\n", name, side.c_str(),
                    rate(side == "hand" ? hand : desc) / 1e6);
      }
      continue;
    }
    // The two must be the same cell: run deterministic, the same attempts to within one
    // cycle's (they count an attempt at different points of it).
    scenarios::Scenario hand_ideal = hand, desc_ideal = desc;
    hand_ideal.make_deterministic();
    desc_ideal.make_deterministic();
    const auto n_hand = scenarios::ScenarioRunner::run_replication(hand_ideal, 0).attempts;
    const auto n_desc = scenarios::ScenarioRunner::run_replication(desc_ideal, 0).attempts;
    if (std::max(n_hand, n_desc) - std::min(n_hand, n_desc) > 8) {
      std::fprintf(stderr, "kale_described: %s: %llu attempts described, %llu hand-written\n", name,
                   static_cast<unsigned long long>(n_desc),
                   static_cast<unsigned long long>(n_hand));
      return 1;
    }
    std::vector<double> ratios, a, b;
    for (int p = 0; p < pairs; ++p) {
      b.push_back(rate(hand));
      a.push_back(rate(desc));
      ratios.push_back(a.back() / b.back());
    }
    std::printf(
        "%-28s described %.2f M/CPU-s, hand-written %.2f M/CPU-s, ratio median %.3f "
        "(min %.3f, max %.3f) over %d pairs\n",
        name, median(a) / 1e6, median(b) / 1e6, median(ratios),
        *std::min_element(ratios.begin(), ratios.end()),
        *std::max_element(ratios.begin(), ratios.end()), pairs);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "kale_described: %s\n", e.what());
  return 1;
}
