// Faults on the live UDP path: the daemon listens on a loopback port, this
// test plays the sensor (simulated Ouster packets sent over a real socket),
// and roadside-echo in another process reports what a traffic centre sees.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "process.hpp"
#include "sim/simulated_stream.hpp"

using nlohmann::json;
using rt::test::Child;
using Clock = std::chrono::steady_clock;

namespace {

// The simulated sensor: whole frames of Ouster packets, sent on demand.
class FakeSensor {
 public:
  explicit FakeSensor(int port) : stream_(rt::make_simulated_stream("", /*realtime=*/false, /*loop=*/true)) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(static_cast<std::uint16_t>(port));
    addr_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const json md = json::parse(stream_.metadata_json);
    pixels_ = md["lidar_data_format"]["pixels_per_column"].get<int>();
    columns_per_packet_ = md["lidar_data_format"]["columns_per_packet"].get<int>();
  }
  ~FakeSensor() { close(fd_); }
  const std::string& metadata() const { return stream_.metadata_json; }

  // The next frame's packets (a frame ends where the frame id changes).
  std::vector<std::vector<std::uint8_t>> next_frame() {
    std::vector<std::vector<std::uint8_t>> frame;
    if (!pending_.empty()) frame.push_back(std::move(pending_));
    pending_.clear();
    for (;;) {
      rt::Packet p;
      if (stream_.packets->next(p, std::chrono::milliseconds(1000)) != rt::PacketStatus::kPacket) continue;
      std::vector<std::uint8_t> bytes(p.data, p.data + p.size);
      if (!frame.empty() && frame_id(bytes) != frame_id(frame.front())) {
        pending_ = std::move(bytes);
        return frame;
      }
      frame.push_back(std::move(bytes));
    }
  }

  // Shifts every column time stamp of a packet (RNG19 layout: 32 B header,
  // columns of 12 B header + pixels x 12 B, the u64 stamp first).
  void shift_time(std::vector<std::uint8_t>& pk, std::int64_t delta_ns) const {
    const std::size_t col = 12 + static_cast<std::size_t>(pixels_) * 12;
    for (int c = 0; c < columns_per_packet_; ++c) {
      std::uint8_t* ts = pk.data() + 32 + static_cast<std::size_t>(c) * col;
      std::uint64_t t = 0;
      std::memcpy(&t, ts, 8);
      t = static_cast<std::uint64_t>(static_cast<std::int64_t>(t) + delta_ns);
      std::memcpy(ts, &t, 8);
    }
  }

  void send(const std::vector<std::uint8_t>& bytes) {
    sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&addr_), sizeof addr_);
  }
  void send_frame(const std::vector<std::vector<std::uint8_t>>& frame) {
    for (const auto& p : frame) send(p);
  }

 private:
  static int frame_id(const std::vector<std::uint8_t>& p) { return p[2] | (p[3] << 8); }
  rt::SimulatedStream stream_;
  int fd_ = -1;
  sockaddr_in addr_{};
  int pixels_ = 0, columns_per_packet_ = 0;
  std::vector<std::uint8_t> pending_;
};

// Collects roadside-echo's JSON lines on a thread, so the pipe never fills.
class Observer {
 public:
  Observer(const std::string& domain, const std::map<std::string, std::string>& env)
      : echo_({rt::test::binary("tools/echo/roadside-echo"), "--json", "--diagnostics", "--domain", domain}, env) {
    reader_ = std::thread([this] {
      std::string line;
      while (!stop_) {
        if (!echo_.read_line(line, std::chrono::milliseconds(200))) continue;  // quiet for a while
        const json j = json::parse(line);
        std::lock_guard<std::mutex> lock(mu_);
        (j.contains("diagnostics") ? diags_ : lists_).push_back(j.contains("diagnostics") ? j["diagnostics"] : j);
      }
    });
  }
  ~Observer() {
    stop_ = true;
    echo_.signal(SIGTERM);
    reader_.join();
  }
  std::vector<json> lists() {
    std::lock_guard<std::mutex> lock(mu_);
    return lists_;
  }
  std::vector<json> diagnostics() {
    std::lock_guard<std::mutex> lock(mu_);
    return diags_;
  }
  json last_diagnostics() {
    std::lock_guard<std::mutex> lock(mu_);
    return diags_.empty() ? json{} : diags_.back();
  }
  // The daemon publishes diagnostics from its start, data or not: once one
  // has arrived its socket is bound and this reader is matched.
  bool wait_ready() {
    return rt::test::eventually([&] { return !last_diagnostics().is_null(); }, 30000);
  }

