#include "scenarios/ScenarioDescription.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "models/presets/Presets.hpp"
#include "scenarios/WorkcellToml.hpp"

namespace cropline::scenarios {
namespace {

// The keys of each preset that mean the same in a workcell's [component.crop], and the crop's
// kind there.
struct CropKeys {
  const char* kind;
  std::vector<const char*> keys;
};
const std::map<std::string_view, CropKeys>& crop_keys() {
  static const std::map<std::string_view, CropKeys> keys = {
      {"kale_harvester",
       {"kale",
        {"finger_speed", "inclination_weights", "stalk_diameter", "mass", "allow_extrapolation",
         "retry_failure_factor"}}},
      {"broccoli_picker", {"broccoli", {"ball_diameter", "field_failure_factor"}}},
      {"seedling_transplanter",
       {"seedling",
        {"crop", "tray_cells", "frequency", "spring_force", "penetration_depth",
         "allow_extrapolation", "failure_scaling"}}},
  };
  return keys;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) {
      if (at < text.size()) out.push_back(text.substr(at));
      break;
    }
    out.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

// The text of a value as written, from its source region (1-based, end exclusive).
std::string value_text(const std::vector<std::string>& lines, const toml::source_region& r) {
  const auto b = r.begin, e = r.end;
  if (b.line == e.line) return lines[b.line - 1].substr(b.column - 1, e.column - b.column);
  std::string out = lines[b.line - 1].substr(b.column - 1);
  for (auto l = b.line + 1; l < e.line; ++l) out += "\n" + lines[l - 1];
  return out + "\n" + lines[e.line - 1].substr(0, e.column - 1);
}

// The first line of every table header in the document, 1-based.
void headers(const toml::table& t, std::vector<std::size_t>& out) {
  for (const auto& [key, node] : t) {
    if (const auto* sub = node.as_table()) {
      if (!sub->is_inline()) out.push_back(sub->source().begin.line);
      headers(*sub, out);
    } else if (const auto* arr = node.as_array()) {
      for (const auto& e : *arr) {
        if (const auto* et = e.as_table(); et && !et->is_inline()) {
          out.push_back(et->source().begin.line);
          headers(*et, out);
        }
      }
    }
  }
}

bool blank_or_comment(const std::string& line) {
  const auto at = line.find_first_not_of(" \t\r");
  return at == std::string::npos || line[at] == '#';
}

}  // namespace

std::string ScenarioDescription::expand(const Scenario& scenario) {
  const toml::table root = toml::parse(scenario.text, scenario.path);
  const std::vector<std::string> lines = lines_of(scenario.text);
  std::vector<std::size_t> starts;
  headers(root, starts);
  std::sort(starts.begin(), starts.end());
  // Each preset's table: its lines [first, last] and what replaces them.
  struct Replacement {
    std::size_t first, last;
    std::string text;
  };
  std::vector<Replacement> out;
  const toml::array* components = root["component"].as_array();
  for (std::size_t i = 0; components && i < components->size(); ++i) {
    const toml::table* t = (*components)[i].as_table();
    const auto type = t ? (*t)["type"].value<std::string>() : std::nullopt;
    const models::Presets::Preset* preset = type ? models::Presets::find(*type) : nullptr;
    if (!preset) continue;
    const auto name = (*t)["name"].value<std::string>();
    const auto spec =
        std::find_if(scenario.line.components.begin(), scenario.line.components.end(),
                     [&](const models::ComponentSpecPtr& c) { return name && c->name() == *name; });
    if (spec == scenario.line.components.end()) {
      throw std::invalid_argument(fmt::format("{}: no component '{}' in the loaded line",
                                              scenario.path, name.value_or("")));
    }
    std::string crop = fmt::format("kind = \"{}\"\n", crop_keys().at(preset->kind).kind);
    for (const char* key : crop_keys().at(preset->kind).keys) {
      if (const toml::node* v = t->get(key)) {
        crop += fmt::format("{} = {}\n", key, value_text(lines, v->source()));
      }
    }
    const std::size_t first = t->source().begin.line;
    const auto next = std::upper_bound(starts.begin(), starts.end(), first);
    std::size_t last = next == starts.end() ? lines.size() : *next - 1;
    // Comments just before the next table belong to it.
    while (last > first && blank_or_comment(lines[last - 1])) --last;
    out.push_back(
        {first, last,
         fmt::format("# {} '{}', written out as the workcell it is (cropline "
                     "describe)\n{}",
                     preset->kind, *name, WorkcellToml::write(preset->describe(**spec), crop))});
  }
  std::string text;
  std::size_t r = 0;
  for (std::size_t l = 1; l <= lines.size(); ++l) {
    if (r < out.size() && l == out[r].first) {
      text += out[r].text;
      l = out[r].last;
      ++r;
      continue;
    }
    text += lines[l - 1] + "\n";
  }
  return text;
}

}  // namespace cropline::scenarios
