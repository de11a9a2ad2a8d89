#include "engine/KimNelson.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cropline::engine {

KimNelson::KimNelson(std::size_t systems, std::uint64_t first_stage, double delta, double alpha)
    : n0_(first_stage), delta_(delta), sums_(systems, 0.0), fate_(systems) {
  if (systems < 2) throw std::invalid_argument("KN chooses among two systems or more");
  if (first_stage < 2) throw std::invalid_argument("KN's first stage needs two observations");
  if (!(delta > 0) || !std::isfinite(delta)) {
    throw std::invalid_argument("KN's indifference zone must be positive and finite");
  }
  if (!(alpha > 0 && alpha < 1)) throw std::invalid_argument("KN's alpha must lie in (0, 1)");
  h2_ = 2 * eta(systems, first_stage, alpha) * static_cast<double>(first_stage - 1);
  first_.reserve(systems * first_stage);
}

double KimNelson::eta(std::size_t systems, std::uint64_t first_stage, double alpha) {
  const double k = static_cast<double>(systems), n0 = static_cast<double>(first_stage);
  return 0.5 * (std::pow(2 * alpha / (k - 1), -2 / (n0 - 1)) - 1);
}

void KimNelson::add(std::span<const double> values) {
  if (done_) throw std::logic_error("KN has ended: no more observations");
  if (values.size() != systems()) throw std::invalid_argument("KN takes one value a system");
  for (std::size_t i = 0; i < systems(); ++i) {
    if (fate_[i].out) continue;
    sums_[i] += values[i];
    ++fate_[i].observations;
  }
  ++r_;
  if (r_ <= n0_) first_.insert(first_.end(), values.begin(), values.end());
  if (r_ == n0_) estimate_variances();
  if (r_ >= n0_) screen();
}

void KimNelson::estimate_variances() {
  const std::size_t k = systems();
  s2_.assign(k * k, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t l = i + 1; l < k; ++l) {
      const double mean_difference = (sums_[i] - sums_[l]) / static_cast<double>(n0_);
      double squares = 0;
      for (std::uint64_t j = 0; j < n0_; ++j) {
        const double d = first_[j * k + i] - first_[j * k + l] - mean_difference;
        squares += d * d;
      }
      s2_[i * k + l] = s2_[l * k + i] = squares / static_cast<double>(n0_ - 1);
    }
  }
  first_ = {};  // needed no more
  first_bound_ = bound();
}

void KimNelson::screen() {
  const std::size_t k = systems();
  const double r = static_cast<double>(r_);
  const std::vector<std::size_t> old = survivors();
  std::vector<double> means(k);
  for (const std::size_t i : old) means[i] = mean(i);
  for (const std::size_t i : old) {
    for (const std::size_t l : old) {
      if (l == i) continue;
      const double w =
          std::max(0.0, delta_ / (2 * r) * (h2_ * s2_[i * k + l] / (delta_ * delta_) - r));
      if (means[i] < means[l] - w) {
        fate_[i].out = true;
        fate_[i].by = l;
        break;
      }
    }
  }
  done_ = survivors().size() == 1 || r >= bound();
}

std::vector<std::size_t> KimNelson::survivors() const {
  std::vector<std::size_t> in;
  for (std::size_t i = 0; i < systems(); ++i) {
    if (!fate_[i].out) in.push_back(i);
  }
  return in;
}

double KimNelson::bound() const {
  if (r_ < n0_) return std::numeric_limits<double>::infinity();
  const std::size_t k = systems();
  const std::vector<std::size_t> in = survivors();
  double most = 0;
  for (const std::size_t i : in) {
    for (const std::size_t l : in) {
      if (l != i) most = std::max(most, h2_ * s2_[i * k + l] / (delta_ * delta_));
    }
  }
  return most;
}

double KimNelson::mean(std::size_t i) const {
  return sums_[i] / static_cast<double>(fate_[i].observations);
}

std::size_t KimNelson::leader() const {
  std::size_t best = systems();
  for (const std::size_t i : survivors()) {
    if (best == systems() || mean(i) > mean(best)) best = i;
  }
  return best;
}

bool KimNelson::tied() const {
  const std::size_t best = leader();
  for (const std::size_t i : survivors()) {
    if (i != best && mean(i) == mean(best)) return true;
  }
  return false;
}

}  // namespace cropline::engine
