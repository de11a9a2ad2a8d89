#include "scheduling/CellSchedule.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace cropline::scheduling {
namespace {

std::string label(const EventGraph::Operation& op) {
  return op.detail.empty() ? op.name : fmt::format("{} [{}]", op.name, op.detail);
}

}  // namespace

CellSchedule::CellSchedule(std::string cell, std::string kind, std::string item, EventGraph graph,
                           std::size_t items_per_cycle)
    : cell_(std::move(cell)),
      kind_(std::move(kind)),
      item_(std::move(item)),
      graph_(std::move(graph)),
      items_per_cycle_(items_per_cycle),
      critical_(graph_.critical_cycle()),
      // Enough cycles for the transient of a graph this size to die out several times over,
      // within four million starts for the largest (a whole line's).
      firing_(graph_.earliest_starts(std::max<std::size_t>(
          64, std::min(4 * graph_.operations().size(),
                       4'000'000 / std::max<std::size_t>(1, graph_.operations().size()))))),
      regime_(EventGraph::regime_of(firing_, critical_.cycle_time)) {
  if (regime_.cyclicity == 1) {
    // The schedule the line settles into: the earliest firing's first periodic cycle.
    const auto& x = firing_[regime_.transient];
    const engine::Time first = *std::min_element(x.begin(), x.end());
    for (const engine::Time t : x) offsets_.push_back((t - first).to_seconds());
  } else {
    offsets_ = graph_.periodic_offsets(critical_.cycle_time);
  }
}

std::vector<std::string> CellSchedule::bottleneck() const {
  std::vector<std::string> out;
  for (const std::size_t v : critical_.operations) {
    // A whole line's hand-overs take no time: its bottleneck is what does, and the buffers
    // whose places the circuit waits for.
    const auto& o = graph_.operations()[v];
    if (kind_ == "line" && o.duration == 0 && o.name != "room") continue;
    const std::string& r = graph_.operations()[v].resource;
    if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  }
  return out;
}

std::string CellSchedule::text() const {
  const auto& ops = graph_.operations();
  std::string out =
      kind_ == "line"
          ? fmt::format("line {}: {} {}{} per cycle of its event graph\n", cell_, items_per_cycle_,
                        item_, items_per_cycle_ == 1 ? "" : "s")
          : fmt::format("cell '{}' ({}): {} {}{} per cycle of its event graph\n", cell_, kind_,
                        items_per_cycle_, item_, items_per_cycle_ == 1 ? "" : "s");
  out += fmt::format("  cycle time      {:.9f} s  ({:.9f} s per {}, {:.2f} per hour)\n",
                     cycle_time(), time_per_item(), item_, items_per_hour());
  out += fmt::format("  bottleneck      {}\n", fmt::join(bottleneck(), ", "));
  out += fmt::format("  critical circuit ({} operations, {:.9f} s over {} token{}):\n",
                     critical_.operations.size(), critical_.duration, critical_.tokens,
                     critical_.tokens == 1 ? "" : "s");
  // As wide as the longest resource name, so that the operations stay in one column.
  std::size_t width = 28;
  for (const auto& op : ops) width = std::max(width, op.resource.size());
  for (const std::size_t v : critical_.operations) {
    out += fmt::format("    {:>12.6f} s  {:<{}} {}\n", ops[v].duration, ops[v].resource, width,
                       label(ops[v]));
  }
  out += fmt::format("  periodic from cycle {}, repeating every {} cycle{}\n", regime_.transient,
                     regime_.cyclicity, regime_.cyclicity == 1 ? "" : "s");
  out += "  periodic schedule (start within the cycle):\n";
  std::vector<std::size_t> order(ops.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return offsets_[a] < offsets_[b]; });
  const std::set<std::size_t> critical(critical_.operations.begin(), critical_.operations.end());
  for (const std::size_t v : order) {
    out += fmt::format("    {:>12.6f} s  {:>10.6f} s  {:<{}} {}{}\n", offsets_[v], ops[v].duration,
                       ops[v].resource, width, label(ops[v]), critical.contains(v) ? "  *" : "");
  }
  return out;
}

nlohmann::json CellSchedule::json() const {
  const auto& ops = graph_.operations();
  nlohmann::json critical = nlohmann::json::array();
  for (const std::size_t v : critical_.operations) critical.push_back(v);
  nlohmann::json operations = nlohmann::json::array();
  for (std::size_t v = 0; v < ops.size(); ++v) {
    operations.push_back({{"index", v},
                          {"operation", ops[v].name},
                          {"resource", ops[v].resource},
                          {"detail", ops[v].detail},
                          {"duration_s", ops[v].duration},
                          {"offset_s", offsets_[v]}});
  }
  nlohmann::json arcs = nlohmann::json::array();
  for (const EventGraph::Arc& a : graph_.arcs()) {
    arcs.push_back({{"from", a.from}, {"to", a.to}, {"tokens", a.tokens}});
  }
  return {{"cell", cell_},
          {"kind", kind_},
          {"item", item_},
          {"items_per_cycle", items_per_cycle_},
          {"cycle_time_s", cycle_time()},
          {"time_per_item_s", time_per_item()},
          {"items_per_h", items_per_hour()},
          {"bottleneck", bottleneck()},
          {"critical_circuit", critical},
          {"critical_duration_s", critical_.duration},
          {"critical_tokens", critical_.tokens},
          {"transient_cycles", regime_.transient},
          {"cyclicity", regime_.cyclicity},
          {"operations", operations},
          {"arcs", arcs}};
}

}  // namespace cropline::scheduling
