// A wake-up signal between pipeline threads, on a Linux futex: the waiting
// side sleeps in the kernel with a timeout (so it still beats its heartbeat),
// the signalling side never blocks and takes no lock.
#pragma once

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>

namespace rt {

class Wakeup {
 public:
  // Value to pass to wait(); read it before checking the condition.
  std::uint32_t epoch() const noexcept { return word_.load(std::memory_order_acquire); }

  void notify() noexcept {
    word_.fetch_add(1, std::memory_order_release);
    syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word_), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }

  // Sleeps until notify() after `epoch` was read, or the timeout.
  void wait(std::uint32_t epoch, std::chrono::milliseconds timeout) noexcept {
    const auto ms = timeout.count();
    timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * 1000000)};
    syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word_), FUTEX_WAIT_PRIVATE, epoch, &ts, nullptr, 0);
  }

 private:
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  std::atomic<std::uint32_t> word_{0};
};

}  // namespace rt
