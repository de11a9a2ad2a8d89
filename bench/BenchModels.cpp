#include "bench/BenchModels.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "engine/ConfidenceInterval.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/Store.hpp"
#include "engine/detail/DaryHeap.hpp"

namespace cropline::bench {
namespace {

using namespace engine;

// Exp(mean) in ticks from one uniform, as Distribution::exponential draws it.
inline std::int64_t exp_ticks(RandomStream& rng, double mean_s = 1.0) {
  return std::llround(-mean_s * std::log1p(-rng.uniform01()) * 1e9);
}

std::int64_t ticks(double seconds) {
  return Time::seconds(seconds).ticks();
}

// ---- PHOLD, bare reference: the same heap layout and (time, sequence) order as the kernel.
struct BareEntry {
  std::int64_t time;
  std::uint64_t order;
  bool operator<(const BareEntry& o) const {
    return time < o.time || (time == o.time && order < o.order);
  }
};

// A bare entry with a word that says what an event runs, as the kernel's entries carried it
// until 2026-12-23 (24 bytes, not 16; now they pack it into the order). Here it says how many
// events the entry counts as, always one.
struct CarryingEntry : BareEntry {
  std::uint64_t target;
};

// kKernelSelection: a full set of children gives up its least as in the kernel's heap
// (least_of_four, without a branch); otherwise by the textbook scan, branching on each child.
template <class Entry, bool kKernelSelection>
class BareHeap {
 public:
  void push(Entry e) {
    std::size_t hole = v_.size();
    v_.push_back(e);
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / 4;
      if (!(e < v_[parent])) break;
      v_[hole] = v_[parent];
      hole = parent;
    }
    v_[hole] = e;
  }
  Entry pop() {
    const Entry top = v_.front(), last = v_.back();
    v_.pop_back();
    const std::size_t n = v_.size();
    if (n == 0) return top;
    std::size_t hole = 0;
    for (;;) {
      const std::size_t first = hole * 4 + 1;
      if (first >= n) break;
      const std::size_t best =
          kKernelSelection && first + 4 <= n
              ? engine::detail::least_of_four(v_.data(), first)
              : engine::detail::least_by_scan(v_.data(), first, std::min(first + 4, n));
      if (!(v_[best] < last)) break;
      v_[hole] = v_[best];
      hole = best;
    }
    v_[hole] = last;
    return top;
  }
  const Entry& top() const { return v_.front(); }

 private:
  std::vector<Entry> v_;
};

struct Hop {
  Simulation* sim;
  RandomStream* rng;
  void operator()() const { sim->schedule_in(Time::from_ticks(exp_ticks(*rng)), *this); }
};

Process hopper(Simulation& sim, RandomStream& rng) {
  for (;;) co_await sim.delay(Time::from_ticks(exp_ticks(rng)));
}

// ---- M/M/1 --------------------------------------------------------------------------------
Process mm1_customer(Simulation& sim, Resource& server, Time service, std::vector<double>& waits) {
  const Time arrived = sim.now();
  auto lease = co_await server.acquire();
  waits.push_back((sim.now() - arrived).to_seconds());
  co_await sim.delay(service);
}

Process mm1_source(Simulation& sim, Resource& server, std::uint64_t customers,
                   std::vector<double>& waits) {
  RandomStream arrivals = sim.random_stream("arrivals");
  RandomStream services = sim.random_stream("services");
  for (std::uint64_t i = 0; i < customers; ++i) {
    co_await sim.delay(Time::from_ticks(exp_ticks(arrivals, 1 / 0.9)));
    sim.start(mm1_customer(sim, server, Time::from_ticks(exp_ticks(services)), waits));
  }
}

// ---- Tandem line with blocking ------------------------------------------------------------
Process first_station(Simulation& sim, Store<std::uint64_t>& out, RandomStream& rng,
                      std::uint64_t& completions) {
  for (std::uint64_t part = 0;; ++part) {
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1.0)));
    ++completions;
    co_await out.put(part);  // blocked after service while the buffer is full
  }
}

Process middle_station(Simulation& sim, Store<std::uint64_t>& in, Store<std::uint64_t>& out,
                       RandomStream& rng, std::uint64_t& completions) {
  for (;;) {
    const std::uint64_t part = co_await in.get();
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1 / 1.1)));
    ++completions;
    co_await out.put(part);
  }
}

Process last_station(Simulation& sim, Store<std::uint64_t>& in, RandomStream& rng,
                     std::uint64_t& completions, std::uint64_t parts, std::vector<double>& out) {
  while (out.size() < parts) {
    (void)co_await in.get();
    co_await sim.delay(Time::from_ticks(exp_ticks(rng, 1.0)));
    ++completions;
    out.push_back(sim.now().to_seconds());
  }
}

