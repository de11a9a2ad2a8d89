#include "scenarios/ReplayWindow.hpp"

#include "models/presets/Presets.hpp"

namespace cropline::scenarios {

ReplayWindow::ReplayWindow(const models::LineSpec& line, engine::Time from, engine::Time to)
    : from_(from), to_(to) {
  for (const auto& c : line.components) {
    if (const auto w = models::Presets::workcell_of(c)) {
      for (const auto& op : w->operations) {
        if (op.move) moves_.emplace(w->name + "/" + w->resources[op.resource], op.name);
      }
    }
  }
}

bool ReplayWindow::take(const engine::TraceRecord& r) {
  if (r.end < from_ || (r.start == r.end && r.start < from_)) {
    const bool state = r.activity.starts_with("state ");
    if (state || r.activity == "level") {
      before_.insert_or_assign({r.resource, state ? "state" : "level"}, r);
    } else if (moves_.contains({r.resource, r.activity})) {
      before_.insert_or_assign({r.resource, "move"}, r);
    }
    return false;
  }
  return r.start <= to_;
}

std::vector<engine::TraceRecord> ReplayWindow::before() const {
  std::vector<engine::TraceRecord> out;
  out.reserve(before_.size());
  for (const auto& [key, r] : before_) out.push_back(r);
  return out;
}

}  // namespace cropline::scenarios
