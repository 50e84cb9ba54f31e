#include "app/signals.hpp"

#include <pthread.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace rt::app {

SignalSet::SignalSet(std::initializer_list<int> signals) {
  sigemptyset(&set_);
  for (const int s : signals) sigaddset(&set_, s);
  if (const int rc = pthread_sigmask(SIG_BLOCK, &set_, nullptr); rc != 0)
    throw std::runtime_error(std::string("pthread_sigmask: ") + std::strerror(rc));
}

int SignalSet::wait(std::chrono::milliseconds timeout) const {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const timespec ts{static_cast<time_t>(s.count()),
                    static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s).count())};
  const int sig = sigtimedwait(&set_, nullptr, &ts);
  return sig > 0 ? sig : 0;  // EAGAIN (timeout) or EINTR (another signal's handler ran)
}

}  // namespace rt::app
