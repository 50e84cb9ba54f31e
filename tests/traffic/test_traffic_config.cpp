// The traffic section of the configuration: defaults, a full example, and
// errors that name file, line, key and what was expected.
#include <catch2/catch.hpp>

#include <string>

#include "config/config_loader.hpp"

namespace {

std::string error_of(const std::string& yaml) {
  try {
    rt::parse_config(yaml, "site.yaml");
  } catch (const rt::ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood = R"(traffic:
  frame: map
  intervals_s: [60, 900]
  lines:
    - {name: north_in, from: [-5, 20], to: [5, 20], heading_deg: -90}
  zones:
    - name: north
      kind: lane
      vertices: [[-5, 10], [5, 10], [5, 30], [-5, 30]]
      directed: true
      heading_deg: -90
    - {name: east, kind: lane, vertices: [[10, -5], [30, -5], [30, 5], [10, 5]]}
    - {name: zebra, kind: crosswalk, vertices: [[-5, 6], [5, 6], [5, 9], [-5, 9]]}
  approaches:
    - {name: north_east, origin: north, destination: east}
  pet_threshold_s: 1.2
)";

}  // namespace

TEST_CASE("traffic: off by default, a full section parses", "[traffic][config]") {
  const rt::DaemonConfig d = rt::parse_config("", "empty.yaml");
  CHECK_FALSE(d.traffic.enabled());
  CHECK(d.traffic.intervals_s == std::vector<double>{60.0, 900.0});
  CHECK(d.traffic.pet_threshold_s == 1.5);
  CHECK(d.traffic.ttc_threshold_s == 1.5);

  const rt::DaemonConfig c = rt::parse_config(kGood, "site.yaml");
  CHECK(c.traffic.enabled());
  CHECK(c.traffic.frame == rt::TrafficFrame::kMap);
  REQUIRE(c.traffic.lines.size() == 1);
  CHECK(c.traffic.lines[0].heading_deg == -90.0);
  REQUIRE(c.traffic.zones.size() == 3);
  CHECK(c.traffic.zones[0].directed);
  CHECK(c.traffic.zones[2].kind == rt::TrafficZone::Kind::kCrosswalk);
  REQUIRE(c.traffic.approaches.size() == 1);
  CHECK(c.traffic.approaches[0].destination == "east");
  CHECK(c.traffic.pet_threshold_s == 1.2);
  // The dump reads back to the same configuration.
  CHECK(rt::config_hash(rt::parse_config(rt::dump_config(c), "dump.yaml")) == rt::config_hash(c));
}

TEST_CASE("traffic: a bad polygon is an error with file, line and key", "[traffic][config]") {
  std::string bad = kGood;
  bad.replace(bad.find("[[10, -5], [30, -5], [30, 5], [10, 5]]"), 38, "[[10, -5], [30, 5], [30, -5], [10, 9]]");
  const std::string e = error_of(bad);
  INFO(e);
  CHECK(e.find("site.yaml:12: traffic.zones[1].vertices: expected a simple polygon") != std::string::npos);
  CHECK(e.find("cross") != std::string::npos);

  const std::string two = error_of("traffic:\n  zones:\n    - {name: a, vertices: [[0, 0], [1, 1]]}\n");
  CHECK(two.find("site.yaml:3: traffic.zones[0].vertices: expected a simple polygon of at least 3 [x, y] vertices") !=
        std::string::npos);
  const std::string flat = error_of("traffic:\n  zones:\n    - {name: a, vertices: [[0, 0], [1, 1], [2, 2]]}\n");
  CHECK(flat.find("no area") != std::string::npos);
}

TEST_CASE("traffic: references, names and directions are checked across fields", "[traffic][config]") {
  std::string bad = kGood;
  bad.replace(bad.find("destination: east"), 17, "destination: west");
  INFO(error_of(bad));
  CHECK(error_of(bad).find("site.yaml:15: traffic.approaches[0].destination: expected the name of a zone, got 'west'") !=
        std::string::npos);

  std::string dup = kGood;
  dup.replace(dup.find("name: zebra"), 11, "name: north");
  CHECK(error_of(dup).find("traffic.zones[2].name: expected a unique name, 'north' is taken") != std::string::npos);

  std::string along = kGood;
  along.replace(along.find("heading_deg: -90}"), 17, "heading_deg: 0}");  // the line runs along x
  CHECK(error_of(along).find("site.yaml:5: traffic.lines[0].heading_deg: expected a direction across the line") !=
        std::string::npos);

  CHECK(error_of("traffic:\n  intervals_s: []\n").find("traffic.intervals_s: expected 1 to 4 intervals") != std::string::npos);
  CHECK(error_of("traffic:\n  pet_threshold_s: 0\n").find("traffic.pet_threshold_s: expected a number in [0.1, 10] (s)") !=
        std::string::npos);
  CHECK(error_of(kGood).empty());  // the control: the good section has none of these
}
