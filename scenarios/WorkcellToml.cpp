#include "scenarios/WorkcellToml.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace cropline::scenarios {
namespace {

// The shortest text that reads back as the same double, then its unit.
std::string seconds(double s) {
  return fmt::format("\"{} s\"", s);
}

std::string constant_seconds(const models::WorkcellSpec& spec, const std::string& op,
                             const engine::TimeDistribution& d) {
  if (d.min() != d.max()) {
    throw std::invalid_argument(fmt::format(
        "workcell '{}': operation '{}' has a random duration; only constant ones are written",
        spec.name, op));
  }
  return seconds(d.min());
}

// A resource's kind and limits, as the workcell's reader takes them.
std::string kinematics(const models::WorkcellSpec::Kinematics& k) {
  using K = models::WorkcellSpec::Kinematics;
  auto limits = [&] {
    std::string out =
        fmt::format("speed = \"{} m/s\"\nacceleration = \"{} m/s^2\"\n", k.speed, k.acceleration);
    if (std::isfinite(k.jerk)) out += fmt::format("jerk = \"{} m/s^3\"\n", k.jerk);
    return out;
  };
  switch (k.kind) {
    case K::Kind::tool_arm:
      return "kind = \"tool_arm\"\n" + limits();
    case K::Kind::gantry: {
      std::string out = "kind = \"gantry\"\n" + limits();
      if (k.sequential) out += "coordination = \"sequential\"\n";
      if (k.travel) {
        out += fmt::format("travel = [\"{} m\", \"{} m\", \"{} m\"]\n", (*k.travel)[0],
                           (*k.travel)[1], (*k.travel)[2]);
      }
      return out;
    }
    case K::Kind::joint_arm:
      return fmt::format(
          "kind = \"joint_arm\"\nlink1 = \"{} m\"\nlink2 = \"{} m\"\njoint_speed = \"{} deg/s\"\n"
          "joint_acceleration = \"{} deg/s^2\"\nvertical_speed = \"{} m/s\"\n"
          "vertical_acceleration = \"{} m/s^2\"\n",
          k.link1, k.link2, k.joint_speed_deg, k.joint_acceleration_deg, k.vertical_speed,
          k.vertical_acceleration);
  }
  return {};
}

}  // namespace

std::string WorkcellToml::quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string WorkcellToml::write(const models::WorkcellSpec& spec, std::string_view crop) {
  std::string out =
      fmt::format("[[component]]\ntype = \"workcell\"\nname = {}\n", quoted(spec.name));
  if (!crop.empty()) out += fmt::format("\n[component.crop]\n{}", crop);
  for (std::size_t r = 0; r < spec.resources.size(); ++r) {
    if (r < spec.breakdowns.size() && !spec.breakdowns[r].empty()) {
      throw std::invalid_argument(
          fmt::format("workcell '{}': resource '{}' breaks down; breakdowns are not written",
                      spec.name, spec.resources[r]));
    }
    out += fmt::format("\n[[component.resource]]\nname = {}\n", quoted(spec.resources[r]));
    if (r < spec.kinematics.size() && spec.kinematics[r]) out += kinematics(*spec.kinematics[r]);
  }
  for (const auto& p : spec.places) {
    // To the bit: the moves between them are timed from them again.
    out += fmt::format("\n[[component.place]]\nname = {}\nat = [\"{} m\", \"{} m\", \"{} m\"]\n",
                       quoted(p.name), p.at[0], p.at[1], p.at[2]);
  }
  for (const auto& z : spec.zones) {
    out += fmt::format("\n[[component.zone]]\nname = {}\n", quoted(z));
  }
  auto wait = [&](const models::WorkcellSpec::Wait& w) {
    const std::string& name = spec.operations.at(w.operation).name;
    return w.cycles_back == 0 ? name : fmt::format("{}@{}", name, w.cycles_back);
  };
  for (const auto& op : spec.operations) {
    out += fmt::format("\n[[component.operation]]\nname = {}\nby = {}\n", quoted(op.name),
                       quoted(spec.resources.at(op.resource)));
    const bool moves = op.resource < spec.kinematics.size() && spec.kinematics[op.resource];
    if (op.move && moves) {
      out += fmt::format("move = [{}, {}]\n", quoted(spec.places.at((*op.move)[0]).name),
                         quoted(spec.places.at((*op.move)[1]).name));
    } else {
      if (op.move) {
        out += fmt::format("# a move from {} to {}\n", quoted(spec.places.at((*op.move)[0]).name),
                           quoted(spec.places.at((*op.move)[1]).name));
      }
      out += fmt::format("duration = {}\n", constant_seconds(spec, op.name, op.duration));
    }
    if (op.every != 1) out += fmt::format("every = {}\n", op.every);
    if (op.takes) out += "takes = true\n";
    if (op.items != 1) out += fmt::format("items = {}\n", op.items);
    if (op.repeat != 1) {
      out += fmt::format("repeat = {}\nshift = {}\n", op.repeat,
                         constant_seconds(spec, op.name + " shift", op.shift));
    }
    if (op.outcome) out += "outcome = true\n";
    if (op.retries != 0) {
      out += fmt::format("retries = {}\nretry_time = {}\n", op.retries,
                         seconds(op.retry_time.to_seconds()));
    }
    if (op.clearing_time) {
      out += fmt::format("clearing_time = {}\n", seconds(op.clearing_time->to_seconds()));
    }
    if (op.delivers) out += "delivers = true\n";
    if (op.enters) out += fmt::format("enters = {}\n", quoted(spec.zones.at(*op.enters)));
    if (op.leaves) out += fmt::format("leaves = {}\n", quoted(spec.zones.at(*op.leaves)));
    std::string after;
    for (const auto& w : op.after) {
      if (w.lag != engine::Time::zero()) continue;
      after += fmt::format("{}{}", after.empty() ? "" : ", ", quoted(wait(w)));
    }
    if (!after.empty()) out += fmt::format("after = [{}]\n", after);
    for (const auto& w : op.after) {
      if (w.lag == engine::Time::zero()) continue;
      out += fmt::format("\n[[component.operation.lag]]\nafter = {}\ntime = {}\nby = {}\n",
                         quoted(wait(w)), seconds(w.lag.to_seconds()), quoted(w.lag_by));
    }
  }
  return out;
}

}  // namespace cropline::scenarios
