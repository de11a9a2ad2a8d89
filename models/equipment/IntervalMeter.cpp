#include "models/equipment/IntervalMeter.hpp"

namespace cropline::models {

IntervalMeter::IntervalMeter(const engine::TimeWeighted& wip, const engine::Counter& completed,
                             engine::Time start, engine::Time end, std::uint32_t n)
    : wip_(wip), completed_(completed), start_(start), span_(end - start), n_(n) {
  marks_.reserve(n + 1);
  marks_.push_back(so_far(start));
  next_end_ = end_of(1);
}

engine::Time IntervalMeter::end_of(std::uint32_t k) const {
  const engine::Time::rep q = span_.ticks() / n_, r = span_.ticks() % n_;
  return start_ + engine::Time::from_ticks(q * k + r * k / n_);
}

std::pair<double, std::uint64_t> IntervalMeter::so_far(engine::Time t) const {
  return {area_ + wip_.mean(t) * (t - wip_.start()).to_seconds(),
          completed_before_ + completed_.value()};
}

void IntervalMeter::close_before(engine::Time now) {
  // The last interval ends with the run, in finish.
  while (marks_.size() < n_ && next_end_ < now) {
    marks_.push_back(so_far(next_end_));
    next_end_ = marks_.size() < n_ ? end_of(static_cast<std::uint32_t>(marks_.size()))
                                   : engine::Time::max();
  }
}

void IntervalMeter::before_reset(engine::Time now) {
  close_before(now);
  const auto [area, completed] = so_far(now);
  area_ = area;
  completed_before_ = completed;
}

std::vector<IntervalMeter::Interval> IntervalMeter::finish(engine::Time end) {
  close_before(end);
  // Intervals that ended with the run's last change, or at its end, close here.
  while (marks_.size() < n_)
    marks_.push_back(so_far(end_of(static_cast<std::uint32_t>(marks_.size()))));
  marks_.push_back(so_far(end));
  std::vector<Interval> out(n_);
  for (std::uint32_t k = 0; k < n_; ++k) {
    const double length = (end_of(k + 1) - end_of(k)).to_seconds();
    out[k].wip = length > 0 ? (marks_[k + 1].first - marks_[k].first) / length : 0;
    out[k].completed = marks_[k + 1].second - marks_[k].second;
  }
  return out;
}

}  // namespace cropline::models
