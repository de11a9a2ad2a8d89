#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "engine/Process.hpp"
#include "engine/Simulation.hpp"
#include "engine/TimeWeighted.hpp"
#include "engine/Trace.hpp"
#include "engine/detail/IntrusiveList.hpp"
#include "engine/detail/Ring.hpp"

namespace cropline::engine {

// A bounded first-in, first-out buffer of items. `co_await store.put(x)` waits while the store
// is full, which is how a machine is blocked after service; `T x = co_await store.get()` waits
// while it is empty, which is how a machine starves. Waiting putters and getters are served
// in the order they arrived; an item put while a getter waits goes straight to that getter.
// Capacity 0 is a rendezvous: a put completes only when a getter takes the item, which is a
// machine handing its part straight to the next one, with no buffer between them.
//
// A store fed by several senders (a merge) may choose among the putters waiting at once by a
// rule other than their arrival: each put carries its sender's rank (set_merge).
template <class T>
class Store {
 public:
  static constexpr std::size_t unbounded = std::numeric_limits<std::size_t>::max();
  // Which waiting putter goes in when room frees: the first to arrive; the highest rank (ties:
  // the first to arrive); or the ranks 0..inputs-1 in turn, from the one after the last served.
  enum class Merge { first_come, priority, alternating };

  Store(Simulation& sim, std::string name, std::size_t capacity = unbounded)
      : sim_(sim), name_(std::move(name)), capacity_(capacity) {}
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  class PutAwaiter;
  class GetAwaiter;
  // `rank` is the sender's place in the store's merge rule (set_merge), 0 for none.
  PutAwaiter put(T item, int rank = 0) { return PutAwaiter(*this, std::move(item), rank); }
  // Puts `item`, stamped by `stamp` at the moment the store accepts it, so that what the item
  // records (its entry time, its serial number) is the time it really went in. The stamp
  // writes into the item where it then lies, in the store or with its getter: an item stamped
  // and then copied at once was read whole just after its fields were written, a load the
  // processor cannot serve from those stores while they are in flight.
  PutAwaiter put_made(T item, std::function<void(T&)> stamp, int rank = 0) {
    return PutAwaiter(*this, std::move(item), std::move(stamp), rank);
  }
  // Chooses among waiting putters by `rule`; `inputs` is the number of ranks alternated.
  void set_merge(Merge rule, int inputs) {
    merge_ = rule;
    inputs_ = inputs > 0 ? inputs : 1;
  }
  GetAwaiter get() { return GetAwaiter(*this); }

