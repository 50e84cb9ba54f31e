// The view (vertical field of view, beam spacing, horizontal window) from the
// sensor's own metadata, for every family, with the real files of
// ../shared/data; the preprocess keys as overrides; --print-config's notes.
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/config_loader.hpp"
#include "ingest/sensor_view.hpp"
#include "test_support.hpp"

using namespace rt;

namespace {

// Lowest, highest and median adjacent spacing of a set of elevations, worked
// out here from the file itself.
struct Span {
  double lo, hi, spacing;
};
Span span_of(std::vector<double> el) {
  std::sort(el.begin(), el.end());
  std::vector<double> gaps;
  for (std::size_t i = 1; i < el.size(); ++i)
    if (el[i] > el[i - 1] + 1e-6) gaps.push_back(el[i] - el[i - 1]);
  std::sort(gaps.begin(), gaps.end());
  return {el.front(), el.back(), gaps[gaps.size() / 2]};
}

SourceConfig pcap_source(SensorFamily family, const std::filesystem::path& metadata) {
  SourceConfig c;
  c.type = SourceType::kPcap;
  c.family = family;
  c.metadata = metadata.string();
  return c;
}

}  // namespace

TEST_CASE("view: Ouster metadata gives the beams' span, spacing and column window", "[ingest][view][data]") {
  const auto dir = rt::test::shared_data() / "ouster-sdk";
  RT_REQUIRE_DATA(dir);
  for (const char* name : {"OS-1-128_v2.3.0_1024x10.json", "OS-0-32-U1_v2.2.0_1024x10.json", "OS-2-128-U1_v2.3.0_1024x10.json",
                           "OS-1-64_sensor_config_reduced.json"}) {
    INFO(name);
    std::ifstream in(dir / name);
    const auto j = nlohmann::json::parse(in);
    const auto angles =
        j.contains("beam_altitude_angles") ? j["beam_altitude_angles"] : j["beam_intrinsics"]["beam_altitude_angles"];
    const Span s = span_of(angles.get<std::vector<double>>());
    const SensorView v = sensor_view(pcap_source(SensorFamily::kOuster, dir / name));
    REQUIRE(v.known());
    CHECK(v.from.find(name) != std::string::npos);
    CHECK(v.beams == static_cast<int>(angles.size()));
    CHECK(v.min_elevation_deg == Approx(s.lo));
    CHECK(v.max_elevation_deg == Approx(s.hi));
    CHECK(v.beam_spacing_deg == Approx(s.spacing));
    CHECK(v.horizontal_deg == Approx(360.0));  // every column sent
  }
  // The OS1-128: -21.8 to +21.0 degrees, 0.34 degrees apart.
  const SensorView os1 = sensor_view(pcap_source(SensorFamily::kOuster, dir / "OS-1-128_v2.3.0_1024x10.json"));
  CHECK(os1.min_elevation_deg == Approx(-21.8).margin(0.05));
  CHECK(os1.max_elevation_deg == Approx(21.0).margin(0.1));
  CHECK(os1.beam_spacing_deg == Approx(0.34).margin(0.02));

  // A column window of half the columns: the sensor sends 180 degrees.
  std::ifstream in(dir / "OS-1-128_v2.3.0_1024x10.json");
  auto j = nlohmann::json::parse(in);
  j["data_format"]["column_window"] = {256, 767};
  const auto tmp = std::filesystem::temp_directory_path() / ("rt_view_" + std::to_string(::getpid()) + ".json");
  std::ofstream(tmp) << j.dump();
  const SensorView half = sensor_view(pcap_source(SensorFamily::kOuster, tmp));
  // Its rays reach the beams' azimuth spread beyond the window's 180 degrees.
  const Span az =
      span_of(j.contains("beam_azimuth_angles") ? j["beam_azimuth_angles"].get<std::vector<double>>()
                                                : j["beam_intrinsics"]["beam_azimuth_angles"].get<std::vector<double>>());
  REQUIRE(az.hi - az.lo > 1.0);
  CHECK(half.horizontal_deg == Approx(180.0 + az.hi - az.lo));
  CHECK(half.horizontal_from.find("[256, 767]") != std::string::npos);
  CHECK(half.horizontal_from.find("azimuth spread") != std::string::npos);
  PreprocessConfig p;
  const ResolvedView r = apply_sensor_view(half, {}, p);
  CHECK(p.fov_deg == Approx(120.0));  // the default is narrower than the window: kept
  p.fov_deg = 200.0;
  const ResolvedView wide = apply_sensor_view(half, {"preprocess.fov_deg"}, p);
  CHECK(p.fov_deg == Approx(200.0));
  REQUIRE(wide.warnings.size() == 1);
  CHECK_THAT(wide.warnings[0], Catch::Contains("preprocess.fov_deg") && Catch::Contains("wider than the 18"));
  std::filesystem::remove(tmp);
}

