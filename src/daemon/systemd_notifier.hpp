// The sd_notify(3) protocol: READY, STATUS, WATCHDOG, STOPPING. All calls are
// no-ops when NOTIFY_SOCKET is not set (run by hand).
#pragma once

#include <cstdint>
#include <string>

namespace rt {

class SystemdNotifier {
 public:
  SystemdNotifier();
  bool watchdog_enabled() const noexcept { return watchdog_usec_ != 0; }
  std::uint64_t watchdog_usec() const noexcept { return watchdog_usec_; }
  void ready(const std::string& status) const;
  void status(const std::string& status) const;
  void watchdog() const;
  void stopping() const;
  void reloading() const;

 private:
  std::uint64_t watchdog_usec_ = 0;
};

}  // namespace rt
