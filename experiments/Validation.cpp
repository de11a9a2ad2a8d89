#include "experiments/Validation.hpp"

#include <algorithm>

#include "experiments/Sweep.hpp"
#include <fmt/format.h>

#include "scenarios/InputFile.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::experiments {

bool Validation::is_sweep_file(const std::string& path) {
  const std::string text = scenarios::InputFile::read(path);
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::size_t first = text.find_first_not_of(" \t", at);
    if (first < end && text.compare(first, 7, "[sweep]") == 0) return true;
    at = end + 1;
  }
  return false;
}

Validation Validation::of_file(const std::string& path) {
  Validation v;
  v.file = path;
  v.kind = "scenario";
  try {
    if (is_sweep_file(path)) {
      v.kind = "sweep";
      const Sweep sweep = Sweep::load_file(path);
      v.name = sweep.name;
      v.studies = sweep.points.empty() ? 0 : sweep.points.back().study + 1;
      v.points = sweep.points.size();
      return v;
    }
    const scenarios::Scenario s = scenarios::ScenarioLoader::load_file(path);
    v.name = s.name;
    v.components = s.line.components.size();
    v.transfers = s.line.transfers.size();
  } catch (const scenarios::ScenarioError& e) {
    v.diagnostics = e.diagnostics();
  }
  return v;
}

std::string Validation::text() const {
  if (!valid()) {
    std::string out;
    for (const auto& d : diagnostics) out += d.to_string() + "\n";
    return out;
  }
  if (kind == "sweep") {
    return fmt::format("{}: valid: sweep '{}', {} studies, {} points, each a valid scenario\n",
                       file, name, studies, points);
  }
  return fmt::format("{}: valid: scenario '{}', {} components, {} transfers\n", file, name,
                     components, transfers);
}

nlohmann::json Validation::json() const {
  nlohmann::json out = {{"file", file}, {"kind", kind}, {"valid", valid()}};
  if (!valid()) {
    nlohmann::json ds = nlohmann::json::array();
    for (const auto& d : diagnostics) {
      ds.push_back(
          {{"file", d.file}, {"line", d.line}, {"column", d.column}, {"message", d.message}});
    }
    out["diagnostics"] = ds;
    return out;
  }
  out["name"] = name;
  if (kind == "sweep") {
    out["studies"] = studies;
    out["points"] = points;
  } else {
    out["components"] = components;
    out["transfers"] = transfers;
  }
  return out;
}

nlohmann::json Validation::json(const std::vector<Validation>& all) {
  if (all.size() == 1) return all.front().json();
  nlohmann::json files = nlohmann::json::array();
  bool valid = true;
  for (const Validation& v : all) {
    files.push_back(v.json());
    valid = valid && v.valid();
  }
  return {{"valid", valid}, {"files", files}};
}

}  // namespace cropline::experiments
