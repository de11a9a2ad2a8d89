#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace cropline::scenarios {

// The one way cropline runs independent replications: `cropline run`, `optimize` and `batch`
// all hand their tasks to it. Tasks run on `jobs` threads (0: all cores); each result is
// handed to `deliver` on the calling thread, so that whoever collects them needs no locking.
// Every task depends only on its index, so what is delivered is the same whatever the number
// of threads; only the order of delivery varies, and callers key results by index.
// A task that throws stops the handing out of further tasks; once the running ones have ended,
// the error of the lowest-numbered task that threw is rethrown. Tasks are handed out in order,
// so every task before it has run: the error is the one a single thread would meet first,
// whatever the threads' timing.
class ReplicationPool {
 public:
  explicit ReplicationPool(unsigned jobs = 0)
      : jobs_(jobs != 0 ? jobs : std::max(1u, std::thread::hardware_concurrency())) {}

  unsigned jobs() const { return jobs_; }

  template <class Result>
  void run(std::size_t tasks, const std::function<Result(std::size_t)>& work,
           const std::function<void(std::size_t, Result&&)>& deliver) const {
    if (tasks == 0) return;
    if (jobs_ == 1 || tasks == 1) {
      for (std::size_t i = 0; i < tasks; ++i) deliver(i, work(i));
      return;
    }
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::condition_variable ready;
    std::deque<std::pair<std::size_t, Result>> finished;
    std::exception_ptr failure;
    std::size_t failed_at = tasks;  // the lowest task that threw
    std::size_t outstanding = tasks;
    auto worker = [&] {
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= tasks) return;
        try {
          Result r = work(i);
          std::lock_guard lock(mutex);
          finished.emplace_back(i, std::move(r));
        } catch (...) {
          std::lock_guard lock(mutex);
          if (i < failed_at) {
            failure = std::current_exception();
            failed_at = i;
          }
          next.store(tasks);
        }
        ready.notify_one();
      }
    };
    std::vector<std::jthread> pool;
    const auto n = static_cast<unsigned>(std::min<std::size_t>(jobs_, tasks));
    for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
    try {
      while (outstanding > 0) {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return !finished.empty() || failure; });
        if (failure && finished.empty()) break;
        auto [i, r] = std::move(finished.front());
        finished.pop_front();
        lock.unlock();
        deliver(i, std::move(r));
        --outstanding;
      }
    } catch (...) {
      next.store(tasks);  // a failing sink stops the pool too
      pool.clear();
      throw;
    }
    pool.clear();  // joins
    if (failure) std::rethrow_exception(failure);
  }

 private:
  unsigned jobs_;
};

}  // namespace cropline::scenarios
