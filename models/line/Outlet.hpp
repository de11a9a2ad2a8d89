#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/RandomStream.hpp"
#include "engine/Store.hpp"
#include "models/equipment/Item.hpp"
#include "models/line/RouteRules.hpp"

namespace cropline::models {

// Where a component sends its items: one store, or several chosen by a rule. The component
// waits in `co_await outlet.put(item)`, blocked, until the destination the rule chose (or,
// for first_available and priority, any destination) takes the item, so routing adds no
// place for an item to wait in.
class Outlet {
 public:
  using ItemStore = engine::Store<Item>;
  struct Destination {
    ItemStore* store = nullptr;
    double weight = 1.0;  // for RouteRule::probability
    int priority = 0;     // for RouteRule::priority, highest first
    int rank = 0;         // the sender's rank in the destination's merge rule
  };

  // One destination, where the sender has `rank` in the merge rule.
  explicit Outlet(ItemStore& store, int rank = 0);
  // Several, in the order of the line's transfers; `rng` draws for RouteRule::probability.
  Outlet(RouteRule rule, std::vector<Destination> destinations, engine::RandomStream rng);

  ItemStore::PutAwaiter put(Item item) {
    return stores_.size() == 1 ? stores_.front()->put(item, ranks_.front()) : routed_put(item);
  }
  // Puts `item`, stamped by `stamp` at the moment a destination accepts it
  // (Store::put_made); a rule chooses by what it carries already (its attributes).
  ItemStore::PutAwaiter put_made(const Item& item, std::function<void(Item&)> stamp);
  // Whether a put of `item` now would complete without waiting (for a belt that stops when its
  // destination is busy). A rule that picks one destination picks it here for the next put.
  bool accepts_now(const Item& item) {
    return stores_.size() == 1 ? stores_.front()->accepts_now() : routed_accepts_now(item);
  }
  // Routes by attribute `attribute` of each item: value v goes to destination_of_value[v].
  void route_by(std::size_t attribute, std::vector<std::size_t> destination_of_value) {
    attribute_ = attribute;
    destination_of_value_ = std::move(destination_of_value);
  }
  std::size_t size() const { return stores_.size(); }

 private:
  std::size_t choose(const Item& item);
  bool routed_accepts_now(const Item& item);
  ItemStore::PutAwaiter routed_put(Item item);
  // Whether a put waits on every destination at once (first_available, priority).
  bool waits_on_all() const;
  // The destination a rule that picks one chose for this put.
  std::size_t next(const Item& item);

  RouteRule rule_ = RouteRule::round_robin;
  // The destinations' stores in the order a put tries them.
  std::vector<ItemStore*> stores_;
  std::vector<int> ranks_;          // the sender's rank at each of stores_
  std::vector<double> cumulative_;  // normalised weights, for RouteRule::probability
  std::optional<engine::RandomStream> rng_;
  std::size_t turn_ = 0;
  std::optional<std::size_t> pending_;  // chosen by accepts_now() for the next put
  std::size_t attribute_ = 0;           // for RouteRule::attribute
  std::vector<std::size_t> destination_of_value_;
};

}  // namespace cropline::models