// The standard error of a mean from 20 batch means of consecutive observations.
double batch_se(const std::vector<double>& batch_means) {
  return engine::ConfidenceInterval::student_t(batch_means).stddev /
         std::sqrt(static_cast<double>(batch_means.size()));
}

template <class Entry, bool kKernelSelection>
std::uint64_t phold_bare_loop(double horizon, int pending) {
  RandomStream rng(1, 0, "phold");
  BareHeap<Entry, kKernelSelection> heap;
  std::uint64_t seq = 0;
  const auto entry = [&](std::int64_t time) {
    if constexpr (std::is_same_v<Entry, CarryingEntry>) {
      return Entry{{time, seq++}, 1};
    } else {
      return Entry{time, seq++};
    }
  };
  for (int i = 0; i < pending; ++i) heap.push(entry(exp_ticks(rng)));
  const std::int64_t end = ticks(horizon);
  std::uint64_t n = 0;
  while (heap.top().time < end) {
    const Entry e = heap.pop();
    heap.push(entry(e.time + exp_ticks(rng)));
    if constexpr (std::is_same_v<Entry, CarryingEntry>) {
      n += e.target;
    } else {
      ++n;
    }
  }
  return n;
}

}  // namespace

std::uint64_t BenchModels::phold_bare(double horizon, int pending) {
  return phold_bare_loop<BareEntry, true>(horizon, pending);
}

std::uint64_t BenchModels::phold_bare_carrying(double horizon, int pending) {
  return phold_bare_loop<CarryingEntry, true>(horizon, pending);
}

std::uint64_t BenchModels::phold_bare_textbook(double horizon, int pending) {
  return phold_bare_loop<BareEntry, false>(horizon, pending);
}

void BenchModels::schedule_hops(Simulation& sim, RandomStream& rng, int n) {
  for (int i = 0; i < n; ++i) sim.schedule(Time::from_ticks(exp_ticks(rng)), Hop{&sim, &rng});
}

void BenchModels::start_hoppers(Simulation& sim, RandomStream& rng, int n) {
  for (int i = 0; i < n; ++i) sim.start(hopper(sim, rng));
}

std::uint64_t BenchModels::phold_raw(double horizon, int pending) {
  Simulation sim(1);
  RandomStream rng(1, 0, "phold");
  schedule_hops(sim, rng, pending);
  sim.run_until(Time::seconds(horizon));
  return sim.events_processed();
}

std::uint64_t BenchModels::phold_coroutine(double horizon, int pending) {
  Simulation sim(1);
  RandomStream rng(1, 0, "phold");
  start_hoppers(sim, rng, pending);
  sim.run_until(Time::seconds(horizon));
  return sim.events_processed() - static_cast<std::uint64_t>(pending);  // minus the starts
}

BenchModels::Mm1 BenchModels::mm1(std::uint64_t customers) {
  Simulation sim(1);
  Resource server(sim, "server");
  std::vector<double> waits;
  waits.reserve(customers);
  sim.start(mm1_source(sim, server, customers, waits));
  sim.run();
  std::vector<double> batches(20, 0.0);
  const std::size_t per = waits.size() / batches.size();
  double total = 0;
  for (std::size_t i = 0; i < waits.size(); ++i) {
    total += waits[i];
    if (i / per < batches.size()) batches[i / per] += waits[i] / static_cast<double>(per);
  }
  return {2 * customers, total / static_cast<double>(waits.size()), batch_se(batches)};
}

BenchModels::Tandem BenchModels::tandem(std::uint64_t parts) {
  Simulation sim(1);
  Store<std::uint64_t> b1(sim, "b1", 5), b2(sim, "b2", 5);
  RandomStream r1 = sim.random_stream("s1"), r2 = sim.random_stream("s2"),
               r3 = sim.random_stream("s3");
  std::uint64_t completions = 0;
  std::vector<double> out;
  out.reserve(parts);
  sim.start(first_station(sim, b1, r1, completions));
  sim.start(middle_station(sim, b1, b2, r2, completions));
  Process last = last_station(sim, b2, r3, completions, parts, out);
  sim.start(last);
  while (!last.finished() && sim.step()) {
  }
  // Throughput of each batch of parts: parts over the time they took to leave.
  std::vector<double> batches;
  const std::size_t per = out.size() / 20;
  for (std::size_t b = 0; b < 20; ++b) {
    const double from = b == 0 ? 0.0 : out[b * per - 1];
    batches.push_back(static_cast<double>(per) / (out[(b + 1) * per - 1] - from));
  }
  return {completions, static_cast<double>(out.size()) / out.back(), batch_se(batches)};
}

}  // namespace cropline::bench
