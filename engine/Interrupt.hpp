#pragma once

#include <any>
#include <exception>
#include <utility>

namespace cropline::engine {

// Thrown into a process by Process::interrupt at the point where it waits. The cause is
// whatever the interrupter passed (a breakdown record, a shift end), so the process can decide
// whether to resume, restart or scrap the work it was doing.
class Interrupt : public std::exception {
 public:
  explicit Interrupt(std::any cause) : cause_(std::move(cause)) {}

  const std::any& cause() const { return cause_; }
  template <class T>
  const T* cause_as() const {
    return std::any_cast<T>(&cause_);
  }
  const char* what() const noexcept override { return "process interrupted"; }

 private:
  std::any cause_;
};

}  // namespace cropline::engine
