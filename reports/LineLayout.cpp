#include "reports/LineLayout.hpp"

#include <algorithm>
#include <deque>
#include <limits>

#include "models/cells/Workcell.hpp"
#include "models/equipment/Buffer.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Station.hpp"
#include "models/line/LineGraph.hpp"
#include "models/presets/Presets.hpp"

namespace cropline::reports {
namespace {

using models::LineSpec;

constexpr double kColumnGap = 70, kRowGap = 40, kMargin = 30;
constexpr double kCellW = 300, kCellH = 230, kCellPad = 30;

}  // namespace

LineLayout::LineLayout(const LineSpec& line) {
  const std::size_t n = line.components.size();
  for (const auto& c : line.components) {
    Box b;
    b.name = c->name();
    b.kind = std::string(c->kind().name);
    b.role = models::role_name(c->kind().role);
    b.w = 90;
    b.h = 56;
    if (c->kind().role == models::Role::source || c->kind().role == models::Role::sink) {
      b.w = 70;
      b.h = 44;
    }
    if (const auto* st = LineSpec::get<models::Station>(c)) {
      b.servers = st->servers;
      b.h = 56 + 14 * static_cast<double>(std::min<std::size_t>(st->servers, 8) - 1);
    }
    if (const auto* sink = LineSpec::get<models::Sink>(c)) b.scrap = sink->scrap;
    if (const auto* buf = LineSpec::get<models::Buffer>(c)) {
      if (!models::Buffer::unlimited(*buf)) b.capacity = buf->capacity;
      b.w = 70;
    }
    if (const auto* belt = LineSpec::get<models::Conveyor>(c)) {
      b.length_m = belt->length.m();
      b.capacity = models::Conveyor::capacity_of(*belt);
      // To length where it fits a page; a very short or long belt at the nearest that does.
      b.w = std::clamp(belt->length.m() * kPixelsPerMetre * 1.5, 80.0, 600.0);
      b.h = 26;
    }
    b.cell = models::Presets::workcell_of(c);
    if (b.cell) {
      b.w = kCellW;
      b.h = kCellH;
    }
    boxes_.push_back(std::move(b));
  }
  // The transfers, and where crop cells send their failed items.
  std::vector<std::pair<std::string, std::string>> edges;
  for (const auto& t : line.transfers) edges.emplace_back(t.from, t.to);
  for (const auto& [from, to] : line.failed_to) edges.emplace_back(from, to);
  for (const auto& [from_name, to_name] : edges) {
    const auto named = [&](const std::string& wanted) {
      return std::find_if(boxes_.begin(), boxes_.end(),
                          [&](const Box& b) { return b.name == wanted; });
    };
    const auto from = named(from_name), to = named(to_name);
    if (from != boxes_.end() && to != boxes_.end()) {
      links_.push_back({std::size_t(from - boxes_.begin()), std::size_t(to - boxes_.begin())});
    }
  }
  // Columns: the longest path from a source, over the transfers that do not close a loop (a
  // rework loop's way back is drawn, but does not push its target to the right).
  std::vector<std::size_t> column(n, 0);
  std::vector<bool> placed(n, false);
  {
    std::vector<std::size_t> order;
    const models::LineGraph graph(line);
    order = graph.topological_order();
    if (order.empty()) {
      // A line with a loop: breadth first from the sources.
      std::deque<std::size_t> queue;
      std::vector<bool> seen(n, false);
      for (std::size_t i = 0; i < n; ++i) {
        if (line.components[i]->kind().role == models::Role::source) {
          queue.push_back(i);
          seen[i] = true;
        }
      }
      while (!queue.empty()) {
        const std::size_t u = queue.front();
        queue.pop_front();
        order.push_back(u);
        for (const auto& l : links_) {
          if (l[0] == u && !seen[l[1]]) {
            seen[l[1]] = true;
            queue.push_back(l[1]);
          }
        }
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (!seen[i]) order.push_back(i);
      }
    }
    std::vector<std::size_t> rank(n);
    for (std::size_t k = 0; k < order.size(); ++k) rank[order[k]] = k;
    for (const std::size_t v : order) {
      for (const auto& l : links_) {
        if (l[1] == v && rank[l[0]] < rank[v]) column[v] = std::max(column[v], column[l[0]] + 1);
      }
    }
  }
  // Positions given in the scenario first; the rest below them, column by column.
  double given_bottom = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = line.positions.find(boxes_[i].name);
    if (it == line.positions.end()) continue;
    boxes_[i].x = kMargin + it->second[0] * kPixelsPerMetre;
    boxes_[i].y = kMargin + it->second[1] * kPixelsPerMetre;
    placed[i] = true;
    given_bottom = std::max(given_bottom, boxes_[i].y + boxes_[i].h + kRowGap);
  }
  const std::size_t columns = n == 0 ? 0 : *std::max_element(column.begin(), column.end()) + 1;
  std::vector<double> col_w(columns, 0), col_h(columns, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (placed[i]) continue;
    col_w[column[i]] = std::max(col_w[column[i]], boxes_[i].w);
    col_h[column[i]] += boxes_[i].h + kRowGap;
  }
  const double tallest = columns == 0 ? 0 : *std::max_element(col_h.begin(), col_h.end());
  double x = kMargin;
  for (std::size_t c = 0; c < columns; ++c) {
    // Each column centred on the tallest, so that a chain runs along one line.
    double y = std::max(kMargin, given_bottom) + (tallest - col_h[c]) / 2;
    for (std::size_t i = 0; i < n; ++i) {
      if (placed[i] || column[i] != c) continue;
      boxes_[i].x = x + (col_w[c] - boxes_[i].w) / 2;
      boxes_[i].y = y;
      y += boxes_[i].h + kRowGap;
    }
    if (col_w[c] > 0) x += col_w[c] + kColumnGap;
  }
  for (Box& b : boxes_) {
    width_ = std::max(width_, b.x + b.w + kMargin);
    height_ = std::max(height_, b.y + b.h + kMargin);
    if (!b.cell || b.cell->places.empty()) continue;
    // The places seen from above, x to the right and y up, scaled to fill the box.
    double lo_x = std::numeric_limits<double>::max(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
    for (const auto& p : b.cell->places) {
      lo_x = std::min(lo_x, p.at[0]);
      hi_x = std::max(hi_x, p.at[0]);
      lo_y = std::min(lo_y, p.at[1]);
      hi_y = std::max(hi_y, p.at[1]);
    }
    const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1e-6});
    const double scale = std::min(b.w - 2 * kCellPad, b.h - 2 * kCellPad - 30) / span;
    const double cx = (lo_x + hi_x) / 2, cy = (lo_y + hi_y) / 2;
    for (const auto& p : b.cell->places) {
      b.places.push_back({p.name, b.x + b.w / 2 + (p.at[0] - cx) * scale,
                          b.y + (b.h - 30) / 2 + 10 - (p.at[1] - cy) * scale});
    }
  }
}

}  // namespace cropline::reports