 private:
  Child echo_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  std::mutex mu_;
  std::vector<json> lists_, diags_;
};

struct Node {
  std::string domain;
  int port = 0;
  std::string metadata_path;
  std::unique_ptr<Child> daemon;
};

std::unique_ptr<Node> start_node(int salt, const std::string& metadata_json, const std::vector<std::string>& extra = {}) {
  auto n = std::make_unique<Node>();
  const int d = rt::test::unique_domain(salt);
  n->domain = std::to_string(d);
  n->port = 21000 + d * 10 + salt % 10;
  char path[] = "/tmp/rt-udp-metadata-XXXXXX";
  const int fd = mkstemp(path);
  close(fd);
  std::ofstream(path) << metadata_json;
  n->metadata_path = path;
  std::vector<std::string> argv = {rt::test::binary("src/daemon/roadside-tracker"),
                                   "--set",
                                   "source.type=udp",
                                   "--set",
                                   "source.bind_address=127.0.0.1",
                                   "--set",
                                   "source.port=" + std::to_string(n->port),
                                   "--set",
                                   "source.metadata=" + n->metadata_path,
                                   "--set",
                                   "dds.domain_id=" + n->domain,
                                   "--set",
                                   "dds.diagnostics_period_s=0.25",
                                   "--set",
                                   "pipeline.no_data_timeout_s=1.0"};
  for (const auto& e : extra) argv.insert(argv.end(), {"--set", e});
  n->daemon = std::make_unique<Child>(argv, rt::test::loopback_dds_env(), false);
  return n;  // ready once an Observer has its first diagnostics (Observer::wait_ready)
}

void stop_node(Node& n) {
  n.daemon->signal(SIGTERM);
  CHECK(n.daemon->wait_exit(std::chrono::seconds(10)) == 0);
  unlink(n.metadata_path.c_str());
}

// Sends `frames` frames at `period` (10 Hz = the sensor's rate).
void play(FakeSensor& s, int frames, std::chrono::milliseconds period = std::chrono::milliseconds(100)) {
  auto next = Clock::now();
  for (int i = 0; i < frames; ++i) {
    s.send_frame(s.next_frame());
    next += period;
    std::this_thread::sleep_until(next);
  }
}

std::set<long long> track_ids(const std::vector<json>& lists, std::size_t from, std::size_t to) {
  std::set<long long> ids;
  for (std::size_t i = from; i < to && i < lists.size(); ++i)
    for (const auto& o : lists[i]["objects"]) ids.insert(o["id"].get<long long>());
  return ids;
}

long long rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long long v = 0;
  while (in >> key)
    if (key == "VmRSS:") {
      in >> v;
      return v;
    }
  return 0;
}

}  // namespace

