#include "engine/Time.hpp"

namespace cropline::engine {

std::string Time::to_string() const {
  if (is_max()) return "inf";
  const rep magnitude = ticks_ < 0 ? -ticks_ : ticks_;
  std::string out = fmt::format("{}{}", ticks_ < 0 ? "-" : "", magnitude / kTicksPerSecond);
  rep frac = magnitude % kTicksPerSecond;
  if (frac != 0) {
    std::string digits = fmt::format("{:09d}", frac);
    digits.erase(digits.find_last_not_of('0') + 1);
    out += '.';
    out += digits;
  }
  out += " s";
  return out;
}

}  // namespace cropline::engine
