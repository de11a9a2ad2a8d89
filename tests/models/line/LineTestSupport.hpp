#pragma once

#include "models/line/Components.hpp"
#include "models/line/LineSpec.hpp"

namespace cropline::models {

// A washer feeding two packers (2 s and 3 s) behind a split by `rule`, without buffers.
inline LineSpec split_line(RouteRule rule, double wash_s) {
  using engine::Distribution;
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
      Station::Spec{"wash", engine::in_seconds(Distribution::constant(wash_s)), 1, {}, {}},
      Station::Spec{"pack_a", engine::in_seconds(Distribution::constant(2.0)), 1, {}, {}},
      Station::Spec{"pack_b", engine::in_seconds(Distribution::constant(3.0)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", "wash"},
                 {"wash", "pack_a"},
                 {"wash", "pack_b"},
                 {"pack_a", "out"},
                 {"pack_b", "out"}};
  s.routes["wash"] = rule;
  return s;
}

}  // namespace cropline::models
