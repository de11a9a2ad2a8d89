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
template <class T>
class Store {
 public:
  static constexpr std::size_t unbounded = std::numeric_limits<std::size_t>::max();

  Store(Simulation& sim, std::string name, std::size_t capacity = unbounded)
      : sim_(sim), name_(std::move(name)), capacity_(capacity) {}
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  class PutAwaiter;
  class GetAwaiter;
  PutAwaiter put(T item) { return PutAwaiter(*this, std::move(item)); }
  // Puts an item made by `make` at the moment the store accepts it, so that what the item
  // records (its entry time, its serial number) is the time it really went in.
  PutAwaiter put_made(std::function<T()> make) { return PutAwaiter(*this, std::move(make)); }
  GetAwaiter get() { return GetAwaiter(*this); }

  const std::string& name() const { return name_; }
  Simulation& sim() const { return sim_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  bool full() const { return items_.size() >= capacity_; }
  // Whether a put now would complete without waiting.
  bool accepts_now() const { return !getters_.empty() || items_.size() < capacity_; }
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
  };

  class PutAwaiter : detail::WaitBase {
   public:
    PutAwaiter(Store& s, T item) : first_(&s), item_(std::move(item)) {}
    PutAwaiter(Store& s, std::function<T()> make) : first_(&s), make_(std::move(make)) {}
    // Into the first of `stores` (at least one) that accepts now, tried in their order; when
    // none does, into the first that accepts later. `stores` must outlive the wait.
    PutAwaiter(std::span<Store* const> stores, T item)
        : first_(stores.front()), others_(stores.subspan(1)), item_(std::move(item)) {}
    PutAwaiter(std::span<Store* const> stores, std::function<T()> make)
        : first_(stores.front()), others_(stores.subspan(1)), make_(std::move(make)) {}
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
          others_[i]->putters_.push_back(other_legs_[i]);
        }
      });
    }
    void await_resume() const { finish(); }
    // The store that took the item, once the put is done.
    Store* chosen() const { return chosen_; }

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
      return make_ ? make_() : std::move(*item_);
    }

    Store* first_;
    std::span<Store* const> others_;
    std::optional<T> item_;
    std::function<T()> make_;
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
        PutLeg* p = s.capacity_ == 0 ? s.putters_.pop_front() : nullptr;
        if (p == nullptr) return false;
        PutAwaiter& put = *p->owner;
        item_.emplace(put.take(s));
        put.grant();
        return true;
      }
      item_.emplace(std::move(s.items_.front()));
      s.items_.pop_front();
      if (PutLeg* p = s.putters_.pop_front()) {
        PutAwaiter& put = *p->owner;
        s.items_.push_back(put.take(s));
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
  // Takes the put's item now if a getter waits or there is room.
  bool accept(PutAwaiter& p) {
    if (GetAwaiter* g = getters_.pop_front()) {
      g->item_.emplace(p.take(*this));
      g->grant();
      return true;
    }
    if (items_.size() < capacity_) {
      items_.push_back(p.take(*this));
      changed();
      return true;
    }
    return false;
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
  detail::Ring<T> items_;
  detail::IntrusiveList<PutLeg> putters_;
  detail::IntrusiveList<GetAwaiter> getters_;
};

}  // namespace cropline::engine
