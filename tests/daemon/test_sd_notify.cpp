// The sd_notify protocol as systemd sees it, without a systemd PID 1: the test
// opens a real datagram socket as NOTIFY_SOCKET and sets WATCHDOG_USEC.
#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <sys/un.h>

#include <algorithm>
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

  // Datagrams until `done(datagrams so far)` holds or `deadline` passes: a
  // poll with a deadline, so a loaded machine makes the wait longer, not red.
  template <class Done>
  std::vector<std::pair<Clock::time_point, std::string>> collect_until(Done done, std::chrono::milliseconds deadline) {
    std::vector<std::pair<Clock::time_point, std::string>> out;
    const auto end = Clock::now() + deadline;
    for (auto now = Clock::now(); now < end && !done(out); now = Clock::now()) {
      const auto msg = receive(std::chrono::duration_cast<std::chrono::milliseconds>(end - now));
      if (!msg.empty()) out.emplace_back(Clock::now(), msg);
    }
    return out;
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

bool has(const std::string& msg, const std::string& field) { return ("\n" + msg + "\n").find("\n" + field) != std::string::npos; }

}  // namespace

TEST_CASE("READY, watchdog pings at half the interval, none while a stage is stalled, STOPPING on SIGTERM", "[e2e][systemd]") {
  NotifySocket sock;
  auto env = rt::test::loopback_dds_env();
  env["NOTIFY_SOCKET"] = sock.path();
  env["WATCHDOG_USEC"] = "600000";  // pings expected every 300 ms
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--set",
                "dds.domain_id=" + std::to_string(rt::test::unique_domain(3)), "--set", "pipeline.fault_switches=true"},
               env, false, true);  // its log (stderr) acknowledges the fault switches

  // READY=1 once the source and the writers are up.
  std::string msg;
  const auto ready_by = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < ready_by && !has(msg, "READY=1")) msg = sock.receive(std::chrono::seconds(10));
  REQUIRE(has(msg, "READY=1"));

  // Pings at half the watchdog interval, and STATUS lines with the figures:
  // read until 6 pings and a STATUS line have come (or 20 s pass). The gaps
  // are never much shorter than the half interval (the daemon schedules the
  // next ping a period after the last); their median is near it (a loaded
  // machine delays single pings, not most of them).
  const auto pings_in = [](const auto& msgs) {
    std::vector<Clock::time_point> t;
    for (const auto& [at, m] : msgs)
      if (has(m, "WATCHDOG=1")) t.push_back(at);
    return t;
  };
  const auto status_in = [](const auto& msgs) {
    for (const auto& [at, m] : msgs)
      if (has(m, "STATUS=") && m.find("fps") != std::string::npos) return true;
    return false;
  };
  const auto window = sock.collect_until([&](const auto& msgs) { return pings_in(msgs).size() >= 6 && status_in(msgs); },
                                         std::chrono::seconds(20));
  CHECK(status_in(window));
  const auto pings = pings_in(window);
  REQUIRE(pings.size() >= 6);
  std::vector<long long> gaps;
  for (std::size_t i = 1; i < pings.size(); ++i)
    gaps.push_back(std::chrono::duration_cast<std::chrono::milliseconds>(pings[i] - pings[i - 1]).count());
  for (const auto gap : gaps) CHECK(gap >= 200);
  std::sort(gaps.begin(), gaps.end());
  INFO("median gap " << gaps[gaps.size() / 2] << " ms");
  CHECK(gaps[gaps.size() / 2] <= 450);

  // Stall the tracking stage on purpose: once the daemon has logged the
  // stall, at most one ping already due comes, then none (a running watchdog
  // would send six in the 2 s).
  daemon.signal(SIGUSR1);
  REQUIRE(daemon.wait_for_line("fault switch: tracking stage stalled", std::chrono::seconds(20)));
  CHECK(pings_in(sock.collect(std::chrono::milliseconds(2000))).size() <= 1);

  // Resume: the pings come back.
  daemon.signal(SIGUSR1);
  REQUIRE(daemon.wait_for_line("fault switch: tracking stage resumed", std::chrono::seconds(20)));
  CHECK(pings_in(sock.collect_until([&](const auto& msgs) { return pings_in(msgs).size() >= 2; }, std::chrono::seconds(20))).size() >=
        2);

  // SIGTERM: STOPPING=1, then a clean exit 0.
  daemon.signal(SIGTERM);
  const auto stopping_in = [](const auto& msgs) {
    for (const auto& [at, m] : msgs)
      if (has(m, "STOPPING=1")) return true;
    return false;
  };
  CHECK(stopping_in(sock.collect_until(stopping_in, std::chrono::seconds(20))));
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
}

// That the configuration in force is unchanged (its hash) is asserted by
// tests/faults ("SIGHUP with an invalid file keeps the old configuration in force").
TEST_CASE("SIGHUP with an invalid file: RELOADING=1, the refusal logged, READY=1 again, still running", "[e2e][systemd]") {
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
  Child daemon({rt::test::binary("src/daemon/roadside-tracker"), "--config", path}, env, false, true);
  std::string msg;
  const auto ready_by = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < ready_by && !has(msg, "READY=1")) msg = sock.receive(std::chrono::seconds(10));
  REQUIRE(has(msg, "READY=1"));

  // An invalid file: the reload is refused, the daemon keeps running.
  std::FILE* f = std::fopen(path, "w");
  std::fputs("preprocess: {voxel_leaf: -1}\n", f);
  std::fclose(f);
  daemon.signal(SIGHUP);
  // RELOADING=1, then READY=1: read until both have come (or 20 s pass).
  bool reloading = false, ready_again = false;
  const auto scan = [&](const auto& msgs) {
    reloading = ready_again = false;
    for (const auto& [at, m] : msgs) {
      reloading = reloading || has(m, "RELOADING=1");
      ready_again = ready_again || (reloading && has(m, "READY=1"));
    }
    return ready_again;
  };
  scan(sock.collect_until(scan, std::chrono::seconds(20)));
  CHECK(reloading);
  CHECK(ready_again);
  CHECK(daemon.wait_for_line("reload refused, keeping the running configuration", std::chrono::seconds(20)));
  // The message's next line names the key.
  CHECK(daemon.wait_for_line("preprocess.voxel_leaf", std::chrono::seconds(5)));
  CHECK(daemon.wait_exit(std::chrono::milliseconds(200)) == -1);  // still running

  daemon.signal(SIGTERM);
  CHECK(daemon.wait_exit(std::chrono::seconds(10)) == 0);
  unlink(path);
}
