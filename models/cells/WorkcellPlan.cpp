#include "models/cells/WorkcellPlan.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace cropline::models {

WorkcellPlan::WorkcellPlan(const WorkcellSpec& spec) : sequence_(spec.resources.size()) {
  const std::string who = fmt::format("workcell '{}'", spec.name);
  std::uint64_t h = 1;
  for (const auto& op : spec.operations) {
    h = std::lcm(h, std::uint64_t{op.every});
    if (h > kMaxCycles) {
      throw std::invalid_argument(fmt::format(
          "{}: the operations' 'every' repeat together only after {} cycles; a workcell's "
          "pattern may span at most {}",
          who, h, kMaxCycles));
    }
  }
  cycles_ = static_cast<std::uint32_t>(h);
  // instance_of[op][cycle], or npos where the operation does not run.
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  // The first and last instance of each operation's run in each cycle (its repetitions and
  // the shifts between them lie in between).
  std::vector<std::vector<std::size_t>> instance_of(spec.operations.size(),
                                                    std::vector<std::size_t>(cycles_, npos));
  std::vector<std::vector<std::size_t>> last_of = instance_of;
  std::size_t takes = 0, decided = 0;
  for (std::uint32_t c = 0; c < cycles_; ++c) {
    for (std::size_t o = 0; o < spec.operations.size(); ++o) {
      const auto& op = spec.operations[o];
      if (!runs(op, c)) continue;
      if (instances_.size() + 2 * op.repeat > kMaxInstances) {
        throw std::invalid_argument(
            fmt::format("{}: a plan of {} cycles has more than {} operation runs", who, cycles_,
                        kMaxInstances));
      }
      instance_of[o][c] = instances_.size();
      for (std::uint32_t k = 0; k < op.repeat; ++k) {
        for (const bool shift : {false, true}) {
          if (shift && k + 1 == op.repeat) break;
          sequence_[op.resource].push_back(instances_.size());
          instances_.push_back({o, c, k, shift});
        }
      }
      last_of[o][c] = instances_.size() - 1;
      const std::size_t n = std::size_t{op.repeat} * op.items;
      takes += op.takes ? n : 0;
      decided += op.outcome ? n : 0;
      items_ += op.delivers ? n : 0;
    }
  }
  for (std::size_t r = 0; r < sequence_.size(); ++r) {
    if (sequence_[r].empty()) {
      throw std::invalid_argument(
          fmt::format("{}: resource '{}' performs no operation", who, spec.resources[r]));
    }
  }
  if (items_ == 0 || takes != items_) {
    throw std::invalid_argument(fmt::format(
        "{}: over its {} cycle{} the cell takes {} item{} and delivers {}; a workcell must "
        "deliver every item it takes, and at least one",
        who, cycles_, cycles_ == 1 ? "" : "s", takes, takes == 1 ? "" : "s", items_));
  }
  if (decided != 0 && decided != items_) {
    throw std::invalid_argument(fmt::format(
        "{}: over its {} cycle{} the cell decides {} outcome{} for {} items; each item needs "
        "one outcome operation",
        who, cycles_, cycles_ == 1 ? "" : "s", decided, decided == 1 ? "" : "s", items_));
  }
  for (std::size_t v = 0; v < instances_.size(); ++v) {
    if (!begins_run(v)) continue;
    const auto& op = spec.operations[instances_[v].operation];
    for (const auto& w : op.after) {
      // The cycle waited on, counted back into earlier plan cycles.
      std::int64_t c = std::int64_t{instances_[v].cycle} - std::int64_t{w.cycles_back};
      int back = 0;
      while (c < 0) {
        c += cycles_;
        ++back;
      }
      const std::size_t u = last_of[w.operation][static_cast<std::size_t>(c)];
      if (u != npos) waits_.push_back({u, v, back, w.lag, w.lag_by});
    }
  }
  add_zones(spec);
  check_circles(spec);
}

void WorkcellPlan::add_zones(const WorkcellSpec& spec) {
  for (std::size_t z = 0; z < spec.zones.size(); ++z) {
    // The zone's occupations in plan order: (entering run, leaving run).
    std::vector<std::pair<std::size_t, std::size_t>> held;
    for (std::size_t v = 0; v < instances_.size(); ++v) {
      const auto& op = spec.operations[instances_[v].operation];
      if (op.enters != z || !begins_run(v)) continue;
      // The resource leaves at its first run from this one on, round its sequence, that leaves.
      const auto& seq = sequence_[op.resource];
      const std::size_t at = std::find(seq.begin(), seq.end(), v) - seq.begin();
      std::optional<std::size_t> leave;
      for (std::size_t k = 0; k < seq.size() && !leave; ++k) {
        const std::size_t u = seq[(at + k) % seq.size()];
        if (spec.operations[instances_[u].operation].leaves == z && ends_run(spec, u)) leave = u;
      }
      if (!leave) {
        throw std::invalid_argument(fmt::format(
            "workcell '{}': resource '{}' enters zone '{}' with operation '{}' and never "
            "leaves it",
            spec.name, spec.resources[op.resource], spec.zones[z], op.name));
      }
      held.emplace_back(v, *leave);
    }
    // Each occupation waits for the one before it to leave; the first for the last of the
    // plan cycle before.
    for (std::size_t j = 0; j < held.size(); ++j) {
      const auto& prev = held[(j + held.size() - 1) % held.size()];
      waits_.push_back({prev.second, held[j].first, j == 0 ? 1 : 0, {}, {}});
    }
  }
}

