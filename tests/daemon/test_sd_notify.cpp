// The sd_notify protocol as systemd sees it, without a systemd PID 1: the test
// opens a real datagram socket as NOTIFY_SOCKET and sets WATCHDOG_USEC.
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>

#include <cstdlib>

#include "process.hpp"

using rt::test::Child;
using Clock = std::chrono::steady_clock;

namespace {

class NotifySocket {
 public:
  NotifySocket() {
    char dir[] = "/tmp/rt-notify-XXXXXX";
    REQUIRE(mkdtemp(dir) != nullptr);
    dir_ = dir;
    path_ = dir_ + "/notify";
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fd_ >= 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    REQUIRE(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  }
  ~NotifySocket() {
    close(fd_);
    unlink(path_.c_str());
    rmdir(dir_.c_str());
  }
  const std::string& path() const { return path_; }

  // One datagram, or "" after the timeout.
  std::string receive(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return "";
    char buf[4096];
    const ssize_t n = recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  }

  // Every datagram within `window`, with its arrival time.
  std::vector<std::pair<Clock::time_point, std::string>> collect(std::chrono::milliseconds window) {
    std::vector<std::pair<Clock::time_point, std::string>> out;
    const auto end = Clock::now() + window;
    for (auto now = Clock::now(); now < end; now = Clock::now()) {
      const auto msg = receive(std::chrono::duration_cast<std::chrono::milliseconds>(end - now));
      if (!msg.empty()) out.emplace_back(Clock::now(), msg);
    }
    return out;
  }

 private:
  std::string dir_, path_;
  int fd_ = -1;
};

bool has(const std::string& msg, const std::string& field) {
  return ("\n" + msg + "\n").find("\n" + field) != std::string::npos;
}

}  // namespace

TEST_CASE("READY, watchdog pings at half the interval, none while a stage is stalled, STOPPING on SIGTERM",
          "[e2e][systemd]") {
  NotifySocket sock;
  auto env = rt::test::loopback_dds_env();
  env["NOTIFY_SOCKET"] = sock.path();
  env["WATCHDOG_USEC"] = "600000";  // pings expected every 300 ms
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set",
                "dds.domain_id=" + std::to_string(rt::test::unique_domain(3)), "--set", "pipeline.fault_switches=true"},
               env, false);

  // READY=1 once the source and the writers are up.
  std::string msg;
  const auto ready_by = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < ready_by && !has(msg, "READY=1")) msg = sock.receive(std::chrono::seconds(10));
  REQUIRE(has(msg, "READY=1"));

  // Pings at half the watchdog interval, and STATUS lines with the figures.
  auto window = sock.collect(std::chrono::milliseconds(2000));
  std::vector<Clock::time_point> pings;
  bool status_seen = false;
  for (const auto& [t, m] : window) {
    if (has(m, "WATCHDOG=1")) pings.push_back(t);
    if (has(m, "STATUS=") && m.find("fps") != std::string::npos) status_seen = true;
  }
  CHECK(status_seen);
  REQUIRE(pings.size() >= 5);
  REQUIRE(pings.size() <= 8);
  for (std::size_t i = 1; i < pings.size(); ++i) {
    const auto gap = std::chrono::duration_cast<std::chrono::milliseconds>(pings[i] - pings[i - 1]).count();
    CHECK(gap >= 200);
    CHECK(gap <= 450);
  }

  // Stall the tracking stage on purpose: the pings stop.
  daemon.signal(SIGUSR1);
  sock.collect(std::chrono::milliseconds(400));  // a ping already due may still come
  int stalled_pings = 0;
  for (const auto& [t, m] : sock.collect(std::chrono::milliseconds(1500)))
    if (has(m, "WATCHDOG=1")) ++stalled_pings;
  CHECK(stalled_pings == 0);

  // Resume: the pings come back.
  daemon.signal(SIGUSR1);
  int resumed_pings = 0;
  for (const auto& [t, m] : sock.collect(std::chrono::milliseconds(1200)))
    if (has(m, "WATCHDOG=1")) ++resumed_pings;
  CHECK(resumed_pings >= 2);

  // SIGTERM: STOPPING=1, then a clean exit 0.
  daemon.signal(SIGTERM);
  bool stopping = false;
  for (const auto& [t, m] : sock.collect(std::chrono::milliseconds(1000)))
    if (has(m, "STOPPING=1")) stopping = true;
  CHECK(stopping);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

TEST_CASE("SIGHUP with an invalid file keeps the running configuration", "[e2e][systemd]") {
  char path[] = "/tmp/rt-config-XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  const std::string good = "node: {id: reload-node}\ndds: {domain_id: " + std::to_string(rt::test::unique_domain(4)) +
                           "}\npreprocess: {voxel_leaf: 0.1}\n";
  REQUIRE(write(fd, good.data(), good.size()) == static_cast<ssize_t>(good.size()));
  close(fd);

  NotifySocket sock;
  auto env = rt::test::loopback_dds_env();
  env["NOTIFY_SOCKET"] = sock.path();
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--config", path}, env, false);
  std::string msg;
  const auto ready_by = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < ready_by && !has(msg, "READY=1")) msg = sock.receive(std::chrono::seconds(10));
  REQUIRE(has(msg, "READY=1"));

  // An invalid file: the reload is refused, the daemon keeps running.
  std::FILE* f = std::fopen(path, "w");
  std::fputs("preprocess: {voxel_leaf: -1}\n", f);
  std::fclose(f);
  daemon.signal(SIGHUP);
  bool reloading = false, ready_again = false;
  for (const auto& [t, m] : sock.collect(std::chrono::milliseconds(1000))) {
    reloading = reloading || has(m, "RELOADING=1");
    ready_again = ready_again || has(m, "READY=1");
  }
  CHECK(reloading);
  CHECK(ready_again);
  CHECK(daemon.wait_exit(std::chrono::milliseconds(200)) == -1);  // still running

  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
  unlink(path);
}
