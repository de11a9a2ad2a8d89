#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "experiments/Sweep.hpp"
#include <nlohmann/json_fwd.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "models/line/KpiVocabulary.hpp"

namespace cropline::experiments {

// What-if optimisation by simulation: the decision variables' values are expanded like a
// sweep's parameters into candidates, every candidate runs with the same seed (common random
// numbers), and the objective (good items per hour by default) is maximised under
// constraints on other KPIs, in two stages:
// - screening: every candidate with a few replications;
// - confirmation: the best `keep` candidates that may meet the constraints with many more
//   (those whose means meet them, and those whose intervals reach the bound: the screening's
//   few replications cannot say that 0.946 +- 0.013 misses 0.95), and the winner compared with
//   the runner-up replication by replication (a paired interval, narrow because both saw the
//   same random numbers).
class Optimizer {
 public:
  struct Constraint {
    std::string kpi;
    bool at_least = true;  // kpi >= bound, else kpi <= bound
    double bound = 0;
  };
  struct Variable {
    std::string path;    // dotted path, as in a sweep: component.harvester.grippers
    std::string values;  // TOML array contents "1, 2, 4" or a range table "{ from = ... }"
  };
  // What a unit of a decision variable costs, in the objective's unit ("a pot of buffer costs
  // 0.5 good items an hour"): the optimiser then maximises the objective less the costs, so
  // that the biggest buffer does not win for nothing.
  struct Cost {
    std::string path;  // one of the variables
    double per_unit = 0;
  };
  struct Spec {
    std::string scenario_path;
    std::vector<Variable> variables;
    std::vector<Constraint> constraints;
    std::string objective = std::string(models::kpi::good_per_h);
    std::uint64_t screening_replications = 5;
    std::uint64_t final_replications = 20;
    std::size_t keep = 3;
    unsigned jobs = 0;  // threads; 0: all cores (the result is the same for any)
    std::vector<Cost> costs;
  };
  struct Candidate {
    std::map<std::string, std::string> values;  // path -> value as written
    std::uint64_t replications = 0;
    std::map<std::string, engine::ConfidenceInterval> kpis;
    std::map<std::string, std::vector<double>> samples;  // every KPI, one value a replication
    bool feasible = false;  // every constraint's KPI mean meets its bound
    // Whether each constraint's 95 % interval lies wholly on one side of its bound, so that
    // `feasible` is known and not a guess from a mean within the noise. "Every constraint is
    // met" holds at 95 % when each one's test does (an intersection-union test, Berger 1982),
    // so the intervals are the ones shown, not widened for their number.
    bool settled = false;
    bool confirmed = false;  // ran the confirmation stage
    bool pareto = false;     // no other candidate is better in the objective and the quality
    double cost = 0;         // of its values, in the objective's unit
  };
  struct Result {
    // What was maximised: the objective, or with costs "net_<objective>" (the objective less
    // the candidate's cost, one value a replication). quality: the first constraint's KPI.
    std::string objective, quality;
    std::vector<Constraint> constraints;
    std::vector<Candidate> candidates;
    std::optional<std::size_t> best, runner_up;
    std::optional<engine::ConfidenceInterval> best_minus_runner_up;
  };

  // Parses "KPI>=X" or "KPI<=X"; throws std::invalid_argument otherwise.
  static Constraint parse_constraint(const std::string& text);
  // Parses "PATH=VALUES"; throws std::invalid_argument otherwise.
  static Variable parse_variable(const std::string& text);
  // Parses "PATH=NUMBER"; throws InputError otherwise.
  static Cost parse_cost(const std::string& text);
  // A --vary list as the TOML of a sweep's values: each comma-separated value that is not a
  // TOML value by itself (20 deg/s, serpentine) quoted as a string, so that quantities and
  // names need no quotes inside the shell's; "20 deg/s, 40 deg/s" -> "\"20 deg/s\", \"40
  // deg/s\"". Quoted values, arrays and numbers are kept as they are.
  static std::string toml_values(const std::string& values);

  // The candidates: a sweep of one study, "candidates", of the scenario over the variables,
  // written out and loaded as one so that paths, values and every point are checked as a
  // sweep's, each problem told at its --vary; on the scenario's seed. `select --vary` chooses
  // among them too.
  static Sweep candidates(const std::string& scenario_path, const std::vector<Variable>& variables,
                          std::uint64_t replications);

  static Result run(const Spec& spec);
  static std::string text(const Result& r);
  static nlohmann::json json(const Result& r);
};

}  // namespace cropline::experiments
