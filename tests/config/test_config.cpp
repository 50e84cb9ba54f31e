#include <catch2/catch.hpp>

#include <string>

#include "config/config_loader.hpp"

using rt::ConfigError;
using rt::parse_config;

namespace {

// The message parse_config throws for `yaml`, or "" if it parses.
std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(yaml, "site.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the embedded default parses and runs the simulator", "[config]") {
  const auto c = rt::load_config("");
  CHECK(c.source.type == rt::SourceType::kSimulated);
  CHECK(c.mounting.height == Approx(5.9));
  CHECK(c.preprocess.voxel_leaf == Approx(0.1));
  CHECK(c.pipeline.deadline_ms == Approx(100.0));
  CHECK_FALSE(c.dds.publish_points);
}

TEST_CASE("a good file sets values and leaves the rest at defaults", "[config]") {
  const auto c = parse_config(R"(
node: {id: pole-7}
source: {type: pcap, pcap: /tmp/x.pcap, loop: true, port: 2368}
preprocess:
  voxel_leaf: 0.2
  static_boxes:
    - {min: [1, 2, 0], max: [3, 4, 5]}
)",
                              "site.yaml");
  CHECK(c.node.id == "pole-7");
  CHECK(c.source.type == rt::SourceType::kPcap);
  CHECK(c.source.loop);
  CHECK(c.source.port == 2368);
  CHECK(c.preprocess.voxel_leaf == Approx(0.2));
  REQUIRE(c.preprocess.static_boxes.size() == 1);
  CHECK(c.preprocess.static_boxes[0].max[2] == Approx(5.0));
  CHECK(c.preprocess.max_range == Approx(rt::PreprocessConfig{}.max_range));
}

TEST_CASE("bad files are refused with file, line, key path and expectation", "[config]") {
  CHECK(error_of("preprocess:\n  voxel_leef: 0.1\n") ==
        "invalid configuration:\n  site.yaml:2: preprocess.voxel_leef: unknown key");
  CHECK(error_of("preprocess:\n  voxel_leaf: -1\n") ==
        "invalid configuration:\n  site.yaml:2: preprocess.voxel_leaf: expected a number in [0.01, 2] (m), got '-1'");
  CHECK(error_of("source:\n  port: seventy\n") ==
        "invalid configuration:\n  site.yaml:2: source.port: expected an integer in [0, 65535], got 'seventy'");
  CHECK(error_of("source:\n  type: carrier-pigeon\n") ==
        "invalid configuration:\n  site.yaml:2: source.type: expected one of simulated, udp, pcap, pcd, got carrier-pigeon");
  CHECK(error_of("dds:\n  publish_points: maybe\n") ==
        "invalid configuration:\n  site.yaml:2: dds.publish_points: expected a boolean (true or false), got 'maybe'");
  CHECK(error_of("preprocess:\n  static_boxes:\n    - {min: [1, 2], max: [3, 4, 5]}\n") ==
        "invalid configuration:\n  site.yaml:3: preprocess.static_boxes[0].min: expected a list of 3 numbers (m), got a list");
  CHECK(error_of("mounting: 5\n") == "invalid configuration:\n  site.yaml:1: mounting: expected a map of keys, got '5'");
  CHECK(error_of("node: {id: [1\n").find("site.yaml:") == 0);
}

TEST_CASE("every problem of a file is reported at once", "[config]") {
  const auto msg = error_of("bogus: 1\npipeline:\n  deadline_ms: 0\n");
  CHECK(msg.find("site.yaml:1: bogus: unknown key") != std::string::npos);
  CHECK(msg.find("site.yaml:3: pipeline.deadline_ms: expected a number in [1, 10000] (ms), got '0'") != std::string::npos);
}

TEST_CASE("a --set override changes a key and is validated like the file", "[config]") {
  const auto c = parse_config("node: {id: a}\n", "site.yaml", {"node.id=b", "preprocess.voxel_leaf=0.25"});
  CHECK(c.node.id == "b");
  CHECK(c.preprocess.voxel_leaf == Approx(0.25));
  CHECK(error_of("", {"preprocess.voxel_leaf=9"}) ==
        "invalid configuration:\n  --set: preprocess.voxel_leaf: expected a number in [0.01, 2] (m), got '9'");
  CHECK(error_of("", {"novalue"}) == "invalid configuration:\n  --set novalue: expected key.path=value");
}

TEST_CASE("an empty --set key= sets an empty string where the key is a string and is refused elsewhere", "[config]") {
  const auto c = parse_config("source: {scenario: tests/scenarios/dense_scene.yaml, pcap: x.pcap}\n", "site.yaml",
                              {"source.scenario=", "output.jsonl="});
  CHECK(c.source.scenario.empty());
  CHECK(c.output.jsonl.empty());
  CHECK(c.source.pcap == "x.pcap");
  CHECK(error_of("", {"preprocess.voxel_leaf="}) ==
        "invalid configuration:\n  --set: preprocess.voxel_leaf: expected a number in [0.01, 2] (m), got an empty value");
  CHECK(error_of("", {"source.loop="}) ==
        "invalid configuration:\n  --set: source.loop: expected a boolean (true or false), got an empty value");
  CHECK(error_of("", {"pipeline.ring_slots="}).find("expected an integer") != std::string::npos);
}

TEST_CASE("dump, flatten and hash describe the effective config", "[config]") {
  const auto a = rt::load_config("");
  const auto round_trip = parse_config(rt::dump_config(a), "dump.yaml");
  CHECK(rt::config_hash(round_trip) == rt::config_hash(a));
  auto b = a;
  b.preprocess.voxel_leaf = 0.3;
  CHECK(rt::config_hash(b) != rt::config_hash(a));
  CHECK(rt::config_hash(a).size() == 16);
}

TEST_CASE("restart-only changes are told apart from live ones", "[config]") {
  const auto a = rt::load_config("");
  auto b = a;
  b.preprocess.voxel_leaf = 0.3;  // live
  CHECK(rt::restart_only_changes(a, b).empty());
  b.dds.domain_id = 7;  // needs a restart
  const auto changed = rt::restart_only_changes(a, b);
  REQUIRE(changed.size() == 1);
  CHECK(changed[0] == "dds.domain_id");
}

TEST_CASE("the configuration reference lists every key", "[config]") {
  const auto md = rt::config_reference_markdown();
  for (const auto& f : rt::flatten_config(rt::DaemonConfig{})) {
    auto key = f.path;
    const auto bracket = key.find('[');
    if (bracket != std::string::npos) continue;
    INFO(key);
    CHECK(md.find("`" + key + "`") != std::string::npos);
  }
}

TEST_CASE("a reload takes the live keys and keeps the restart-only ones", "[config]") {
  const auto running = rt::load_config("");
  auto next = running;
  next.preprocess.voxel_leaf = 0.3;  // live
  next.dds.domain_id = 7;            // restart only
  next.node.id = "renamed";          // restart only
  const auto merged = rt::merge_live_changes(running, next);
  CHECK(merged.preprocess.voxel_leaf == Approx(0.3));
  CHECK(merged.dds.domain_id == running.dds.domain_id);
  CHECK(merged.node.id == running.node.id);
}
