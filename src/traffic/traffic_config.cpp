#include "traffic/traffic_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "core/portable_math.hpp"

namespace rt {

void TrafficConfig::validate(std::vector<std::pair<std::string, std::string>>& errors) const {
  if (intervals_s.empty() || intervals_s.size() > kMaxTrafficIntervals)
    errors.emplace_back("intervals_s", "expected 1 to " + std::to_string(kMaxTrafficIntervals) + " intervals, got " +
                                           std::to_string(intervals_s.size()));
  if (lines.size() > kMaxTrafficZones)
    errors.emplace_back("lines",
                        "expected at most " + std::to_string(kMaxTrafficZones) + " lines, got " + std::to_string(lines.size()));
  if (zones.size() > kMaxTrafficZones)
    errors.emplace_back("zones",
                        "expected at most " + std::to_string(kMaxTrafficZones) + " zones, got " + std::to_string(zones.size()));
  if (approaches.size() > kMaxTrafficZones)
    errors.emplace_back("approaches", "expected at most " + std::to_string(kMaxTrafficZones) + " approaches, got " +
                                          std::to_string(approaches.size()));
  std::set<std::string> names;
  auto unique = [&](const std::string& key, const std::string& name) {
    if (name.empty()) errors.emplace_back(key + ".name", "expected a non-empty name");
    else if (!names.insert(name).second) errors.emplace_back(key + ".name", "expected a unique name, '" + name + "' is taken");
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const CountLine& l = lines[i];
    const std::string key = "lines[" + std::to_string(i) + "]";
    unique(key, l.name);
    const double dx = l.to[0] - l.from[0], dy = l.to[1] - l.from[1];
    const double len = rt::norm2d(dx, dy);
    if (len < 0.1) {
      errors.emplace_back(key + ".to", "expected a line at least 0.1 m long, its ends are " + std::to_string(len) + " m apart");
      continue;
    }
    const double h = l.heading_deg * std::numbers::pi / 180.0;
    // The counted direction must cross the line, not run along it.
    if (std::abs(std::cos(h) * -dy / len + std::sin(h) * dx / len) < 0.17)
      errors.emplace_back(key + ".heading_deg", "expected a direction across the line (more than 10 deg from it)");
  }
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const std::string key = "zones[" + std::to_string(i) + "]";
    unique(key, zones[i].name);
    if (zones[i].directed && zones[i].kind != TrafficZone::Kind::kLane)
      errors.emplace_back(key + ".directed", "expected false: only a lane has a direction of travel");
  }
  for (std::size_t i = 0; i < approaches.size(); ++i) {
    const Approach& a = approaches[i];
    const std::string key = "approaches[" + std::to_string(i) + "]";
    unique(key, a.name);
    auto zone_named = [&](const std::string& n) {
      return std::any_of(zones.begin(), zones.end(), [&](const TrafficZone& z) { return z.name == n; });
    };
    if (!zone_named(a.origin)) errors.emplace_back(key + ".origin", "expected the name of a zone, got '" + a.origin + "'");
    if (!zone_named(a.destination))
      errors.emplace_back(key + ".destination", "expected the name of a zone, got '" + a.destination + "'");
    if (a.origin == a.destination) errors.emplace_back(key + ".destination", "expected a zone other than the origin");
  }
  // The PET grid covers the zones and lines; it is reserved at start.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto add = [&](const std::array<double, 2>& p) {
    x0 = std::min(x0, p[0]);
    y0 = std::min(y0, p[1]);
    x1 = std::max(x1, p[0]);
    y1 = std::max(y1, p[1]);
  };
  for (const auto& z : zones)
    for (const auto& p : z.vertices) add(p);
  for (const auto& l : lines) {
    add(l.from);
    add(l.to);
  }
  if (x1 >= x0) {
    const double cells = std::ceil((x1 - x0 + 10.0) / pet_cell) * std::ceil((y1 - y0 + 10.0) / pet_cell);
    if (cells > static_cast<double>(kMaxPetCells))
      errors.emplace_back("pet_cell", "expected a cell large enough for the zones' extent (" + std::to_string(x1 - x0) + " x " +
                                          std::to_string(y1 - y0) + " m) to make at most " + std::to_string(kMaxPetCells) +
                                          " cells");
  }
}

}  // namespace rt
