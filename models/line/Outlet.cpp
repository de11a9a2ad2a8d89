#include "models/line/Outlet.hpp"

#include <algorithm>

namespace cropline::models {

Outlet::Outlet(ItemStore& store, int rank) : stores_{&store}, ranks_{rank} {}

Outlet::Outlet(RouteRule rule, std::vector<Destination> destinations, engine::RandomStream rng)
    : rule_(rule), rng_(std::move(rng)) {
  double total = 0;
  for (const Destination& d : destinations) total += d.weight;
  double sum = 0;
  for (const Destination& d : destinations) {
    sum += d.weight;
    cumulative_.push_back(sum / total);
  }
  if (rule_ == RouteRule::priority) {
    // Tried highest priority first; equal priorities keep the transfers' order.
    std::stable_sort(
        destinations.begin(), destinations.end(),
        [](const Destination& a, const Destination& b) { return a.priority > b.priority; });
  }
  for (const Destination& d : destinations) {
    stores_.push_back(d.store);
    ranks_.push_back(d.rank);
  }
}

std::size_t Outlet::choose(const Item& item) {
  switch (rule_) {
    case RouteRule::attribute:
      return destination_of_value_[item.attributes[attribute_]];
    case RouteRule::round_robin: {
      const std::size_t i = turn_;
      turn_ = (turn_ + 1) % stores_.size();
      return i;
    }
    case RouteRule::probability: {
      const double u = rng_->uniform01();
      const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
      return std::min<std::size_t>(std::size_t(it - cumulative_.begin()), stores_.size() - 1);
    }
    case RouteRule::shortest_queue: {
      // Items in the store and waiting to enter it, less the machines waiting for one.
      auto queue = [](const ItemStore* s) {
        return double(s->size()) + double(s->waiting_putters()) - double(s->waiting_getters());
      };
      std::size_t best = 0;
      for (std::size_t i = 1; i < stores_.size(); ++i) {
        if (queue(stores_[i]) < queue(stores_[best])) best = i;
      }
      return best;
    }
    case RouteRule::first_available:
    case RouteRule::priority:
      break;
  }
  return 0;
}

bool Outlet::waits_on_all() const {
  return rule_ == RouteRule::first_available || rule_ == RouteRule::priority;
}

std::size_t Outlet::next(const Item& item) {
  const std::size_t i = pending_ ? *pending_ : choose(item);
  pending_.reset();
  return i;
}

Outlet::ItemStore::PutAwaiter Outlet::routed_put(Item item) {
  if (waits_on_all()) {
    return ItemStore::PutAwaiter(std::span<ItemStore* const>(stores_), item,
                                 std::span<const int>(ranks_));
  }
  const std::size_t i = next(item);
  return stores_[i]->put(item, ranks_[i]);
}

Outlet::ItemStore::PutAwaiter Outlet::put_made(const Item& item, std::function<void(Item&)> stamp) {
  if (stores_.size() == 1) return stores_.front()->put_made(item, std::move(stamp), ranks_.front());
  if (waits_on_all()) {
    return ItemStore::PutAwaiter(std::span<ItemStore* const>(stores_), item, std::move(stamp),
                                 std::span<const int>(ranks_));
  }
  const std::size_t i = next(item);
  return stores_[i]->put_made(item, std::move(stamp), ranks_[i]);
}

bool Outlet::routed_accepts_now(const Item& item) {
  if (rule_ == RouteRule::first_available || rule_ == RouteRule::priority) {
    return std::any_of(stores_.begin(), stores_.end(),
                       [](const ItemStore* s) { return s->accepts_now(); });
  }
  // A rule that picks one destination picks it now, and the next put goes there.
  if (!pending_) pending_ = choose(item);
  return stores_[*pending_]->accepts_now();
}

}  // namespace cropline::models
