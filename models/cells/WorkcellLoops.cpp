#include "models/cells/WorkcellLoops.hpp"

#include <limits>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

}  // namespace

std::vector<std::size_t> WorkcellLoops::order_of(const std::string& order, std::size_t rows,
                                                 std::size_t columns) {
  std::vector<std::size_t> out;
  out.reserve(rows * columns);
  if (order == "column_major") {
    for (std::size_t c = 0; c < columns; ++c) {
      for (std::size_t r = 0; r < rows; ++r) out.push_back(r * columns + c);
    }
    return out;
  }
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < columns; ++k) {
      const bool back = order == "serpentine" && r % 2 == 1;
      out.push_back(r * columns + (back ? columns - 1 - k : k));
    }
  }
  return out;
}

std::optional<std::size_t> WorkcellLoops::loop_of(std::size_t operation) const {
  for (std::size_t l = 0; l < loops.size(); ++l) {
    for (const std::size_t o : loops[l].operations) {
      if (o == operation) return l;
    }
  }
  return std::nullopt;
}

WorkcellSpec WorkcellLoops::expand(const WorkcellSpec& written,
                                   const std::vector<std::vector<std::size_t>>& holds,
                                   const Mover& mover) const {
  const std::size_t n = written.operations.size();
  std::vector<std::optional<std::size_t>> in_loop(n);
  for (std::size_t l = 0; l < loops.size(); ++l) {
    for (const std::size_t o : loops[l].operations) in_loop[o] = l;
  }
  std::vector<const Move*> move_of(n, nullptr);
  for (const Move& m : moves) move_of[m.operation] = &m;

  WorkcellSpec out = written;
  out.operations.clear();
  // The written-out index of each operation: plain[i] outside loops, copy[i][k] for iteration
  // k of a loop operation (kNone where its `every` skips the iteration).
  std::vector<std::size_t> plain(n, kNone);
  std::vector<std::vector<std::size_t>> copy(n);
  // Which written operation, and iteration, each written-out one comes from.
  std::vector<std::pair<std::size_t, std::size_t>> origin;
  auto emit = [&](WorkcellSpec::Operation op, std::size_t from, std::size_t k) {
    if (out.operations.size() >= kMaxExpanded) {
      throw Error(
          in_loop[from].value_or(0), std::nullopt,
          fmt::format(
              "its loops write out more than {} operations; a workcell takes at most that many",
              kMaxExpanded));
    }
    op.after.clear();
    out.operations.push_back(std::move(op));
    origin.emplace_back(from, k);
    return out.operations.size() - 1;
  };
  // The point of a pattern at iteration k of a loop.
  auto point = [&](const Loop& loop, const End& e, std::size_t k) {
    const std::size_t iterations = loop.order.size();
    const std::size_t at = e.next ? k + 1 : k;
    const std::size_t i =
        e.index == loop.pattern ? loop.order[at % iterations] : at % count(e.index);
    return patterns[e.index].first_place + i;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto l = in_loop[i];
    if (!l) {
      plain[i] = emit(written.operations[i], i, 0);
      continue;
    }
    const Loop& loop = loops[*l];
    if (loop.operations.front() != i) continue;  // written out with the loop's first
    const std::size_t iterations = loop.order.size();
    for (const std::size_t o : loop.operations) copy[o].assign(iterations, kNone);
    for (std::size_t k = 0; k < iterations; ++k) {
      for (const std::size_t o : loop.operations) {
        const WorkcellSpec::Operation& op = written.operations[o];
        if ((k + 1) % op.every != 0) continue;
        WorkcellSpec::Operation c = op;
        c.name = fmt::format("{} {}", op.name, k + 1);
        c.every = 1;
        if (const Move* m = move_of[o]) {
          std::array<std::size_t, 2> ends{};
          for (std::size_t e = 0; e < 2; ++e) {
            ends[e] = m->ends[e].pattern ? point(loop, m->ends[e], k) : m->ends[e].index;
          }
          c.move = ends;
          try {
            c.duration = engine::TimeDistribution::canonical(
                engine::Distribution::constant(mover(op.resource, ends[0], ends[1])));
          } catch (const std::invalid_argument& e) {
            throw Error(
                *l, o,
                fmt::format("operation '{}' from '{}' to '{}': {}", c.name,
                            written.places[ends[0]].name, written.places[ends[1]].name, e.what()));
          }
        }
        copy[o][k] = emit(std::move(c), o, k);
      }
    }
    for (const std::size_t o : loop.operations) {
      bool runs = false;
      for (const std::size_t c : copy[o]) runs = runs || c != kNone;
      if (!runs) {
        throw Error(
            *l, std::nullopt,
            fmt::format("operation '{}' runs every {} iterations, but its loop has only {}",
                        written.operations[o].name, written.operations[o].every, iterations));
      }
    }
  }
  // An operation of a loop seen from outside it: its last run of the pass, or its first.
  auto last = [&](std::size_t o) {
    if (!in_loop[o]) return plain[o];
    for (std::size_t k = copy[o].size(); k-- > 0;) {
      if (copy[o][k] != kNone) return copy[o][k];
    }
    return kNone;
  };
  auto first = [&](std::size_t o) {
    if (!in_loop[o]) return plain[o];
    for (const std::size_t c : copy[o]) {
      if (c != kNone) return c;
    }
    return kNone;
  };
  // Iteration k - back of the same loop: which run, how many passes back; none where the
  // operation skips that iteration.
  auto earlier = [&](std::size_t o, std::size_t k,
                     std::uint32_t back) -> std::optional<std::pair<std::size_t, std::uint32_t>> {
    const auto iterations = static_cast<std::int64_t>(copy[o].size());
    std::int64_t at = static_cast<std::int64_t>(k) - back;
    std::uint32_t passes = 0;
    if (at < 0) {
      passes = static_cast<std::uint32_t>((-at + iterations - 1) / iterations);
      at += static_cast<std::int64_t>(passes) * iterations;
    }
    const std::size_t c = copy[o][static_cast<std::size_t>(at)];
    if (c == kNone) return std::nullopt;
    return std::pair{c, passes};
  };
  for (std::size_t v = 0; v < out.operations.size(); ++v) {
    const auto [o, k] = origin[v];
    for (const WorkcellSpec::Wait& w : written.operations[o].after) {
      WorkcellSpec::Wait mapped = w;
      if (in_loop[o] && in_loop[o] == in_loop[w.operation]) {
        const auto e = earlier(w.operation, k, w.cycles_back);
        if (!e) continue;  // no run there: no wait, as for `every`
        mapped.operation = e->first;
        mapped.cycles_back = e->second;
      } else {
        mapped.operation = last(w.operation);
      }
      out.operations[v].after.push_back(std::move(mapped));
    }
  }
  // `holds`: the held operation's next run waits for this one.
  for (std::size_t i = 0; i < n; ++i) {
    for (const std::size_t x : holds[i]) {
      if (in_loop[i] && in_loop[i] == in_loop[x]) {
        const std::size_t iterations = copy[i].size();
        for (std::size_t k = 0; k < iterations; ++k) {
          if (copy[i][k] == kNone) continue;
          const std::size_t next = (k + 1) % iterations;
          if (copy[x][next] == kNone) continue;
          out.operations[copy[x][next]].after.push_back({copy[i][k], next == 0 ? 1u : 0u});
        }
        continue;
      }
      out.operations[first(x)].after.push_back({last(i), 1});
    }
  }
  std::set<std::string> names;
  for (std::size_t v = 0; v < out.operations.size(); ++v) {
    if (!names.insert(out.operations[v].name).second) {
      const std::size_t o = origin[v].first;
      throw Error(in_loop[o].value_or(0), std::nullopt,
                  fmt::format("its loops write out two operations named '{}'; rename the one "
                              "written so",
                              out.operations[v].name));
    }
  }
  return out;
}

}  // namespace cropline::models
