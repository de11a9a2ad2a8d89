#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <boost/graph/adjacency_list.hpp>

#include "models/line/ItemAttributes.hpp"
#include "models/line/LineSpec.hpp"

namespace cropline::models {

// The line as a directed graph: one vertex per component, one edge per transfer. Built and
// checked before any run: names unique, no dangling transfer, each component with a way out
// (several only with a route rule, or from a buffer that the next machines share), sinks with
// none, every component reachable from a source and reaching a sink, and no loop that can
// deadlock when full.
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
  struct Out {
    std::size_t component;
    std::size_t transfer;  // index into LineSpec::transfers
  };
  // The one component a component sends its items to; none for a sink or a split.
  std::optional<std::size_t> downstream(std::size_t component) const;
  // Where each component sends its items, in the order of the transfers (none for a sink).
  std::vector<Out> downstreams(std::size_t component) const;
  // Transfers out of a component (not counting where a crop cell sends its failed items).
  std::size_t transfers_out(std::size_t component) const;
  std::vector<std::size_t> upstream(std::size_t component) const;
  const ItemAttributes& attributes() const { return attributes_; }
  // For a sender routed by attribute: the destination (its place in downstreams()) of each
  // value of the attribute it reads.
  std::vector<std::size_t> destinations_by_value(std::size_t component) const;

 private:
  // Weights and priorities only where a route uses them.
  void check_routes() const;
  // Refuses a loop that can deadlock when full, naming its circuit.
  void check_loops() const;
  // Every crew a station names is declared.
  void check_crews() const;
  // Every calendar named is declared, named by what can follow one, and can be followed.
  void check_calendars() const;

  const LineSpec& spec_;
  ItemAttributes attributes_;
  Graph graph_;
  std::vector<std::size_t> order_;
};

}  // namespace cropline::models
