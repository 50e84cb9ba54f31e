// Signals taken synchronously (src/app/signals.hpp), with real signals sent
// to this process.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "app/signals.hpp"

using namespace std::chrono_literals;

TEST_CASE("a blocked signal waits for wait() and is taken once", "[app]") {
  const rt::app::SignalSet signals({SIGUSR1, SIGUSR2});
  CHECK(signals.wait(0ms) == 0);
  REQUIRE(kill(getpid(), SIGUSR2) == 0);  // blocked: no handler runs, the process lives on
  CHECK(signals.wait(1000ms) == SIGUSR2);
  CHECK(signals.wait(0ms) == 0);
}

TEST_CASE("wait() returns a signal sent while it waits, and 0 after its timeout", "[app]") {
  const rt::app::SignalSet signals({SIGUSR1});
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(signals.wait(50ms) == 0);
  CHECK(std::chrono::steady_clock::now() - t0 >= 50ms);
  const pid_t self = getpid();
  std::thread sender([self] {
    std::this_thread::sleep_for(20ms);
    kill(self, SIGUSR1);
  });
  const int sig = signals.wait(5000ms);
  sender.join();
  CHECK(sig == SIGUSR1);
}

TEST_CASE("SIGINT and SIGTERM are the stop signals", "[app]") {
  CHECK(rt::app::is_stop_signal(SIGINT));
  CHECK(rt::app::is_stop_signal(SIGTERM));
  CHECK_FALSE(rt::app::is_stop_signal(SIGHUP));
  CHECK_FALSE(rt::app::is_stop_signal(0));
}
