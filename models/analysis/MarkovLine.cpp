#include "models/analysis/MarkovLine.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "engine/InputError.hpp"
#include "models/equipment/Buffer.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/equipment/Station.hpp"
#include "models/line/LineGraph.hpp"

namespace cropline::models {
namespace {

enum Status : std::size_t { kStarved = 0, kBusy = 1, kBlocked = 2 };

struct State {
  std::vector<std::size_t> status;  // per station
  std::vector<std::size_t> level;   // per buffer
  bool operator<(const State& o) const {
    return status < o.status || (status == o.status && level < o.level);
  }
};

// Moves parts as far as they go at one instant: a blocked station hands its part to an idle
// successor or into a buffer with room; a starved station takes from its buffer, or straight
// from a blocked predecessor when there is no buffer between them.
void settle(State& s, const std::vector<std::size_t>& cap) {
  const std::size_t n = s.status.size();
  for (bool moved = true; moved;) {
    moved = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (s.status[i] == kBlocked && i + 1 < n) {
        if (s.status[i + 1] == kStarved && s.level[i] == 0) {
          s.status[i + 1] = kBusy;
          s.status[i] = kStarved;
          moved = true;
        } else if (s.level[i] < cap[i]) {
          ++s.level[i];
          s.status[i] = kStarved;
          moved = true;
        }
      }
      if (s.status[i] == kStarved) {
        if (i == 0) {
          s.status[i] = kBusy;
          moved = true;
        } else if (s.level[i - 1] > 0) {
          --s.level[i - 1];
          s.status[i] = kBusy;
          moved = true;
        } else if (s.status[i - 1] == kBlocked) {
          s.status[i - 1] = kStarved;
          s.status[i] = kBusy;
          moved = true;
        }
      }
    }
  }
}

}  // namespace

MarkovLine::MarkovLine(std::vector<double> rates, std::vector<std::size_t> buffers)
    : rates_(std::move(rates)), buffers_(std::move(buffers)) {
  const std::size_t n = rates_.size();
  if (n == 0) throw std::invalid_argument("a line needs at least one station");
  if (buffers_.size() + 1 != n) {
    throw std::invalid_argument(
        fmt::format("{} stations need {} buffers between them, got {}", n, n - 1, buffers_.size()));
  }
  for (const double r : rates_) {
    if (!(r > 0))
      throw std::invalid_argument(fmt::format("station rate must be positive, got {}", r));
  }

  std::map<State, std::size_t> index;
  std::vector<State> states;
  std::vector<std::tuple<std::size_t, std::size_t, double>> arcs;
  State start{std::vector<std::size_t>(n, kStarved), std::vector<std::size_t>(n - 1, 0)};
  settle(start, buffers_);
  index.emplace(start, 0);
  states.push_back(start);
  for (std::size_t k = 0; k < states.size(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      if (states[k].status[i] != kBusy) continue;
      State next = states[k];
      next.status[i] = i + 1 == n ? kStarved : kBlocked;
      settle(next, buffers_);
      auto [it, fresh] = index.emplace(next, states.size());
      if (fresh) states.push_back(next);
      arcs.emplace_back(k, it->second, rates_[i]);
    }
  }
  states_ = states.size();
  const auto m = static_cast<Eigen::Index>(states_);
  if (states_ > 20000) {
    throw std::invalid_argument(
        fmt::format("the line has {} states, too many for an exact solution", states_));
  }

  // Balance: Q^T pi = 0 with the last equation replaced by sum(pi) = 1.
  Eigen::MatrixXd qt = Eigen::MatrixXd::Zero(m, m);
  for (const auto& [from, to, rate] : arcs) {
    const auto f = static_cast<Eigen::Index>(from), t = static_cast<Eigen::Index>(to);
    qt(t, f) += rate;
    qt(f, f) -= rate;
  }
  qt.row(m - 1).setOnes();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  rhs(m - 1) = 1.0;
  const Eigen::VectorXd pi = qt.fullPivLu().solve(rhs);

  busy_.assign(n, 0);
  blocked_.assign(n, 0);
  starved_.assign(n, 0);
  for (std::size_t k = 0; k < states_; ++k) {
    const double p = pi(static_cast<Eigen::Index>(k));
    for (std::size_t i = 0; i < n; ++i) {
      (states[k].status[i] == kBusy      ? busy_
       : states[k].status[i] == kBlocked ? blocked_
                                         : starved_)[i] += p;
    }
  }
  throughput_ = rates_.back() * busy_.back();
}

}  // namespace cropline::models

