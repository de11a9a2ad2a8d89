#include "models/calibration/AssumptionLedger.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "models/presets/KaleHarvester.hpp"

namespace cropline::models {
namespace {

std::vector<Assumption> make() {
  // The arm's calibrated share of its joint limits: the paper's "about 3 s" taken as 3 s.
  const double calibrated = KaleHarvester::calibrate_override(KaleHarvester::Spec{}).value_or(1.0);
  return {
      {"kale_harvester",
       "inclination_weights",
       "[0.02, 0.08, 0.4, 0.5]",
       {"[0.1, 0.2, 0.4, 0.3]", "[0.0, 0.0, 0.5, 0.5]"},
       "the mix of initial inclination classes of a mature greenhouse crop; the kale paper says "
       "only that mature kale stands mostly above 60 deg (abstract): from a younger crop to one "
       "all "
       "above 60 deg"},
      {"kale_harvester",
       "arm_speed",
       "\"calibrated\"",
       {fmt::format("{:.3f}", 0.8 * calibrated),
        fmt::format("{:.3f}", std::min(1.0, 1.2 * calibrated))},
       fmt::format(
           "the arm's programmed share of its 300 deg/s joint limits, {:.3f}, calibrated "
           "from the paper's \"about 3 s\" for reach-in, grasp and draw-out taken as 3 s at "
           "50 deg/s; the swing, release and return (58 % of the cycle) are not measured "
           "and move at the same share: 20 % slower to 20 % faster",
           calibrated)},
      {"kale_harvester",
       "finger_rotation",
       "\"30 deg\"",
       {"\"25 deg\"", "\"35 deg\""},
       "the fingers' rotation to close, read from the mechanism's drawing (kale paper Fig. 8), "
       "not printed as a number"},
      {"seedling_transplanter",
       "failure_scaling",
       "\"integrity\"",
       {"\"none\"", "\"frequency\""},
       "Table 6's failure modes were measured at 15 plants/min only: they scale with the loss of "
       "root-lump integrity (which was measured on tomato only), not at all, or with the "
       "frequency"},
      {"seedling_transplanter",
       "gantry_speed",
       "\"3 m/s\"",
       {"\"2 m/s\"", "\"4 m/s\""},
       "the belt axes' speed limit; the seedling paper gives 400 W servos at 3000 rpm with an "
       "S-curve, not the limits"},
      {"seedling_transplanter",
       "gantry_acceleration",
       "\"30 m/s^2\"",
       {"\"15 m/s^2\"", "\"45 m/s^2\""},
       "the belt axes' acceleration limit, not in the paper"},
      {"seedling_transplanter",
       "gantry_jerk",
       "\"500 m/s^3\"",
       {"\"250 m/s^3\"", "\"1000 m/s^3\""},
       "the belt axes' jerk limit of the S-curve, not in the paper"},
      {"kale_harvester",
       "belt_point",
       "[\"0 m\", \"0.6 m\", \"0.05 m\"]",
       {"[\"0 m\", \"0.45 m\", \"0.05 m\"]", "[\"0 m\", \"0.75 m\", \"0.05 m\"]"},
       "where the arm releases over the belt, in the arm's frame: the paper shows the belt "
       "beside the pipe (Fig. 3) without its distance; a belt 0.15 m nearer or farther"},
      {"kale_harvester",
       "grasp_point",
       "[\"0.55 m\", \"0.35 m\", \"-0.10 m\"]",
       {"[\"0.50 m\", \"0.30 m\", \"-0.10 m\"]", "[\"0.60 m\", \"0.40 m\", \"-0.10 m\"]"},
       "the stalk of the middle hole in the arm's frame: the paper gives the arm's reach "
       "(0..1000 mm) but not where the pipe runs; the pipe 7 cm nearer or farther"},
      {"kale_harvester",
       "link1",
       "\"0.5 m\"",
       {"\"0.45 m\"", "\"0.55 m\""},
       "the arm's first link: the kale paper's 1000 mm reach split evenly between the two links"},
      {"kale_harvester",
       "draw_out",
       "\"0.15 m\"",
       {"\"0.10 m\"", "\"0.20 m\""},
       "how far the arm lifts the kale out of its hole before swinging: enough to clear a stalk "
       "and root ball, not given in the paper"},
      {"kale_harvester",
       "approach",
       "\"0.10 m\"",
       {"\"0.05 m\"", "\"0.15 m\""},
       "how far beside the pipe the fingers start their reach in to the stalk, not given in "
       "the paper"},
      {"seedling_transplanter",
       "hover",
       "\"0.20 m\"",
       {"\"0.15 m\"", "\"0.25 m\""},
       "the gripper's clearance over trays and pots while it moves: the seedling paper's tallest "
       "seedlings, close to 200 mm (section 2, actuator sizing), with no margin given"},
      {"seedling_transplanter",
       "transfer_distance",
       "\"0.40 m\"",
       {"\"0.30 m\"", "\"0.50 m\""},
       "from the plug tray's far edge to the destination row: the seedling paper sizes the "
       "horizontal actuator for two 200 mm pots beside the 280 mm tray (section 2), 0.40 m; "
       "where in that span the destination row sits is not given"},
      {"seedling_transplanter",
       "cell_depth",
       "\"0.05 m\"",
       {"\"0.045 m\"", "\"0.055 m\""},
       "how deep the gripper goes into the plug cell: about the 128-cell tray's 48 mm cell "
       "height (the 72-cell tray's is 45 mm; seedling paper, section 2); the pins' own 35 mm "
       "penetration is a separate key"},
      {"seedling_transplanter",
       "pot_depth",
       "\"0.05 m\"",
       {"\"0.03 m\"", "\"0.07 m\""},
       "how deep the gripper goes into the destination cell to plant, not given in the paper"},
      {"seedling_transplanter",
       "pin_time",
       "\"0.15 s\"",
       {"\"0.10 s\"", "\"0.25 s\""},
       "the pins' stroke in or out of the root lump, each way; the paper's gripper is "
       "cylinder-driven and its stroke time is not printed"},
      {"kale_harvester",
       "retry_failure_factor",
       "1.0",
       {"1.5", "2.0"},
       "with failure_policy = \"retry\", a retried grasp's failure probabilities against the "
       "first's: 1 treats it as independent of the failed one; a kale that failed once (leaning, "
       "stuck) may fail more often again. The kale paper measured no retries"},
      {"kale_harvester",
       "retry_time",
       "\"0 s\"",
       {"\"0.5 s\"", "\"1.5 s\""},
       "what a retry round adds beyond closing the fingers again (re-opening, re-positioning); "
       "not measured"},
      {"broccoli_picker",
       "field_failure_factor",
       "1.0",
       {"1.5", "2.0"},
       "Table 3 was measured in the laboratory on heads with their leaves removed: in the field "
       "(leaves, uneven ridges) the failure probabilities are the laboratory's times this; the "
       "broccoli paper has no field trial"},
      {"broccoli_picker",
       "time_model",
       "\"table\"",
       {"\"fit\""},
       "Table 4's times interpolated between measured speeds, or the least-squares a + b / v fit "
       "(3.3 % high at 3.1 m/s)"},
  };
}

}  // namespace

const std::vector<Assumption>& AssumptionLedger::all() {
  static const std::vector<Assumption> a = make();
  return a;
}

const std::vector<std::string>& AssumptionLedger::fixed() {
  static const std::vector<std::string> f = {
      "kale: the failure kinds split the excess failure over the best cell by logit deficit "
      "(the paper names the kinds without counts)",
      "kale: the three figures' experiment effects enter the forecast at their mean",
      "broccoli: success by diameter group was measured at 2.8 m/s only: it is used at every arm "
      "speed",
      "broccoli: a head cut at 12 cm or less has the same probability at every speed and "
      "diameter",
      "seedling: the integrity effects' residual variance is taken as known (two degrees of "
      "freedom)",
  };
  return f;
}

nlohmann::json AssumptionLedger::json() {
  nlohmann::json j;
  j["overridable"] = nlohmann::json::array();
  for (const Assumption& a : all()) {
    j["overridable"].push_back({{"kind", a.kind},
                                {"key", a.key},
                                {"default", a.default_value},
                                {"alternatives", a.alternatives},
                                {"source", a.source}});
  }
  j["fixed"] = fixed();
  return j;
}

std::string AssumptionLedger::text() {
  std::string out = "Assumptions (not from a paper; `cropline sensitivity` weighs each):\n";
  for (const Assumption& a : all()) {
    std::string alts;
    for (const std::string& v : a.alternatives) alts += (alts.empty() ? "" : ", ") + v;
    out += fmt::format("  {}.{} = {} (alternatives {})\n    {}\n", a.kind, a.key, a.default_value,
                       alts, a.source);
  }
  out += "  modelling choices (not numbers, so without a key):\n";
  for (const std::string& f : fixed()) out += "    " + f + "\n";
  return out;
}

std::string AssumptionLedger::markdown() {
  std::string out =
      "# Assumptions\n\n"
      "Every number the models use is from a paper (cited where it is calibrated, `cropline\n"
      "calibrate`) or one of the assumptions below. Those with a key can be set in a scenario\n"
      "like any other key of the component; `cropline sensitivity SCENARIO [--kpi K] [--svg\n"
      "FILE]` runs each at its alternatives, one at a time, with the scenario's replications and\n"
      "common random numbers, and draws the tornado; the report shows it for the first point of\n"
      "each study. An alternative the scenario refuses (a gantry too slow for the pace) is\n"
      "reported with the reason. This page is generated from `models/calibration/"
      "AssumptionLedger.cpp`;\na test keeps it equal to that declaration.\n\n"
      "| kind | key | default | alternatives | why |\n|---|---|---|---|---|\n";
  for (const Assumption& a : all()) {
    std::string alts;
    for (const std::string& v : a.alternatives) alts += (alts.empty() ? "`" : ", `") + v + "`";
    out += fmt::format("| `{}` | `{}` | `{}` | {} | {} |\n", a.kind, a.key, a.default_value, alts,
                       a.source);
  }
  out +=
      "\n## Modelling choices\n\n"
      "Not numbers, so without a key; each is stated where it is made and by `cropline "
      "calibrate`.\n\n";
  for (const std::string& f : fixed()) out += "- " + f + "\n";
  return out;
}

}  // namespace cropline::models
