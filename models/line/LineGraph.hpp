#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <boost/graph/adjacency_list.hpp>

#include "models/line/LineSpec.hpp"

namespace cropline::models {

// The line as a directed graph: one vertex per component, one edge per transfer. Built and
// checked before any run: names unique, no dangling transfer, each source, buffer and station
// with exactly one way out, sinks with none, every component reachable from a source and
// reaching a sink.
class LineGraph {
 public:
  using Graph =
      boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, boost::no_property,
                            boost::property<boost::edge_index_t, std::size_t>>;

  // Throws LineError naming the first problem found.
  explicit LineGraph(const LineSpec& spec);

  const Graph& graph() const { return graph_; }
  std::size_t index_of(const std::string& name) const;
  // Component indices in flow order (upstream first); empty if the line has a cycle.
  const std::vector<std::size_t>& topological_order() const { return order_; }
  bool acyclic() const { return !order_.empty() || spec_.components.empty(); }
  // The component each component sends its items to (none for a sink).
  std::optional<std::size_t> downstream(std::size_t component) const;
  std::vector<std::size_t> upstream(std::size_t component) const;

 private:
  const LineSpec& spec_;
  Graph graph_;
  std::vector<std::size_t> order_;
};

}  // namespace cropline::models