namespace cropline::models {

MarkovLine MarkovLine::of_line(const LineSpec& line) {
  const LineGraph graph(line);
  for (std::size_t i = 0; i < line.components.size(); ++i) {
    if (const std::size_t n = graph.downstreams(i).size(); n > 1) {
      throw InputError(fmt::format(
          "{} '{}' splits its items between {} places: exact analysis "
          "needs a serial line",
          LineSpec::kind_of(line.components[i]), LineSpec::name_of(line.components[i]), n));
    }
  }
  std::vector<double> rates;
  std::vector<std::size_t> buffers;
  std::vector<std::string> names;
  std::optional<std::size_t> at;
  for (std::size_t i = 0; i < line.components.size(); ++i) {
    if (const auto* s = LineSpec::get<Source>(line.components[i])) {
      if (at || s->mode != Source::Mode::saturated || s->limit) {
        throw InputError("exact analysis needs one saturated source without a limit");
      }
      at = i;
    }
  }
  if (!at) throw InputError("exact analysis needs one saturated source");
  bool buffer_pending = false;
  for (std::optional<std::size_t> next = graph.downstream(*at); next;
       next = graph.downstream(*next)) {
    const auto& c = line.components[*next];
    if (const auto* m = LineSpec::get<Station>(c)) {
      const engine::Distribution t = m->process_time.canonical();
      const double mean = t.mean();
      const double var = t.variance();
      if (m->servers != 1 || m->breakdowns || !m->failure_modes.empty() || m->setup || m->shifts ||
          m->pack != 0 || m->unpack || std::abs(var - mean * mean) > 1e-9 * mean * mean ||
          t.min() != 0) {
        throw InputError(fmt::format(
            "station '{}' is not a single reliable server with exponential times", m->name));
      }
      if (!rates.empty() && !buffer_pending) buffers.push_back(0);
      buffer_pending = false;
      rates.push_back(1.0 / mean);
      names.push_back(m->name);
    } else if (const auto* b = LineSpec::get<Buffer>(c)) {
      if (b->capacity == Buffer::unbounded) {
        throw InputError(
            fmt::format("buffer '{}' is unbounded: the chain would be infinite", b->name));
      }
      buffers.push_back(b->capacity);
      buffer_pending = true;
    } else if (LineSpec::get<Sink>(c)) {
      break;
    } else {
      throw InputError(fmt::format(
          "{} '{}' is not a station or a buffer: exact analysis covers serial lines of "
          "stations with exponential process times and finite buffers; simulate the line, or "
          "schedule it if it is deterministic",
          LineSpec::kind_of(c), LineSpec::name_of(c)));
    }
    if (graph.upstream(*next).size() > 1) {
      throw InputError("exact analysis needs a serial line without merges");
    }
  }
  if (line.shifts) throw InputError("exact analysis does not cover shifts");
  if (!line.component_calendars.empty() || !line.maintenance.empty()) {
    throw InputError("exact analysis does not cover calendars or planned maintenance");
  }
  MarkovLine chain(std::move(rates), std::move(buffers));
  chain.names_ = std::move(names);
  return chain;
}

std::string MarkovLine::station_name(std::size_t i) const {
  return i < names_.size() ? names_[i] : fmt::format("station {}", i + 1);
}

std::string MarkovLine::text(const std::string& scenario) const {
  std::string out = fmt::format("{}: exact steady state of {} states\n  throughput_per_h {:.6f}\n",
                                scenario, states_, 3600 * throughput_);
  std::size_t width = 0;
  for (std::size_t i = 0; i < busy_.size(); ++i) width = std::max(width, station_name(i).size());
  for (std::size_t i = 0; i < busy_.size(); ++i) {
    out += fmt::format("  {:<{}}  busy {:.4f}  blocked {:.4f}  starved {:.4f}\n", station_name(i),
                       width, busy_[i], blocked_[i], starved_[i]);
  }
  return out;
}

nlohmann::json MarkovLine::json(const std::string& scenario) const {
  nlohmann::json stations = nlohmann::json::array();
  for (std::size_t i = 0; i < busy_.size(); ++i) {
    stations.push_back({{"name", station_name(i)},
                        {"busy", busy_[i]},
                        {"blocked", blocked_[i]},
                        {"starved", starved_[i]}});
  }
  return {{"scenario", scenario},
          {"states", states_},
          {"throughput_per_h", 3600 * throughput_},
          {"stations", stations}};
}

}  // namespace cropline::models
