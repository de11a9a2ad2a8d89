#pragma once

#include <cstddef>

namespace cropline::engine::detail {

// A node that can sit in one IntrusiveList at a time. Wait queues link the awaiters that live
// in suspended coroutine frames, so that waiting needs no allocation and leaving a queue on an
// interrupt is O(1).
class IntrusiveListNode {
 public:
  IntrusiveListNode() = default;
  IntrusiveListNode(const IntrusiveListNode&) = delete;
  IntrusiveListNode& operator=(const IntrusiveListNode&) = delete;

  bool linked() const { return next_ != nullptr; }

  // Removes the node from whatever list holds it; the list's size is kept by the list, so only
  // IntrusiveList::remove should be used from outside.
  void unlink_node() {
    prev_->next_ = next_;
    next_->prev_ = prev_;
    prev_ = next_ = nullptr;
  }

 private:
  template <class T>
  friend class IntrusiveList;
  IntrusiveListNode* prev_ = nullptr;
  IntrusiveListNode* next_ = nullptr;
};

// Circular doubly-linked list with a sentinel; does not own its elements.
template <class T>
class IntrusiveList {
 public:
  IntrusiveList() { head_.prev_ = head_.next_ = &head_; }
  IntrusiveList(const IntrusiveList&) = delete;
  IntrusiveList& operator=(const IntrusiveList&) = delete;

  bool empty() const { return head_.next_ == &head_; }
  std::size_t size() const { return size_; }

  T* front() const { return empty() ? nullptr : static_cast<T*>(head_.next_); }
  T* back() const { return empty() ? nullptr : static_cast<T*>(head_.prev_); }
  // The element after `node`, or nullptr at the end.
  T* next(const T& node) const {
    const IntrusiveListNode* n = static_cast<const IntrusiveListNode&>(node).next_;
    return n == &head_ ? nullptr : static_cast<T*>(const_cast<IntrusiveListNode*>(n));
  }

  void push_back(T& item) { insert_before(&head_, item); }
  void push_front(T& item) { insert_before(head_.next_, item); }
  // Inserts `item` before `pos` (nullptr means at the end).
  void insert_before(T* pos, T& item) { insert_before(pos ? pos : &head_, item); }

  T* pop_front() {
    if (empty()) return nullptr;
    T* item = static_cast<T*>(head_.next_);
    remove(*item);
    return item;
  }

  void remove(T& item) {
    static_cast<IntrusiveListNode&>(item).unlink_node();
    --size_;
  }

 private:
  void insert_before(IntrusiveListNode* pos, IntrusiveListNode& node) {
    node.prev_ = pos->prev_;
    node.next_ = pos;
    pos->prev_->next_ = &node;
    pos->prev_ = &node;
    ++size_;
  }

  IntrusiveListNode head_;
  std::size_t size_ = 0;
};

}  // namespace cropline::engine::detail
