#include "cli/QueueDemo.hpp"

#include <vector>

#include <fmt/format.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/Distribution.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/Tally.hpp"
#include "engine/TimeWeighted.hpp"

namespace cropline::cli {
namespace {

using engine::Time;

struct Replication {
  double wait, in_system, events;
};

engine::Process customer(engine::Simulation& sim, engine::Resource& server, Time service,
                         engine::Tally& waits, engine::TimeWeighted& in_system) {
  const Time arrived = sim.now();
  in_system.add(arrived, 1);
  {
    auto lease = co_await server.acquire();
    waits.add((sim.now() - arrived).to_seconds());
    co_await sim.delay(service);
  }
  in_system.add(sim.now(), -1);
}

engine::Process source(engine::Simulation& sim, engine::Resource& server, double lambda, double mu,
                       engine::Tally& waits, engine::TimeWeighted& in_system) {
  engine::RandomStream arrivals = sim.random_stream("arrivals");
  engine::RandomStream services = sim.random_stream("services");
  const auto gap = engine::Distribution::exponential(1 / lambda);
  const auto work = engine::Distribution::exponential(1 / mu);
  for (;;) {
    co_await sim.delay(gap.sample_time(arrivals));
    sim.start(customer(sim, server, work.sample_time(services), waits, in_system));
  }
}

Replication replicate(const QueueDemoOptions& o, int r) {
  engine::Simulation sim(o.seed, static_cast<std::uint64_t>(r));
  engine::Resource server(sim, "server");
  engine::Tally waits;
  engine::TimeWeighted in_system;
  sim.start(source(sim, server, o.lambda, o.mu, waits, in_system));
  const Time warmup = Time::seconds(o.warmup_s);
  sim.schedule(
      warmup,
      [&] {
        waits.reset();
        in_system.reset(sim.now());
      },
      engine::priority::late);
  sim.run_until(warmup + Time::seconds(o.window_s));
  return {waits.mean(), in_system.mean(sim.now()), static_cast<double>(sim.events_processed())};
}

}  // namespace

std::string run_queue_demo(const QueueDemoOptions& o) {
  if (!(o.lambda > 0 && o.mu > o.lambda)) {
    throw std::invalid_argument(
        fmt::format("M/M/1 needs 0 < lambda < mu, got lambda {} mu {}", o.lambda, o.mu));
  }
  std::vector<double> waits, in_system;
  double events = 0;
  for (int r = 0; r < o.replications; ++r) {
    const Replication rep = replicate(o, r);
    waits.push_back(rep.wait);
    in_system.push_back(rep.in_system);
    events += rep.events;
  }
  const double rho = o.lambda / o.mu;
  const auto w = engine::ConfidenceInterval::student_t(waits);
  const auto l = engine::ConfidenceInterval::student_t(in_system);
  std::string out = fmt::format(
      "M/M/1, lambda {} /s, mu {} /s, rho {:.3f}: {} replications of {} s after {} s warm-up, "
      "{:.0f} events\n",
      o.lambda, o.mu, rho, o.replications, o.window_s, o.warmup_s, events);
  out += fmt::format("{:<28}{:>10}{:>22}{:>10}\n", "", "exact", "simulated (95 % CI)", "inside");
  auto row = [&](const char* name, double exact, const engine::ConfidenceInterval& ci) {
    return fmt::format("{:<28}{:>10.4f}{:>12.4f} +- {:<7.4f}{:>10}\n", name, exact, ci.mean,
                       ci.half_width, ci.contains(exact) ? "yes" : "no");
  };
  out += row("mean wait in queue (s)", rho / (o.mu - o.lambda), w);
  out += row("mean number in system", rho / (1 - rho), l);
  return out;
}

}  // namespace cropline::cli
