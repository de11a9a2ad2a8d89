#include "models/equipment/AttributeDraw.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "models/equipment/Item.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {

std::optional<std::vector<AttributeDraw>> AttributeDraw::read(ParameterReader& r) {
  using Need = ParameterReader::Need;
  std::vector<AttributeDraw> out;
  bool ok = true;
  std::set<std::string> seen;
  for (const auto& t : r.tables("attribute", Need::optional)) {
    AttributeDraw a;
    const auto name = t->string("name", Need::required);
    const auto values = t->strings("values", Need::required);
    if (!name || !values) {
      ok = false;
      continue;
    }
    a.name = *name;
    a.values = *values;
    if (!seen.insert(a.name).second) {
      t->error("name", fmt::format("{} gives attribute '{}' twice", r.context(), a.name));
      ok = false;
    }
    std::set<std::string> distinct(a.values.begin(), a.values.end());
    if (a.values.empty() || a.values.size() > 255 || distinct.size() != a.values.size()) {
      t->error("values", fmt::format("'values' of attribute '{}' of {} must be 1 to 255 "
                                     "distinct names",
                                     a.name, r.context()));
      ok = false;
    }
    if (t->has("weights")) {
      const auto w = t->numbers("weights", Need::required, 0.0);
      if (!w) {
        ok = false;
        continue;
      }
      double total = 0;
      for (double x : *w) total += x;
      if (w->size() != a.values.size() || !(total > 0) || !std::isfinite(total)) {
        t->error("weights", fmt::format("'weights' of attribute '{}' of {} must be {} numbers "
                                        "(one per value), not all 0",
                                        a.name, r.context(), a.values.size()));
        ok = false;
      }
      a.weights = *w;
    } else {
      a.weights.assign(a.values.size(), 1.0);
    }
    out.push_back(std::move(a));
  }
  if (out.size() > Item::kAttributes) {
    r.error("attribute", fmt::format("{} gives {} attributes; an item carries at most {}",
                                     r.context(), out.size(), Item::kAttributes));
    ok = false;
  }
  if (!ok || r.failed()) return std::nullopt;
  return out;
}

std::uint8_t AttributeDraw::draw(engine::RandomStream& rng) const {
  double total = 0;
  for (double w : weights) total += w;
  double u = rng.uniform01() * total;
  for (std::size_t i = 0; i + 1 < weights.size(); ++i) {
    if (u < weights[i]) return std::uint8_t(i);
    u -= weights[i];
  }
  return std::uint8_t(weights.size() - 1);
}

}  // namespace cropline::models