TEST_CASE("view: Velodyne calibrations give the lasers' vertical corrections", "[ingest][view][data]") {
  const auto dir = rt::test::shared_data() / "velodyne-calibration-ros-drivers";
  RT_REQUIRE_DATA(dir);
  for (const char* name : {"VLP16db.yaml", "VeloView-VLP-32C.yaml", "VLS128.yaml", "32db.yaml"}) {
    INFO(name);
    std::vector<double> el;
    for (const auto& l : YAML::LoadFile((dir / name).string())["lasers"])
      el.push_back(l["vert_correction"].as<double>() * 180.0 / M_PI);
    const Span s = span_of(el);
    SourceConfig c = pcap_source(SensorFamily::kVelodyne, dir / name);
    const SensorView v = sensor_view(c);
    REQUIRE(v.known());
    CHECK(v.min_elevation_deg == Approx(s.lo));
    CHECK(v.max_elevation_deg == Approx(s.hi));
    CHECK(v.beam_spacing_deg == Approx(s.spacing));
    CHECK(v.horizontal_deg == Approx(360.0));
    c.fov_min_deg = 300;
    c.fov_max_deg = 60;  // wraps through 0
    CHECK(sensor_view(c).horizontal_deg == Approx(120.0));
  }
}

TEST_CASE("view: Hesai angle files give the channels' elevations", "[ingest][view][data]") {
  const auto root = rt::test::shared_data();
  const auto a = root / "velocity-report-hesai40p/Pandar40P_Angle Correction File.csv";
  const auto b = root / "nebula/hesai_pandarqt128/PandarQT128.csv";
  RT_REQUIRE_DATA(a);
  RT_REQUIRE_DATA(b);
  for (const auto& file : {a, b}) {
    INFO(file.string());
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> el;
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::string id, e;
      if (std::getline(ls, id, ',') && std::getline(ls, e, ',') && !e.empty()) el.push_back(std::stod(e));
    }
    const Span s = span_of(el);
    const SensorView v = sensor_view(pcap_source(SensorFamily::kHesai, file));
    REQUIRE(v.known());
    CHECK(v.beams == static_cast<int>(el.size()));
    CHECK(v.min_elevation_deg == Approx(s.lo));
    CHECK(v.max_elevation_deg == Approx(s.hi));
    CHECK(v.beam_spacing_deg == Approx(s.spacing));
  }
}

TEST_CASE("view: the keys stay overrides, a value off by more than a beam is warned of, --print-config names the origin",
          "[ingest][view][data]") {
  const auto json = rt::test::shared_data() / "ouster-sdk/OS-1-128_v2.3.0_1024x10.json";
  RT_REQUIRE_DATA(json);
  const std::string yaml = "source: {type: pcap, pcap: x.pcap, family: ouster, metadata: '" + json.string() + "'}\n";
  {
    DaemonConfig c = parse_config(yaml, "site.yaml");
    const SensorView v = sensor_view(c.source);
    const ResolvedView r = apply_sensor_view(v, c.given, c.preprocess);
    CHECK(c.preprocess.min_elevation_deg == Approx(v.min_elevation_deg));
    CHECK(c.preprocess.max_elevation_deg == Approx(v.max_elevation_deg));
    CHECK(c.preprocess.beam_spacing_deg == Approx(v.beam_spacing_deg));
    CHECK(r.warnings.empty());
    const std::string dump = dump_config(c, r.notes());
    CHECK_THAT(dump, Catch::Contains("min_elevation_deg: " + std::to_string(v.min_elevation_deg).substr(0, 5)));
    CHECK_THAT(dump, Catch::Contains("# from metadata (Ouster metadata OS-1-128_v2.3.0_1024x10.json beam_altitude_angles)"));
    CHECK_THAT(dump, Catch::Contains("fov_deg: 120  # from default"));
    // The dump parses back to the values in use.
    const DaemonConfig back = parse_config(dump, "dump.yaml");
    CHECK(back.preprocess.min_elevation_deg == Approx(v.min_elevation_deg));
  }
  {
    // Within a beam of the metadata: kept, no warning; beyond: kept, warned.
    DaemonConfig c = parse_config(yaml, "site.yaml", {"preprocess.min_elevation_deg=-21.9", "preprocess.max_elevation_deg=45"});
    const ResolvedView r = apply_sensor_view(sensor_view(c.source), c.given, c.preprocess);
    CHECK(c.preprocess.min_elevation_deg == Approx(-21.9));
    CHECK(c.preprocess.max_elevation_deg == Approx(45.0));
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Catch::Contains("preprocess.max_elevation_deg 45") && Catch::Contains("more than one beam"));
    CHECK_THAT(r.summary(), Catch::Contains("preprocess.min_elevation_deg -21.9 from config"));
    CHECK_THAT(r.summary(), Catch::Contains("preprocess.beam_spacing_deg 0.35 from metadata") ||
                                Catch::Contains("preprocess.beam_spacing_deg 0.34 from metadata"));
  }
  {
    // The beam spacing: 0.71 (the old default) spreads 128 beams over 90 degrees, not 43.
    DaemonConfig c = parse_config(yaml, "site.yaml", {"preprocess.beam_spacing_deg=0.71"});
    const ResolvedView r = apply_sensor_view(sensor_view(c.source), c.given, c.preprocess);
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Catch::Contains("beam_spacing_deg"));
  }
  {
    // A PCD folder has no metadata: the defaults, said so.
    DaemonConfig c = parse_config("source: {type: pcd, pcd_folder: /tmp}\n", "site.yaml");
    const ResolvedView r = apply_sensor_view(sensor_view(c.source), c.given, c.preprocess);
    CHECK(c.preprocess.min_elevation_deg == Approx(PreprocessConfig{}.min_elevation_deg));
    CHECK_THAT(r.summary(), Catch::Contains("preprocess.min_elevation_deg -45 from default"));
  }
}
