#include "scheduling/EventGraph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/howard_cycle_ratio.hpp>
#include <boost/graph/topological_sort.hpp>
#include <fmt/format.h>

#include "scheduling/SchedulingError.hpp"

namespace cropline::scheduling {
namespace {

struct ArcProps {
  double duration;
  double tokens;
};
using Graph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, ArcProps>;

// Boost's default tolerance is 0.005 (in seconds here): two circuits closer than that could be
// confused, and the cycle time be off by as much. A tenth of a nanosecond is far above the
// rounding of sums of durations in seconds, and far below the simulator's tick.
struct TightTolerance {
  using value_type = double;
  static double infinity() { return std::numeric_limits<double>::infinity(); }
  static double epsilon() { return -1e-10; }
};

constexpr double kSame = 1e-9;  // seconds: what counts as the same time

}  // namespace

std::size_t EventGraph::add(Operation op) {
  if (!(op.duration >= 0) || !std::isfinite(op.duration)) {
    throw SchedulingError(
        fmt::format("operation '{}' of {} has duration {}, which is not a "
                    "finite non-negative time",
                    op.name, op.resource, op.duration));
  }
  ops_.push_back(std::move(op));
  return ops_.size() - 1;
}

void EventGraph::arc(std::size_t from, std::size_t to, int tokens) {
  if (from >= ops_.size() || to >= ops_.size() || tokens < 0) {
    throw SchedulingError(
        fmt::format("arc {} -> {} with {} tokens does not join two operations", from, to, tokens));
  }
  arcs_.push_back({from, to, tokens});
}

std::vector<std::size_t> EventGraph::order_within_cycle() const {
  Graph g(ops_.size());
  for (const Arc& a : arcs_) {
    if (a.tokens == 0) boost::add_edge(a.from, a.to, {0.0, 0.0}, g);
  }
  std::vector<std::size_t> reversed;
  try {
    boost::topological_sort(g, std::back_inserter(reversed));
  } catch (const boost::not_a_dag&) {
    // Name one circuit without tokens: follow zero-token arcs until an operation repeats.
    std::vector<std::size_t> path;
    std::vector<int> seen(ops_.size(), -1);
    for (std::size_t start = 0; start < ops_.size(); ++start) {
      path = {start};
      std::fill(seen.begin(), seen.end(), -1);
      seen[start] = 0;
      for (bool extended = true; extended;) {
        extended = false;
        for (const Arc& a : arcs_) {
          if (a.tokens != 0 || a.from != path.back()) continue;
          if (seen[a.to] >= 0) {
            std::string names;
            for (auto i = static_cast<std::size_t>(seen[a.to]); i < path.size(); ++i) {
              names += fmt::format("{} ({}) -> ", ops_[path[i]].name, ops_[path[i]].resource);
            }
            names += ops_[a.to].name;
            throw SchedulingError(
                fmt::format("deadlock: the circuit {} holds no token, so none of its operations "
                            "can ever start",
                            names));
          }
          seen[a.to] = static_cast<int>(path.size());
          path.push_back(a.to);
          extended = true;
          break;
        }
      }
    }
    throw SchedulingError("deadlock: a circuit of operations holds no token");
  }
  return {reversed.rbegin(), reversed.rend()};
}

EventGraph::Cycle EventGraph::critical_cycle() const {
  (void)order_within_cycle();  // rejects circuits without tokens first, with their names
  Graph g(ops_.size());
  for (const Arc& a : arcs_) {
    boost::add_edge(a.from, a.to, {ops_[a.from].duration, static_cast<double>(a.tokens)}, g);
  }
  std::vector<boost::graph_traits<Graph>::edge_descriptor> circuit;
  const double ratio = boost::maximum_cycle_ratio(
      g, boost::get(boost::vertex_index, g), boost::get(&ArcProps::duration, g),
      boost::get(&ArcProps::tokens, g), &circuit, TightTolerance());
  if (circuit.empty() || !std::isfinite(ratio)) {
    throw SchedulingError("the event graph has no circuit, so nothing in it repeats");
  }
  Cycle c;
  for (const auto& e : circuit) {
    const std::size_t u = boost::source(e, g);
    c.operations.push_back(u);
    c.duration += g[e].duration;
    c.tokens += static_cast<int>(g[e].tokens);
  }
  // State the circuit starting from the operation that comes first within a cycle.
  const std::vector<std::size_t> order = order_within_cycle();
  std::vector<std::size_t> rank(ops_.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = i;
  std::rotate(c.operations.begin(),
              std::min_element(c.operations.begin(), c.operations.end(),
                               [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; }),
              c.operations.end());
  // The exact ratio of the circuit found, rather than Howard's running value.
  c.cycle_time = c.duration / c.tokens;
  return c;
}

std::vector<std::vector<engine::Time>> EventGraph::earliest_starts(std::size_t cycles) const {
  const std::vector<std::size_t> order = order_within_cycle();
  std::vector<std::vector<std::size_t>> inputs(ops_.size());
  for (std::size_t i = 0; i < arcs_.size(); ++i) inputs[arcs_[i].to].push_back(i);
  std::vector<engine::Time> d;
  for (const Operation& op : ops_) d.push_back(engine::Time::seconds(op.duration));
  std::vector<std::vector<engine::Time>> x(cycles, std::vector<engine::Time>(ops_.size()));
  for (std::size_t k = 0; k < cycles; ++k) {
    for (const std::size_t v : order) {
      engine::Time start;
      for (const std::size_t i : inputs[v]) {
        const Arc& a = arcs_[i];
        const auto m = static_cast<std::size_t>(a.tokens);
        if (m > k) continue;  // before the first cycle: free
        start = std::max(start, x[k - m][a.from] + d[a.from]);
      }
      x[k][v] = start;
    }
  }
  return x;
}

EventGraph::Regime EventGraph::regime_of(const std::vector<std::vector<engine::Time>>& x,
                                         double cycle_time) {
  const std::size_t cycles = x.size();
  const std::size_t ops = cycles == 0 ? 0 : x.front().size();
  for (std::size_t c = 1; c <= cycles / 2; ++c) {
    // The last cycle k from which x(k + c) = x(k) + c lambda fails, scanning backwards.
    std::size_t from = cycles - c;
    while (from > 0) {
      bool periodic = true;
      for (std::size_t v = 0; v < ops && periodic; ++v) {
        const double step = static_cast<double>(c) * cycle_time;
        periodic = std::abs((x[from - 1 + c][v] - x[from - 1][v]).to_seconds() - step) <= kSame;
      }
      if (!periodic) break;
      --from;
    }
    if (from + c <= cycles / 2) return {from, c};
  }
  throw SchedulingError(
      fmt::format("the earliest firing is not periodic within {} cycles", cycles));
}

std::vector<double> EventGraph::periodic_offsets(double cycle_time) const {
  // Longest paths under the weights d_u - lambda m (Bellman-Ford): no circuit is positive at
  // the maximum cycle ratio, so |V| rounds settle every offset.
  std::vector<double> t(ops_.size(), 0.0);
  for (std::size_t round = 0; round <= ops_.size(); ++round) {
    bool changed = false;
    for (const Arc& a : arcs_) {
      const double w = ops_[a.from].duration - cycle_time * a.tokens;
      if (t[a.from] + w > t[a.to] + 1e-12) {
        t[a.to] = t[a.from] + w;
        changed = true;
      }
    }
    if (!changed) break;
    if (round == ops_.size()) {
      throw SchedulingError(fmt::format(
          "no periodic schedule at a cycle of {:.9f} s: a circuit needs longer", cycle_time));
    }
  }
  const double low = *std::min_element(t.begin(), t.end());
  for (double& v : t) v -= low;
  return t;
}

}  // namespace cropline::scheduling
