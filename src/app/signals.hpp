// Signals taken synchronously, in the program's main loop.
#pragma once

#include <chrono>
#include <csignal>
#include <initializer_list>

namespace rt::app {

// Blocks its signals in the calling thread and in every thread started after
// it (so construct it before any thread, DDS's included): none of them runs a
// handler, and wait() takes them one at a time.
class SignalSet {
 public:
  explicit SignalSet(std::initializer_list<int> signals);
  // The next pending signal of the set, waiting up to `timeout`; 0 when none came.
  [[nodiscard]] int wait(std::chrono::milliseconds timeout) const;

 private:
  sigset_t set_{};
};

// The stop signals: SIGINT and SIGTERM.
inline bool is_stop_signal(int sig) noexcept { return sig == SIGINT || sig == SIGTERM; }

}  // namespace rt::app
