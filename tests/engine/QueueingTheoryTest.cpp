// The kernel against exact queueing theory, through processes and a Resource.
//
// How the run length was chosen. For M/M/1 at rho = 0.9 the time-average number in system over
// a window T has asymptotic variance about 2 rho (1 + rho) / ((1 - rho)^4 mu T) (Whitt 1989),
// i.e. 34200 / T: one window of 5e4 s has a standard deviation of 0.83 around L = 9. Twenty
// replications of 5e4 s after a 5e3 s warm-up (more than ten relaxation times,
// 1 / (mu (1 - sqrt(rho))^2) = 380 s) give a 99 % Student t half-width near 0.5, about 6 % of the
// exact value. Each check asserts (a) the exact value lies inside the 99 % interval of the
// replications and (b) the interval is narrower than 12 % of the exact value, so that a
// wrong model cannot pass by producing noisy output. The other cases are less variable and use
// the same design. All seeds are fixed.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/Distribution.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/Tally.hpp"
#include "engine/TimeWeighted.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

struct QueueRun {
  double mean_wait;       // time in queue per customer
  double mean_in_system;  // time average of customers present
};

class QueueModel {
 public:
  QueueModel(Simulation& sim, double lambda, Distribution service, std::size_t servers)
      : sim_(sim),
        servers_(sim, "servers", servers),
        arrivals_(sim.random_stream("arrivals")),
        services_(sim.random_stream("services")),
        interarrival_(Distribution::exponential(1.0 / lambda)),
        service_(std::move(service)) {}

  QueueRun run(Time warmup, Time window) {
    sim_.start(source());
    sim_.schedule(
        warmup,
        [this] {
          waits_.reset();
          in_system_.reset(sim_.now());
        },
        priority::late);
    sim_.run_until(warmup + window);
    return {waits_.mean(), in_system_.mean(sim_.now())};
  }

 private:
  Process source() {
    for (;;) {
      co_await sim_.delay(interarrival_.sample_time(arrivals_));
      sim_.start(customer(service_.sample_time(services_)));
    }
  }

  Process customer(Time service) {
    const Time arrived = sim_.now();
    in_system_.add(arrived, 1);
    {
      auto lease = co_await servers_.acquire();
      waits_.add((sim_.now() - arrived).to_seconds());
      co_await sim_.delay(service);
    }
    in_system_.add(sim_.now(), -1);
  }

  Simulation& sim_;
  Resource servers_;
  RandomStream arrivals_, services_;
  Distribution interarrival_, service_;
  Tally waits_;
  TimeWeighted in_system_;
};

struct Estimates {
  ConfidenceInterval wait, in_system;
};

Estimates replicate(double lambda, const Distribution& service, std::size_t servers, int reps) {
  std::vector<double> waits, in_system;
  for (int r = 0; r < reps; ++r) {
    Simulation sim(20261214, static_cast<std::uint64_t>(r));
    QueueModel model(sim, lambda, service, servers);
    const QueueRun run = model.run(5000_s, 50000_s);
    waits.push_back(run.mean_wait);
    in_system.push_back(run.mean_in_system);
  }
  return {ConfidenceInterval::student_t(waits, 0.99),
          ConfidenceInterval::student_t(in_system, 0.99)};
}

void expect_covers(const ConfidenceInterval& ci, double exact, const char* what) {
  EXPECT_TRUE(ci.contains(exact)) << what << ": exact " << exact << " outside [" << ci.lower()
                                  << ", " << ci.upper() << "]";
  EXPECT_LT(ci.half_width, 0.12 * exact) << what << ": interval too wide to test anything";
}

TEST(QueueingTheory, MM1) {
  const double lambda = 0.9, mu = 1.0, rho = lambda / mu;
  const Estimates e = replicate(lambda, Distribution::exponential(1 / mu), 1, 20);
  expect_covers(e.wait, rho / (mu - lambda), "M/M/1 Wq");
  expect_covers(e.in_system, rho / (1 - rho), "M/M/1 L");
}

TEST(QueueingTheory, MD1) {
  // Pollaczek-Khinchine with zero service variance: Wq = rho / (2 mu (1 - rho)).
  const double lambda = 0.9, mu = 1.0, rho = lambda / mu;
  const double wq = rho / (2 * mu * (1 - rho));
  const Estimates e = replicate(lambda, Distribution::constant(1 / mu), 1, 20);
  expect_covers(e.wait, wq, "M/D/1 Wq");
  expect_covers(e.in_system, rho + lambda * wq, "M/D/1 L");
}

TEST(QueueingTheory, MM2) {
  // Erlang C with c = 2 servers of rate mu, offered load a = lambda / mu.
  const double lambda = 1.8, mu = 1.0, a = lambda / mu;
  const int c = 2;
  const double rho = a / c;
  double sum = 0, term = 1;
  for (int k = 0; k < c; ++k) {
    if (k > 0) term *= a / k;
    sum += term;
  }
  const double tail = term * a / c / (1 - rho);  // a^c / (c! (1 - rho))
  const double p_wait = tail / (sum + tail);
  const double lq = p_wait * rho / (1 - rho);
  const Estimates e = replicate(lambda, Distribution::exponential(1 / mu), c, 20);
  expect_covers(e.wait, lq / lambda, "M/M/2 Wq");
  expect_covers(e.in_system, lq + a, "M/M/2 L");
}

TEST(QueueingTheory, SameSeedSameBitsOtherReplicationOtherBits) {
  auto once = [](std::uint64_t rep) {
    Simulation sim(7, rep);
    QueueModel model(sim, 0.9, Distribution::exponential(1.0), 1);
    const QueueRun r = model.run(100_s, 2000_s);
    return std::vector<double>{r.mean_wait, r.mean_in_system,
                               static_cast<double>(sim.events_processed())};
  };
  EXPECT_EQ(once(0), once(0));  // bit for bit
  EXPECT_NE(once(0), once(1));
  EXPECT_EQ(once(1), once(1));
}

}  // namespace
}  // namespace cropline::engine