TEST_CASE("the sensor goes silent for 10 s and comes back", "[faults][udp]") {
  // Asserted: state ok while packets arrive, "no_data" during the silence, ok
  // again after it; the daemon keeps running; after the 10 s gap (beyond
  // tracking.max_dt) the old tracks are gone and the tracks seen are new ones.
  // (The sensor's clock runs on during the silence, so the stamps jump.)
  FakeSensor sensor(0);
  auto node = start_node(21, sensor.metadata());
  FakeSensor live(node->port);
  Observer obs(node->domain, rt::test::loopback_dds_env());
  REQUIRE(obs.wait_ready());
  play(live, 30);
  CHECK(rt::test::eventually([&] { return obs.lists().size() > 10; }));
  const auto before = obs.lists();
  REQUIRE(before.size() > 10);
  CHECK(obs.last_diagnostics()["sensor_state"] == "ok");

  // Silence: the sensor's clock runs on, nothing is sent.
  const auto silence_end = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < silence_end) {
    live.next_frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  CHECK(obs.last_diagnostics()["sensor_state"] == "no_data");

  play(live, 30);
  CHECK(rt::test::eventually([&] { return obs.lists().size() > before.size() + 10; }));
  const auto after = obs.lists();
  REQUIRE(after.size() > before.size() + 10);
  CHECK(rt::test::eventually([&] { return obs.last_diagnostics()["sensor_state"] == "ok"; }));
  // The gap in sensor time (more than tracking.max_dt) splits the recording;
  // found by the stamps, not by when the lists arrived.
  std::size_t gap = 0;
  for (std::size_t i = 1; i < after.size() && gap == 0; ++i)
    if (after[i]["stamp"].get<double>() - after[i - 1]["stamp"].get<double>() > 2.0) gap = i;
  REQUIRE(gap > 0);
  const auto old_ids = track_ids(after, 0, gap);
  const auto new_ids = track_ids(after, gap, after.size());
  CHECK_FALSE(new_ids.empty());
  for (const auto id : new_ids) CHECK(old_ids.count(id) == 0);
  stop_node(*node);
}

TEST_CASE("a packet storm at 10 times the sensor's rate", "[faults][udp]") {
  // Asserted: every frame assembled is processed or shed and counted (none
  // vanishes), the daemon keeps publishing, and its memory stays flat.
  FakeSensor sensor(0);
  auto node = start_node(22, sensor.metadata());
  FakeSensor live(node->port);
  Observer obs(node->domain, rt::test::loopback_dds_env());
  REQUIRE(obs.wait_ready());
  play(live, 20);
  const long long rss_before = rss_kb(node->daemon->pid());
  play(live, 300, std::chrono::milliseconds(10));  // 100 frames/s for 3 s
  play(live, 10);
  // Read once the rings have drained: the counts of a later diagnostics
  // sample account for every frame but those in flight. A frame that
  // vanished stays missing, so this never holds and the checks below fail.
  const auto settled = [&] {
    const json x = obs.last_diagnostics();
    const auto in_flight =
        x["frames_assembled"].get<long long>() - x["frames_processed"].get<long long>() - x["frames_shed"].get<long long>();
    return x["frames_assembled"].get<long long>() >= 250 && in_flight >= 0 && in_flight <= 6;
  };
  CHECK(rt::test::eventually(settled, 20000));
  const long long rss_after = rss_kb(node->daemon->pid());
  const json d = obs.last_diagnostics();
  REQUIRE_FALSE(d.is_null());
  const auto assembled = d["frames_assembled"].get<long long>();
  const auto accounted = d["frames_processed"].get<long long>() + d["frames_shed"].get<long long>();
  INFO("assembled " << assembled << ", processed " << d["frames_processed"] << ", shed " << d["frames_shed"]
                    << ", packets dropped " << d["packets_dropped"] << ", e2e p99 " << d["end_to_end"]["p99_ms"]);
  CHECK(assembled >= 250);
  CHECK(assembled - accounted >= 0);
  CHECK(assembled - accounted <= 6);  // at most the frames in flight in the rings
  CHECK(rss_after - rss_before < 8 * 1024);
  stop_node(*node);
}

