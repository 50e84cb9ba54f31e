// Scenario files: YAML through yaml-cpp, with errors that name the file and
// the key (STYLE habit 4). Unknown keys are refused so typos do not pass silently.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sim/scenario.hpp"
#include "sim/collisions.hpp"
#include "sim/sensor_model.hpp"

namespace rt::sim {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(source_ + ": key '" + key + "': " + what);
  }

  void only_keys(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(key, "expected a mapping");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (ok.count(k) == 0) {
        std::string list;
        for (const auto* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(join(key, k), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + n.Scalar() + "'");
    }
  }
  void get(const YAML::Node& parent, const std::string& pkey, const char* k, double& out, double lo, double hi) const {
    const auto n = parent[k];
    if (!n) return;
    const double v = number(n, join(pkey, k));
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << "value " << v << " out of range [" << lo << ", " << hi << "]";
      fail(join(pkey, k), s.str());
    }
    out = v;
  }
  void get(const YAML::Node& parent, const std::string& pkey, const char* k, bool& out) const {
    const auto n = parent[k];
    if (!n) return;
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(pkey, k), "expected true or false");
    }
  }
  void get(const YAML::Node& parent, const std::string& pkey, const char* k, std::string& out) const {
    const auto n = parent[k];
    if (!n) return;
    if (!n.IsScalar()) fail(join(pkey, k), "expected a string");
    out = n.Scalar();
  }
  void get_u64(const YAML::Node& parent, const std::string& pkey, const char* k, std::uint64_t& out) const {
    const auto n = parent[k];
    if (!n) return;
    try {
      out = n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(join(pkey, k), "expected a non-negative integer");
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

ObjectClass parse_class(const Reader& r, const YAML::Node& n, const std::string& key) {
  const auto s = n.IsScalar() ? n.Scalar() : std::string();
  for (int c = 0; c < kNumClasses; ++c) {
    if (s == class_name(static_cast<ObjectClass>(c))) return static_cast<ObjectClass>(c);
  }
  r.fail(key, "expected one of pedestrian, cyclist, motorcycle, car, truck, other; got '" + s + "'");
}

Waypoint parse_waypoint(const Reader& r, const YAML::Node& n, const std::string& key) {
  Waypoint w;
  if (n.IsSequence()) {
    if (n.size() != 2) r.fail(key, "expected [x, y]");
    w.x = r.number(n[0], key + "[0]");
    w.y = r.number(n[1], key + "[1]");
    return w;
  }
  r.only_keys(n, key, {"x", "y", "speed", "stop_s"});
  if (!n["x"] || !n["y"]) r.fail(key, "a waypoint needs x and y");
  r.get(n, key, "x", w.x, -1e4, 1e4);
  r.get(n, key, "y", w.y, -1e4, 1e4);
  r.get(n, key, "speed", w.speed, 0.0, 60.0);
  r.get(n, key, "stop_s", w.stop_s, 0.0, 3600.0);
  return w;
}

ActorSpec parse_actor(const Reader& r, const YAML::Node& n, const std::string& key, int index) {
  r.only_keys(n, key,
              {"id", "class", "size", "start_s", "speed", "yaw_deg", "accel", "decel", "lateral_accel", "turn_radius",
               "reflectivity", "waypoints"});
  ActorSpec a;
  a.id = index + 1;
  if (n["id"]) {
    const double id = r.number(n["id"], key + ".id");
    if (id < 0 || id > 1e9) r.fail(key + ".id", "expected a non-negative integer");
    a.id = static_cast<int>(id);
  }
  if (!n["class"]) r.fail(key + ".class", "missing (every actor needs a class)");
  a.cls = parse_class(r, n["class"], key + ".class");
  const auto sz = default_size(a.cls);
  a.l = sz[0];
  a.w = sz[1];
  a.h = sz[2];
  if (const auto s = n["size"]) {
    if (!s.IsSequence() || s.size() != 3) r.fail(key + ".size", "expected [l, w, h] in m");
    a.l = r.number(s[0], key + ".size[0]");
    a.w = r.number(s[1], key + ".size[1]");
    a.h = r.number(s[2], key + ".size[2]");
    if (a.l <= 0 || a.w <= 0 || a.h <= 0 || a.l > 30 || a.w > 5 || a.h > 6)
      r.fail(key + ".size", "sizes must be in (0, 30] x (0, 5] x (0, 6] m");
  }
  r.get(n, key, "start_s", a.start_s, 0.0, 1e6);
  r.get(n, key, "speed", a.speed, 0.0, 60.0);
  r.get(n, key, "yaw_deg", a.yaw_deg, -360.0, 360.0);
  r.get(n, key, "accel", a.accel, 0.1, 10.0);
  r.get(n, key, "decel", a.decel, 0.1, 10.0);
  r.get(n, key, "lateral_accel", a.lateral_accel, 0.1, 10.0);
  r.get(n, key, "turn_radius", a.turn_radius, 0.0, 100.0);
  r.get(n, key, "reflectivity", a.reflectivity, 1.0, 255.0);
  const auto wps = n["waypoints"];
  if (!wps || !wps.IsSequence() || wps.size() == 0) r.fail(key + ".waypoints", "expected a list of at least one waypoint");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    a.waypoints.push_back(parse_waypoint(r, wps[i], key + ".waypoints[" + std::to_string(i) + "]"));
  }
  return a;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source) {
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": YAML syntax error: " + e.what());
  }
  Scenario sc;
  sc.source = source;
  r.only_keys(root, "",
              {"name", "seed", "duration_s", "start_epoch_s", "sensor", "mounting", "structure", "ground", "effects", "static",
               "actors", "site"});
  r.get(root, "", "name", sc.name);
  if (root["structure"]) {
    r.get(root, "", "structure", sc.structure);
    if (sc.structure != "pole" && sc.structure != "gantry" && sc.structure != "building")
      r.fail("structure", "expected one of: pole, gantry, building; got '" + sc.structure + "'");
  }
  r.get_u64(root, "", "seed", sc.seed);
  r.get(root, "", "duration_s", sc.duration_s, 0.1, 86400.0);
  if (root["start_epoch_s"]) {
    double e = 0;
    r.get(root, "", "start_epoch_s", e, 0.0, 4e9);
    sc.start_epoch_ns = static_cast<std::int64_t>(e * 1e9);
  }
  if (const auto s = root["sensor"]) {
    r.only_keys(
        s, "sensor",
        {"preset", "window_deg", "columns", "max_range_m", "min_range_m", "frame_rate_hz", "profile", "serial", "init_id"});
    r.get(s, "sensor", "preset", sc.sensor.preset);
    if (!is_sensor_preset(sc.sensor.preset)) r.fail("sensor.preset", "expected one of " + sensor_preset_names());
    const bool spinning = is_spinning_preset(sc.sensor.preset);
    if (spinning) {
      // A Velodyne or Hesai: a full turn at 10 Hz, its own columns, no Ouster profile.
      sc.sensor.window_deg = 360.0;
      for (const char* k : {"columns", "profile", "serial", "init_id"})
        if (s[k])
          r.fail(std::string("sensor.") + k, "an Ouster key, not for preset " + sc.sensor.preset + " (its columns are fixed)");
    }
    r.get(s, "sensor", "window_deg", sc.sensor.window_deg, 120.0, 360.0);
    if (spinning && sc.sensor.window_deg != 360.0)
      r.fail("sensor.window_deg", "expected 360 for preset " + sc.sensor.preset + " (a spinning sensor sends a full turn)");
    if (sc.sensor.window_deg != 120.0 && sc.sensor.window_deg != 360.0) r.fail("sensor.window_deg", "expected 120 or 360");
    double columns = 0;
    r.get(s, "sensor", "columns", columns, 512.0, 2048.0);
    if (columns != 0 && columns != 512 && columns != 1024 && columns != 2048)
      r.fail("sensor.columns", "expected 512, 1024 or 2048");
    sc.sensor.columns = static_cast<int>(columns);
    r.get(s, "sensor", "max_range_m", sc.sensor.max_range_m, 1.0, 300.0);
    r.get(s, "sensor", "min_range_m", sc.sensor.min_range_m, 0.0, 10.0);
    r.get(s, "sensor", "frame_rate_hz", sc.sensor.frame_rate_hz, 5.0, 20.0);
    if (spinning && sc.sensor.frame_rate_hz != 10.0)
      r.fail("sensor.frame_rate_hz", "expected 10 for preset " + sc.sensor.preset + " (simulated at 10 Hz)");
    std::string prof = "RNG19_RFL8_SIG16_NIR16";
    r.get(s, "sensor", "profile", prof);
    if (prof == "RNG19_RFL8_SIG16_NIR16") {
      sc.sensor.profile = UdpProfile::kRng19Rfl8Sig16Nir16;
    } else if (prof == "LEGACY") {
      sc.sensor.profile = UdpProfile::kLegacy;
    } else {
      r.fail("sensor.profile", "expected RNG19_RFL8_SIG16_NIR16 or LEGACY");
    }
    r.get_u64(s, "sensor", "serial", sc.sensor.serial);
    std::uint64_t init = sc.sensor.init_id;
    r.get_u64(s, "sensor", "init_id", init);
    sc.sensor.init_id = static_cast<std::uint32_t>(init & 0xFFFFFFU);
    try {
      (void)make_sensor_model(sc.sensor);  // the preset's window, columns and rate together
    } catch (const std::runtime_error& e) {
      r.fail("sensor", e.what());
    }
  }
  if (const auto m = root["mounting"]) {
    r.only_keys(m, "mounting", {"height", "roll_deg", "pitch_deg", "yaw_deg"});
    r.get(m, "mounting", "height", sc.mounting.height, 0.0, 100.0);
    r.get(m, "mounting", "roll_deg", sc.mounting.roll_deg, -180.0, 180.0);
    r.get(m, "mounting", "pitch_deg", sc.mounting.pitch_deg, -90.0, 90.0);
    r.get(m, "mounting", "yaw_deg", sc.mounting.yaw_deg, -180.0, 180.0);
  }
  if (const auto g = root["ground"]) {
    r.only_keys(g, "ground", {"slope_x", "slope_y", "reflectivity"});
    r.get(g, "ground", "slope_x", sc.ground.slope_x, -0.3, 0.3);
    r.get(g, "ground", "slope_y", sc.ground.slope_y, -0.3, 0.3);
    r.get(g, "ground", "reflectivity", sc.ground.reflectivity, 1.0, 255.0);
  }
  if (const auto e = root["effects"]) {
    r.only_keys(e, "effects", {"range_noise_m", "dropout", "rolling_shutter", "shake"});
    r.get(e, "effects", "range_noise_m", sc.effects.range_noise_m, 0.0, 1.0);
    r.get(e, "effects", "dropout", sc.effects.dropout, 0.0, 1.0);
    r.get(e, "effects", "rolling_shutter", sc.effects.rolling_shutter);
    if (const auto k = e["shake"]) {
      r.only_keys(k, "effects.shake", {"peak_accel", "pitch_hz", "roll_hz"});
      r.get(k, "effects.shake", "peak_accel", sc.effects.shake.peak_accel, 0.0, 50.0);
      r.get(k, "effects.shake", "pitch_hz", sc.effects.shake.pitch_hz, 0.05, 20.0);
      r.get(k, "effects.shake", "roll_hz", sc.effects.shake.roll_hz, 0.05, 20.0);
    }
  }
  // The site's map for the daemon (tracking.lanes, ...): not the
  // simulator's, which only checks that it is a mapping; tools/accuracy.py
  // passes it to the daemon's config, whose loader checks its keys.
  if (const auto site = root["site"]; site && !site.IsMap()) r.fail("site", "expected a mapping of daemon config sections");
  if (const auto st = root["static"]) {
    r.only_keys(st, "static", {"poles", "walls", "trees"});
    auto list = [&](const char* k, auto&& each) {
      const auto l = st[k];
      if (!l) return;
      if (!l.IsSequence()) r.fail(std::string("static.") + k, "expected a list");
      for (std::size_t i = 0; i < l.size(); ++i) each(l[i], std::string("static.") + k + "[" + std::to_string(i) + "]");
    };
    list("poles", [&](const YAML::Node& n, const std::string& key) {
      r.only_keys(n, key, {"x", "y", "radius", "height"});
      PoleSpec p;
      r.get(n, key, "x", p.x, -1e4, 1e4);
      r.get(n, key, "y", p.y, -1e4, 1e4);
      r.get(n, key, "radius", p.radius, 0.01, 5.0);
      r.get(n, key, "height", p.height, 0.1, 50.0);
      sc.poles.push_back(p);
    });
    list("walls", [&](const YAML::Node& n, const std::string& key) {
      r.only_keys(n, key, {"from", "to", "height", "thickness"});
      WallSpec w;
      for (const char* k : {"from", "to"}) {
        const auto p = n[k];
        if (!p || !p.IsSequence() || p.size() != 2) r.fail(Reader::join(key, k), "expected [x, y]");
        const double x = r.number(p[0], Reader::join(key, k) + "[0]");
        const double y = r.number(p[1], Reader::join(key, k) + "[1]");
        if (k[0] == 'f') {
          w.x0 = x;
          w.y0 = y;
        } else {
          w.x1 = x;
          w.y1 = y;
        }
      }
      r.get(n, key, "height", w.height, 0.1, 50.0);
      r.get(n, key, "thickness", w.thickness, 0.01, 5.0);
      sc.walls.push_back(w);
    });
    list("trees", [&](const YAML::Node& n, const std::string& key) {
      r.only_keys(n, key, {"x", "y", "trunk_radius", "trunk_height", "crown_radius", "sway_amplitude", "sway_hz", "porosity"});
      TreeSpec t;
      r.get(n, key, "x", t.x, -1e4, 1e4);
      r.get(n, key, "y", t.y, -1e4, 1e4);
      r.get(n, key, "trunk_radius", t.trunk_radius, 0.01, 2.0);
      r.get(n, key, "trunk_height", t.trunk_height, 0.1, 20.0);
      r.get(n, key, "crown_radius", t.crown_radius, 0.1, 10.0);
      r.get(n, key, "sway_amplitude", t.sway_amplitude, 0.0, 3.0);
      r.get(n, key, "sway_hz", t.sway_hz, 0.0, 5.0);
      r.get(n, key, "porosity", t.porosity, 0.0, 0.95);
      sc.trees.push_back(t);
    });
  }
  if (const auto a = root["actors"]) {
    if (!a.IsSequence()) r.fail("actors", "expected a list");
    std::set<int> ids;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto key = "actors[" + std::to_string(i) + "]";
      sc.actors.push_back(parse_actor(r, a[i], key, static_cast<int>(i)));
      if (!ids.insert(sc.actors.back().id).second)
        r.fail(key + ".id", "duplicate actor id " + std::to_string(sc.actors.back().id));
    }
  }
  const auto collisions = find_collisions(sc);
  if (!collisions.empty()) {
    std::string msg = source + ": actors must not overlap (a lidar cannot see two objects in one place): ";
    for (std::size_t i = 0; i < collisions.size() && i < 3; ++i) msg += (i > 0 ? "; " : "") + describe(sc, collisions[i]);
    if (collisions.size() > 3) msg += "; and " + std::to_string(collisions.size() - 3) + " more pairs";
    throw std::runtime_error(msg);
  }
  return sc;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path);
}

std::array<double, 3> default_size(ObjectClass c) noexcept {
  switch (c) {
    case ObjectClass::kPedestrian: return {0.6, 0.6, 1.75};
    case ObjectClass::kCyclist: return {1.8, 0.6, 1.75};
    case ObjectClass::kMotorcycle: return {2.2, 0.8, 1.5};
    case ObjectClass::kCar: return {4.6, 1.85, 1.5};
    case ObjectClass::kTruck: return {10.0, 2.5, 3.6};
    case ObjectClass::kOther: return {1.0, 1.0, 1.0};
  }
  return {1.0, 1.0, 1.0};
}

}  // namespace rt::sim