  const std::string& name() const { return name_; }
  Simulation& sim() const { return sim_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  bool full() const { return items_.size() >= capacity_; }
  // Whether a put now would complete without waiting.
  bool accepts_now() const { return !getters_.empty() || items_.size() < capacity_; }
  // Whether an item or a waiting putter is there for a get: a machine waiting at a store
  // without either is starved (no time passes at a get that finds one).
  bool supplied() const { return !items_.empty() || !putters_.empty(); }
  std::size_t waiting_putters() const { return putters_.size(); }
  std::size_t waiting_getters() const { return getters_.size(); }

  // Follows the store's content over time, and whether it is full (1) or not (0), for a
  // component that reports them; nullptr (the default) follows nothing, at the cost of one
  // test per change.
  void observe(TimeWeighted* content, TimeWeighted* full, TimeWeighted* empty = nullptr) {
    content_ = content;
    full_ = full;
    empty_ = empty;
    changed();
  }

  // A put's place in a store's queue of waiting putters. A put into one store has one; a put
  // into whichever of several stores accepts first has one in each, and the store that takes
  // the item unlinks the others.
  struct PutLeg : detail::IntrusiveListNode {
    PutAwaiter* owner = nullptr;
    Store* store = nullptr;
    int rank = 0;
  };

  class PutAwaiter : detail::WaitBase {
   public:
    PutAwaiter(Store& s, T item, int rank = 0) : first_(&s), item_(std::move(item)) {
      first_leg_.rank = rank;
    }
    PutAwaiter(Store& s, T item, std::function<void(T&)> stamp, int rank = 0)
        : first_(&s), item_(std::move(item)), stamp_(std::move(stamp)) {
      first_leg_.rank = rank;
    }
    // Into the first of `stores` (at least one) that accepts now, tried in their order; when
    // none does, into the first that accepts later. `stores` (and `ranks`, the sender's rank
    // in each, empty for all 0) must outlive the wait.
    PutAwaiter(std::span<Store* const> stores, T item, std::span<const int> ranks = {})
        : first_(stores.front()),
          others_(stores.subspan(1)),
          ranks_(ranks.empty() ? nullptr : ranks.data()),
          item_(std::move(item)) {
      if (ranks_ != nullptr) first_leg_.rank = ranks_[0];
    }
    PutAwaiter(std::span<Store* const> stores, T item, std::function<void(T&)> stamp,
               std::span<const int> ranks = {})
        : first_(stores.front()),
          others_(stores.subspan(1)),
          ranks_(ranks.empty() ? nullptr : ranks.data()),
          item_(std::move(item)),
          stamp_(std::move(stamp)) {
      if (ranks_ != nullptr) first_leg_.rank = ranks_[0];
    }
    PutAwaiter(const PutAwaiter&) = delete;
    PutAwaiter& operator=(const PutAwaiter&) = delete;
    ~PutAwaiter() {
      if (waiting_ && !tearing_down()) leave();
    }

    bool await_ready() {
      if (first_->accept(*this)) return true;
      for (Store* s : others_) {
        if (s->accept(*this)) return true;
      }
      return false;
    }
    bool await_suspend(detail::ProcessPromise::Handle h) {
      return suspend(h, this, [&] {
        waiting_ = true;
        first_leg_.owner = this;
        first_leg_.store = first_;
        first_->putters_.push_back(first_leg_);
        if (others_.empty()) return;
        // Only a put into several stores that must wait allocates: one leg per extra store.
        other_legs_ = std::make_unique<PutLeg[]>(others_.size());
        for (std::size_t i = 0; i < others_.size(); ++i) {
          other_legs_[i].owner = this;
          other_legs_[i].store = others_[i];
          if (ranks_ != nullptr) other_legs_[i].rank = ranks_[i + 1];
          others_[i]->putters_.push_back(other_legs_[i]);
        }
      });
    }
    void await_resume() const { finish(); }
    // The store that took the item, once the put is done.
    Store* chosen() const { return chosen_; }
    // The sender's rank in `store`'s merge rule.
    int rank_in(const Store& store) const {
      if (&store == first_) return first_leg_.rank;
      for (std::size_t i = 0; i < others_.size() && ranks_ != nullptr; ++i) {
        if (others_[i] == &store) return ranks_[i + 1];
      }
      return 0;
    }

   private:
    friend class Store;
    friend class detail::WaitBase;
    void leave() {
      waiting_ = false;
      auto unlink = [](PutLeg& leg) {
        if (leg.linked()) leg.store->putters_.remove(leg);
      };
      unlink(first_leg_);
      for (std::size_t i = 0; other_legs_ && i < others_.size(); ++i) unlink(other_legs_[i]);
    }
    // The item, as `into` takes it; a put waiting in other stores' queues leaves them.
    T take(Store& into) {
      chosen_ = &into;
      // A put into one store has already left its only queue (the store popped it).
      if (waiting_ && !others_.empty()) leave();
      waiting_ = false;
      return std::move(*item_);
    }
    // Stamps the item taken, where it now lies (put_made).
    void stamp(T& placed) const {
      if (stamp_) stamp_(placed);
    }

    Store* first_;
    std::span<Store* const> others_;
    const int* ranks_ = nullptr;  // the sender's rank in each store, or nullptr for all 0
    std::optional<T> item_;
    std::function<void(T&)> stamp_;
    PutLeg first_leg_;
    std::unique_ptr<PutLeg[]> other_legs_;
    Store* chosen_ = nullptr;
    bool waiting_ = false;
  };

  class GetAwaiter : public detail::IntrusiveListNode, detail::WaitBase {
   public:
    explicit GetAwaiter(Store& s) : store_(s) {}
    ~GetAwaiter() {
      if (linked() && !tearing_down()) store_.getters_.remove(*this);
    }

    bool await_ready() {
      Store& s = store_;
      if (s.items_.empty()) {
        PutLeg* p = s.capacity_ == 0 ? s.next_putter() : nullptr;
        if (p == nullptr) return false;
        PutAwaiter& put = *p->owner;
        put.stamp(item_.emplace(put.take(s)));
        put.grant();
        return true;
      }
      item_.emplace(std::move(s.items_.front()));
      s.items_.pop_front();
      if (PutLeg* p = s.next_putter()) {
        PutAwaiter& put = *p->owner;
        put.stamp(s.items_.push_back(put.take(s)));
        put.grant();
      }
      s.changed();
      return true;
    }
    bool await_suspend(detail::ProcessPromise::Handle h) {
      return suspend(h, this, [&] { store_.getters_.push_back(*this); });
    }
    T await_resume() {
      finish();
      return std::move(*item_);
    }

   private:
    friend class Store;
    friend class detail::WaitBase;
    void leave() { store_.getters_.remove(*this); }

    Store& store_;
    std::optional<T> item_;
  };

 private:
  // The waiting putter that goes in next, out of the queue; nullptr for none.
  PutLeg* next_putter() {
    if (merge_ == Merge::first_come) [[likely]]
      return putters_.pop_front();
    return chosen_putter();
  }
  // Out of line: most stores take their putters as they came.
  [[gnu::noinline]] PutLeg* chosen_putter() {
    PutLeg* best = putters_.front();
    if (best == nullptr) return nullptr;
    auto distance = [this](int rank) { return ((rank - turn_) % inputs_ + inputs_) % inputs_; };
    for (PutLeg* p = putters_.next(*best); p != nullptr; p = putters_.next(*p)) {
      const bool better = merge_ == Merge::priority ? p->rank > best->rank
                                                    : distance(p->rank) < distance(best->rank);
      if (better) best = p;
    }
    putters_.remove(*best);
    if (merge_ == Merge::alternating) turn_ = (best->rank + 1) % inputs_;
    return best;
  }
  // Takes the put's item now if a getter waits or there is room.
  bool accept(PutAwaiter& p) {
    if (GetAwaiter* g = getters_.pop_front()) {
      took(p);
      p.stamp(g->item_.emplace(p.take(*this)));
      g->grant();
      return true;
    }
    if (items_.size() < capacity_) {
      took(p);
      p.stamp(items_.push_back(p.take(*this)));
      changed();
      return true;
    }
    return false;
  }
  // An item taken at once also takes its turn, so that alternating senders keep alternating.
  void took(const PutAwaiter& p) {
    if (merge_ == Merge::alternating) [[unlikely]]
      turn_ = (p.rank_in(*this) + 1) % inputs_;
  }
  void changed() {
    if (content_ == nullptr) return;
    content_->set(sim_.now(), static_cast<double>(items_.size()));
    // An observed store is a buffer of the line: its level is part of a replay.
    if (Trace* t = sim_.trace()) [[unlikely]] {
      t->record(sim_.now(), sim_.now(), name_, "level", items_.size());
    }
    full_->set(sim_.now(), full() ? 1.0 : 0.0);
    if (empty_ != nullptr) empty_->set(sim_.now(), items_.empty() ? 1.0 : 0.0);
  }

  Simulation& sim_;
  std::string name_;
  std::size_t capacity_;
  TimeWeighted* content_ = nullptr;
  TimeWeighted* full_ = nullptr;
  TimeWeighted* empty_ = nullptr;
  Merge merge_ = Merge::first_come;
  int inputs_ = 1;
  int turn_ = 0;  // for Merge::alternating: the rank whose turn it is
  detail::Ring<T> items_;
  detail::IntrusiveList<PutLeg> putters_;
  detail::IntrusiveList<GetAwaiter> getters_;
};

}  // namespace cropline::engine