std::string WorkcellPlan::describe(const WorkcellSpec& spec, std::size_t instance) const {
  const Instance& in = instances_[instance];
  const auto& op = spec.operations[in.operation];
  std::vector<std::string> where;
  if (op.repeat > 1) where.push_back(fmt::format("slot {}", in.repetition + 1));
  if (cycles_ > 1) where.push_back(fmt::format("cycle {}", in.cycle + 1));
  return fmt::format("{}{}{}", op.name, in.shift ? " shift" : "",
                     where.empty() ? "" : fmt::format(" ({})", fmt::join(where, ", ")));
}

std::vector<std::size_t> WorkcellPlan::counters() const {
  // Each instance's resource and place in that resource's sequence.
  std::vector<std::pair<std::size_t, std::size_t>> at(instances_.size());
  for (std::size_t r = 0; r < sequence_.size(); ++r) {
    for (std::size_t i = 0; i < sequence_[r].size(); ++i) at[sequence_[r][i]] = {r, i};
  }
  std::map<std::tuple<std::size_t, std::size_t, int, engine::Time>, std::vector<std::size_t>>
      groups;
  for (std::size_t a = 0; a < waits_.size(); ++a) {
    const Arc& w = waits_[a];
    groups[{at[w.from].first, at[w.to].first, w.tokens, w.lag}].push_back(a);
  }
  // A step raises and takes its waits in their order in the list, hence a wait's place in a
  // sequence is (its instance's place, its index).
  using Place = std::pair<std::size_t, std::size_t>;
  std::vector<std::size_t> out(waits_.size());
  std::size_t next = 0;
  for (auto& [key, members] : groups) {
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return Place{at[waits_[a].from].second, a} < Place{at[waits_[b].from].second, b};
    });
    // In raise order, each wait joins the counter whose last take comes latest before its
    // own, so that every counter's takes follow its raises' order (fewest counters, as
    // patience sorting finds them).
    std::set<std::pair<Place, std::size_t>> last_take;
    for (const std::size_t a : members) {
      const Place take{at[waits_[a].to].second, a};
      auto it = last_take.lower_bound({take, 0});
      if (it == last_take.begin()) {
        out[a] = next++;
      } else {
        --it;
        out[a] = it->second;
        last_take.erase(it);
      }
      last_take.insert({take, out[a]});
    }
  }
  return out;
}

std::vector<WorkcellPlan::Arc> WorkcellPlan::arcs() const {
  std::vector<Arc> out = waits_;
  for (const auto& seq : sequence_) {
    for (std::size_t i = 0; i + 1 < seq.size(); ++i) {
      out.push_back({seq[i], seq[i + 1], 0, {}, {}});
    }
    out.push_back({seq.back(), seq.front(), 1, {}, {}});
  }
  return out;
}

void WorkcellPlan::check_circles(const WorkcellSpec& spec) const {
  // Within one plan cycle the arcs without tokens must order the instances: Kahn's algorithm
  // removes every instance that waits on nothing left; what remains waits in a circle.
  const std::vector<Arc> all = arcs();
  const std::size_t n = instances_.size();
  std::vector<std::vector<std::size_t>> next(n);
  std::vector<std::size_t> waiting(n, 0);
  for (const Arc& a : all) {
    if (a.tokens != 0) continue;
    next[a.from].push_back(a.to);
    ++waiting[a.to];
  }
  std::vector<std::size_t> ready;
  for (std::size_t v = 0; v < n; ++v) {
    if (waiting[v] == 0) ready.push_back(v);
  }
  std::size_t done = 0;
  while (!ready.empty()) {
    const std::size_t v = ready.back();
    ready.pop_back();
    ++done;
    for (std::size_t w : next[v]) {
      if (--waiting[w] == 0) ready.push_back(w);
    }
  }
  if (done == n) return;
  // Walk back along waits among the instances left until one repeats: that is a circle.
  std::vector<std::vector<std::size_t>> before(n);
  for (const Arc& a : all) {
    if (a.tokens == 0 && waiting[a.from] > 0 && waiting[a.to] > 0) before[a.to].push_back(a.from);
  }
  std::size_t v = 0;
  while (waiting[v] == 0) ++v;
  std::vector<std::size_t> path, seen_at(n, static_cast<std::size_t>(-1));
  while (seen_at[v] == static_cast<std::size_t>(-1)) {
    seen_at[v] = path.size();
    path.push_back(v);
    v = before[v].front();
  }
  std::vector<std::string> names;
  for (std::size_t i = path.size(); i-- > seen_at[v];) {
    names.push_back(describe(spec, path[i]));
  }
  names.push_back(names.front());
  throw std::invalid_argument(fmt::format(
      "workcell '{}': these operations wait for each other in a circle, none of them on an "
      "earlier cycle, so none can start: {}",
      spec.name, fmt::join(names, " -> ")));
}

}  // namespace cropline::models
