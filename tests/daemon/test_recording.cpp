// The JSON-lines recording's writer thread: every list written, in order,
// while the tracking thread goes on; a writer that falls behind (a reader
// that does not read) makes the tracking thread wait, counted, and nothing
// is lost. Labelled `pipeline`: TSan runs it.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "record/jsonl.hpp"
#include "record/jsonl_writer.hpp"

using namespace std::chrono_literals;

namespace {

rt::ObjectList make_list(std::uint64_t frame, std::size_t objects) {
  rt::ObjectList l;
  l.frame_seq = frame;
  l.sensor_stamp_ns = 1700000000000000000LL + static_cast<std::int64_t>(frame) * 100000000LL;
  for (std::size_t i = 0; i < objects; ++i) {
    rt::TrackedObject o;
    o.id = static_cast<std::uint32_t>(frame * 1000 + i);
    o.state = {static_cast<double>(i), -static_cast<double>(frame) * 0.5, 1.0, 0.25, 0.1, 0.0};
    o.dims = {4.5, 1.8, 1.5};
    o.existence = 0.9;
    o.object_class = rt::ObjectClass::kCar;
    l.objects.push_back(o);
  }
  return l;
}

std::filesystem::path temp_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("rt_recording_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("recording writer: a writer that falls behind makes the producer wait, counted, and loses nothing in order",
          "[recording]") {
  const auto dir = temp_dir();
  const std::string fifo = (dir / "objects.jsonl").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  constexpr std::uint64_t kLists = 300;
  std::string expected;
  for (std::uint64_t f = 0; f < kLists; ++f) rt::append_json_line(make_list(f, 20), "node-a", 1.5, expected);

  // The reader opens the FIFO at once but reads only when told: until then
  // the pipe fills and the writer thread blocks in its write.
  std::atomic<bool> go{false};
  std::string got;
  std::thread reader([&] {
    std::FILE* f = std::fopen(fifo.c_str(), "r");
    if (f == nullptr) return;
    while (!go.load()) std::this_thread::sleep_for(1ms);
    char buf[1 << 15];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) got.append(buf, n);
    std::fclose(f);
  });
  std::uint64_t waits = 0, lines = 0;
  {
    rt::JsonlWriterThread writer(fifo, "node-a", 4, 32);
    std::atomic<bool> submitted{false};
    bool all_ok = true;
    std::thread producer([&] {
      for (std::uint64_t f = 0; f < kLists; ++f) all_ok = writer.submit(make_list(f, 20), 1.5) && all_ok;
      submitted = true;
    });
    // 300 lines of ~8 kB do not fit a 64 kB pipe and 4 buffers: the producer waits.
    for (int i = 0; i < 2000 && writer.waits() == 0; ++i) std::this_thread::sleep_for(5ms);
    CHECK_FALSE(submitted.load());
    go = true;
    producer.join();
    CHECK(all_ok);
    writer.drain();
    waits = writer.waits();
    lines = writer.lines();
    CHECK(writer.ok());
    CHECK(writer.error().empty());
  }
  reader.join();
  CHECK(waits > 0);
  CHECK(lines == kLists);
  CHECK(got.size() == expected.size());
  CHECK(got == expected);  // every line, in order
  std::filesystem::remove_all(dir);
}

TEST_CASE("recording writer: lists handed over at once are all written, in order, by the time it is destroyed", "[recording]") {
  const auto dir = temp_dir();
  const std::string path = (dir / "burst.jsonl").string();
  std::string expected;
  {
    rt::JsonlWriterThread writer(path, "node-b", 16, 8);
    for (std::uint64_t f = 0; f < 1000; ++f) {
      const auto l = make_list(f, f % 9);  // some beyond the reserved 8 objects
      rt::append_json_line(l, "node-b", 0.25, expected);
      REQUIRE(writer.submit(l, 0.25));
    }
  }  // the destructor writes what is still queued
  std::ifstream in(path, std::ios::binary);
  const std::string got{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(got == expected);
  std::filesystem::remove_all(dir);
}

TEST_CASE("recording lines: numbers written as printf writes them in fixed notation", "[recording]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> big(-1e5, 1e5), small(-1e-3, 1e-3);
  for (int k = 0; k < 200; ++k) {
    rt::ObjectList l = make_list(static_cast<std::uint64_t>(k), 1);
    rt::TrackedObject& o = l.objects[0];
    o.state[0] = big(rng);
    o.state[1] = small(rng);  // rounds to 0.0000 or -0.0000
    o.z = k % 7 == 0 ? std::nan("") : big(rng) / 1000.0;
    o.lat = big(rng) / 1000.0;
    std::string line;
    rt::append_json_line(l, "n", big(rng), line);
    char want[128];
    std::snprintf(want, sizeof want, "\"x\":%.4f,\"y\":%.4f,", o.state[0], o.state[1]);
    CHECK_THAT(line, Catch::Contains(want));
    if (std::isfinite(o.z)) std::snprintf(want, sizeof want, "\"z\":%.4f,", o.z);
    else std::snprintf(want, sizeof want, "\"z\":null,");
    CHECK_THAT(line, Catch::Contains(want));
    std::snprintf(want, sizeof want, "\"lat\":%.9f,", o.lat);
    CHECK_THAT(line, Catch::Contains(want));
  }
}

TEST_CASE("recording writer: a failed write stops the recording with the reason, and the producer goes on", "[recording]") {
  rt::JsonlWriterThread writer("/dev/full", "node-c", 4, 8);
  bool refused = false;
  for (std::uint64_t f = 0; f < 200 && !refused; ++f) {
    refused = !writer.submit(make_list(f, 3), 0.5);
    if (!refused) std::this_thread::sleep_for(1ms);
  }
  CHECK(refused);
  CHECK_FALSE(writer.ok());
  CHECK_THAT(writer.error(), Catch::Contains("/dev/full") && Catch::Contains("recording stopped"));
}
