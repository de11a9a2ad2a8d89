#include "models/equipment/Buffer.hpp"

#include <fmt/format.h>

#include "models/line/Limits.hpp"
#include "models/line/LineContext.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;

ComponentSpecPtr read_buffer(std::string name, ParameterReader& r) {
  Buffer::Spec b{std::move(name), Buffer::unbounded};
  if (!r.has("capacity")) {
    r.error_here(fmt::format("{} is missing 'capacity' (a whole number of parts, or \"unbounded\")",
                             r.context()));
  } else if (r.string_if_any("capacity") == "unbounded") {
  } else if (auto c = r.integer("capacity", Need::required, 1, Limits::kBufferCapacity)) {
    b.capacity = static_cast<std::size_t>(*c);
  }
  if (r.failed()) return nullptr;
  return make_spec<Buffer>(std::move(b));
}

std::unique_ptr<LineComponent> build_buffer(const ComponentSpec& spec, LineContext& c) {
  return std::make_unique<Buffer>(c.sim, *LineSpec::get<Buffer>(spec));
}

}  // namespace

const ComponentKind& Buffer::kind() {
  static const ComponentKind k{"buffer",
                               "a first-in, first-out store of items between machines, of a "
                               "capacity or unbounded",
                               Role::buffer, &read_buffer, &build_buffer};
  return k;
}

}  // namespace cropline::models
