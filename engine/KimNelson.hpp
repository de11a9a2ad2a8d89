#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace cropline::engine {

// Kim and Nelson's fully sequential procedure KN (ACM Transactions on Modeling
// and Computer Simulation 11(3), 2001) for
// choosing, of k systems, the one with the largest mean. Whenever the best mean exceeds every
// other by at least `delta` (the indifference zone), it chooses the best with probability at
// least 1 - alpha. Observations are taken in rounds, observation r of every system still in
// together, so that common random numbers may tie them: each pair is judged by the variance of
// its paired differences, which common random numbers shrink, and with it the observations
// needed. The guarantee assumes normal observations (a long run's mean is close to one); it
// says nothing of lines within delta of the best.
//
// After a first stage of n0 observations of each system, S2(i, l) is the variance of the
// differences of i and l, with n0 - 1 degrees of freedom, and
//   eta = ((2 alpha / (k - 1))^(-2 / (n0 - 1)) - 1) / 2,  h2 = 2 eta (n0 - 1).
// At every r from n0 on, system i leaves when its mean falls below another's by more than
//   W(i, l, r) = max(0, delta / (2 r) (h2 S2(i, l) / delta^2 - r)),
// judged against every system in at r. It ends when one is left, or when every W of those left
// is 0 (r >= h2 S2 / delta^2 for each pair): then the largest mean is chosen.
class KimNelson {
 public:
  // Throws std::invalid_argument for fewer than two systems, n0 < 2, a delta that is not
  // positive and finite, or alpha outside (0, 1).
  KimNelson(std::size_t systems, std::uint64_t first_stage, double delta, double alpha = 0.05);

  static double eta(std::size_t systems, std::uint64_t first_stage, double alpha);
  double h2() const { return h2_; }
  std::size_t systems() const { return sums_.size(); }
  std::uint64_t first_stage() const { return n0_; }

  // Observation r = observations() of every system: `values[i]` is system i's, read only for
  // those still in. The first stage's are kept to estimate the variances; from n0 on each
  // round screens. Precondition: !done().
  void add(std::span<const double> values);

  std::uint64_t observations() const { return r_; }
  bool done() const { return done_; }
  bool in(std::size_t i) const { return !fate_[i].out; }
  std::vector<std::size_t> survivors() const;
  // The observations of each system after which every W of the systems still in is 0, so the
  // procedure has ended (once the first stage is in); infinite before.
  double bound() const;

  struct Fate {
    bool out = false;
    std::uint64_t observations = 0;  // taken of it: when it left, or so far
    std::size_t by = 0;              // the first system whose mean it fell below, when out
  };
  const Fate& fate(std::size_t i) const { return fate_[i]; }
  // The mean of system i over the observations taken of it.
  double mean(std::size_t i) const;
  // The system still in with the largest mean (the first of equals): the choice once done().
  std::size_t leader() const;
  // Whether another system still in has exactly the leader's mean.
  bool tied() const;
  // bound() as the first stage left it, over every system: the most observations it may take.
  double first_bound() const { return first_bound_; }
  // The sample variance of the differences of i and l in the first stage.
  double pair_variance(std::size_t i, std::size_t l) const { return s2_[i * systems() + l]; }

 private:
  void estimate_variances();
  void screen();

  std::uint64_t n0_;
  double delta_;
  double h2_;
  std::uint64_t r_ = 0;
  bool done_ = false;
  double first_bound_ = std::numeric_limits<double>::infinity();
  std::vector<double> sums_;
  std::vector<double> first_;  // first_[j * k + i]: observation j of system i, in the first stage
  std::vector<double> s2_;     // s2_[i * k + l]
  std::vector<Fate> fate_;
};

}  // namespace cropline::engine