TEST_CASE("garbage, truncated and foreign packets are refused and counted", "[faults][udp]") {
  // Asserted: every bad datagram is refused with a reason and counted, the
  // diagnostics say "degraded" meanwhile, and the good frames around them are
  // still tracked.
  FakeSensor sensor(0);
  auto node = start_node(23, sensor.metadata());
  FakeSensor live(node->port);
  Observer obs(node->domain, rt::test::loopback_dds_env());
  REQUIRE(obs.wait_ready());
  play(live, 10);
  std::mt19937 rng(7);
  int sent_bad = 0;
  for (int i = 0; i < 20; ++i) {
    auto frame = live.next_frame();
    live.send_frame(frame);
    std::vector<std::uint8_t> garbage(1 + rng() % 3000);
    for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
    live.send(garbage);  // random bytes
    std::vector<std::uint8_t> truncated(frame.front().begin(), frame.front().begin() + 100);
    live.send(truncated);  // a cut-off Ouster packet
    std::vector<std::uint8_t> velodyne(1206, 0);
    velodyne[0] = 0xFF;
    velodyne[1] = 0xEE;  // a Velodyne data packet on the Ouster port
    live.send(velodyne);
    sent_bad += 3;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  play(live, 5);
  // Until the diagnostics show every bad datagram counted (or 20 s pass): a
  // refusal that is not counted never gets there.
  CHECK(rt::test::eventually(
      [&] {
        const json x = obs.last_diagnostics();
        return x["packets_refused"].get<int>() >= sent_bad && x["frames_processed"].get<int>() >= 30;
      },
      20000));
  const json d = obs.last_diagnostics();
  REQUIRE_FALSE(d.is_null());
  INFO(d["refusals"].dump());
  CHECK(d["packets_refused"].get<int>() == sent_bad);
  CHECK(d["sensor_state"] != "no_data");
  bool degraded_seen = false;  // refusals make the sensor state "degraded" while they come
  for (const auto& diag : obs.diagnostics()) degraded_seen = degraded_seen || diag["sensor_state"] == "degraded";
  CHECK(degraded_seen);
  CHECK(d["frames_processed"].get<int>() >= 30);
  stop_node(*node);
}

TEST_CASE("sensor time jumps backwards and forwards", "[faults][udp]") {
  // Asserted: the daemon keeps publishing through a step back of 20 s and the
  // step forward again; each step resets the tracks (ids after it are new),
  // and the lists carry the sensor's stamps as sent.
  FakeSensor sensor(0);
  auto node = start_node(24, sensor.metadata());
  FakeSensor live(node->port);
  Observer obs(node->domain, rt::test::loopback_dds_env());
  REQUIRE(obs.wait_ready());
  play(live, 30);
  for (int i = 0; i < 20; ++i) {  // the sensor restarts with its clock 20 s back
    auto frame = live.next_frame();
    for (auto& p : frame) live.shift_time(p, -20'000'000'000LL);
    live.send_frame(frame);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  play(live, 20);  // and jumps forward again
  // The two steps, found by the stamps the lists carry.
  const auto steps = [](const std::vector<json>& l) {
    std::size_t back = 0, forward = 0;
    for (std::size_t i = 1; i < l.size(); ++i) {
      const double d = l[i]["stamp"].get<double>() - l[i - 1]["stamp"].get<double>();
      if (back == 0 && d < -19.0) back = i;
      if (back != 0 && forward == 0 && d > 19.0) forward = i;
    }
    return std::pair{back, forward};
  };
  // Until the lists after the forward step have arrived (or 20 s pass).
  CHECK(rt::test::eventually(
      [&] {
        const auto l = obs.lists();
        const auto [b, f] = steps(l);
        return f != 0 && l.size() > f + 5;
      },
      20000));
  const auto lists = obs.lists();
  const auto [back, forward] = steps(lists);
  REQUIRE(back > 5);
  REQUIRE(forward > back + 5);
  REQUIRE(lists.size() > forward + 5);
  const auto ids_a = track_ids(lists, 0, back), ids_b = track_ids(lists, back, forward),
             ids_c = track_ids(lists, forward, lists.size());
  // Each window holds tracks, or the checks below check nothing.
  REQUIRE_FALSE(ids_a.empty());
  REQUIRE_FALSE(ids_b.empty());
  REQUIRE_FALSE(ids_c.empty());
  for (const auto id : ids_b) CHECK(ids_a.count(id) == 0);
  for (const auto id : ids_c) CHECK(ids_b.count(id) == 0);
  stop_node(*node);
}
