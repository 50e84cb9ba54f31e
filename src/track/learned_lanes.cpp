#include "track/learned_lanes.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/portable_math.hpp"

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
}  // namespace

void LearnedLanes::configure(const LearnedLanesConfig& config, const MountingConfig& mounting) {
  const auto side = static_cast<std::uint32_t>(std::ceil(2.0 * config.extent / config.cell));
  const bool same_layout = side == side_ && config.cell == config_.cell && config.extent == config_.extent &&
                           mounting.height == mounting_.height && mounting.roll_deg == mounting_.roll_deg &&
                           mounting.pitch_deg == mounting_.pitch_deg && mounting.yaw_deg == mounting_.yaw_deg;
  config_ = config;
  mounting_ = mounting;
  if (!same_layout || cells_.size() != static_cast<std::size_t>(side) * side) {
    side_ = side;
    cells_.assign(static_cast<std::size_t>(side) * side, Cell{});
    votes_ = 0;
  }
}

void LearnedLanes::clear() {
  cells_.assign(cells_.size(), Cell{});
  votes_ = 0;
}

bool LearnedLanes::index(double x, double y, std::uint32_t& i) const noexcept {
  if (side_ == 0) return false;
  const double fx = (x + config_.extent) / config_.cell, fy = (y + config_.extent) / config_.cell;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < side_ && fy < side_)) return false;
  i = static_cast<std::uint32_t>(fy) * side_ + static_cast<std::uint32_t>(fx);
  return true;
}

bool LearnedLanes::learned(const Cell& c) const noexcept {
  if (c.n == 0 || c.n < static_cast<std::uint32_t>(config_.min_votes)) return false;
  return rt::norm2d(c.sx, c.sy) >= config_.min_share * c.n;
}

void LearnedLanes::observe(double x, double y, double vx, double vy, double behind, std::uint32_t& last_cell) noexcept {
  const double v = rt::norm2d(vx, vy);
  std::uint32_t i = 0;
  if (!config_.enabled || v < config_.min_speed || v <= 0.0 || !index(x, y, i) || i == last_cell) return;
  const float ux = static_cast<float>(vx / v), uy = static_cast<float>(vy / v);
  const auto vote = [&](std::uint32_t k) {
    Cell& c = cells_[k];
    c.sx += ux;
    c.sy += uy;
    ++c.n;
    ++votes_;
  };
  if (last_cell == kNoCell) {
    std::uint32_t prev = i;
    for (double d = 0.5 * config_.cell; d <= behind; d += 0.5 * config_.cell) {
      std::uint32_t k = 0;
      if (!index(x - d * ux, y - d * uy, k)) break;
      if (k != prev) vote(k);
      prev = k;
    }
  }
  last_cell = i;
  vote(i);
}

bool LearnedLanes::heading_at(double x, double y, double& heading) const noexcept {
  std::uint32_t i = 0;
  if (!config_.enabled || !index(x, y, i) || !learned(cells_[i])) return false;
  heading = std::atan2(cells_[i].sy, cells_[i].sx);
  return true;
}

bool LearnedLanes::heading_along(double x, double y, double axis, double reach, double& heading) const noexcept {
  // The nearest learned cell (by its centre) within reach whose direction
  // runs along the axis (either way, within 30 degrees).
  if (!config_.enabled || side_ == 0) return false;
  const double c = config_.cell;
  const auto lo = [&](double v) { return static_cast<long>(std::floor((v - reach + config_.extent) / c)); };
  const auto hi = [&](double v) { return static_cast<long>(std::floor((v + reach + config_.extent) / c)); };
  double best = reach * reach;
  bool found = false;
  for (long iy = std::max(0L, lo(y)); iy <= std::min(static_cast<long>(side_) - 1, hi(y)); ++iy) {
    for (long ix = std::max(0L, lo(x)); ix <= std::min(static_cast<long>(side_) - 1, hi(x)); ++ix) {
      const Cell& cell = cells_[static_cast<std::size_t>(iy) * side_ + static_cast<std::size_t>(ix)];
      if (!learned(cell)) continue;
      const double h = std::atan2(cell.sy, cell.sx);
      if (std::abs(std::cos(h - axis)) < std::cos(30.0 * kDeg)) continue;
      const double cx = -config_.extent + (static_cast<double>(ix) + 0.5) * c - x;
      const double cy = -config_.extent + (static_cast<double>(iy) + 0.5) * c - y;
      if (cx * cx + cy * cy <= best) {
        best = cx * cx + cy * cy;
        heading = h;
        found = true;
      }
    }
  }
  return found;
}

std::size_t LearnedLanes::learned_cells() const noexcept {
  std::size_t n = 0;
  for (const Cell& c : cells_) n += learned(c) ? 1 : 0;
  return n;
}

std::string LearnedLanes::header() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "# learned-lanes v1 cell %.3f extent %.3f mounting %.4f %.4f %.4f %.4f\n", config_.cell,
                config_.extent, mounting_.height, mounting_.roll_deg, mounting_.pitch_deg, mounting_.yaw_deg);
  return buf;
}

std::string LearnedLanes::to_yaml() const {
  std::ostringstream out;
  out << header();
  out << "# Directions of travel learned from traffic (tracking.learned_lanes): one square lane per\n"
         "# learned cell, the mean direction of the tracks that passed it. Paste into the configuration\n"
         "# as tracking.lanes to keep them as drawn lanes; edit or delete entries freely.\n";
  out << "tracking:\n  lanes:\n";
  std::size_t written = 0;
  for (std::uint32_t iy = 0; iy < side_; ++iy) {
    for (std::uint32_t ix = 0; ix < side_; ++ix) {
      const Cell& c = cells_[static_cast<std::size_t>(iy) * side_ + ix];
      if (c.n == 0) continue;
      const double x0 = -config_.extent + ix * config_.cell, y0 = -config_.extent + iy * config_.cell;
      const double x1 = x0 + config_.cell, y1 = y0 + config_.cell;
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "    - {heading_deg: %.1f, vertices: [[%.2f, %.2f], [%.2f, %.2f], [%.2f, %.2f], [%.2f, %.2f]]}"
                    "  # votes %u sum %.3f %.3f%s\n",
                    std::atan2(c.sy, c.sx) / kDeg, x0, y0, x1, y0, x1, y1, x0, y1, c.n, c.sx, c.sy,
                    learned(c) ? "" : " (not learned yet)");
      // A cell not learned yet is kept in the file (its votes carry over) but
      // commented out, so that the fragment holds only learned directions.
      out << (learned(c) ? "" : "#") << buf;
      ++written;
    }
  }
  if (written == 0) out << "    []\n";
  return out.str();
}

bool LearnedLanes::from_yaml(const std::string& text, std::string& message) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("# learned-lanes v1 ", 0) != 0) {
    message = "not a learned-lanes file (no '# learned-lanes v1' header)";
    return false;
  }
  if (line + "\n" != header()) {
    message = "written for another mounting or grid (" + line.substr(2) + "; now " + header().substr(2, header().size() - 3) +
              "): discarded, relearning";
    return false;
  }
  std::vector<Cell> cells(cells_.size());
  std::uint64_t votes = 0;
  while (std::getline(in, line)) {
    const std::size_t at = line.find("- {heading_deg:");
    const std::size_t tail = line.find("# votes ");
    if (at == std::string::npos || tail == std::string::npos) continue;
    double h = 0.0, x0 = 0.0, y0 = 0.0, sx = 0.0, sy = 0.0;
    unsigned n = 0;
    if (std::sscanf(line.c_str() + at, "- {heading_deg: %lf, vertices: [[%lf, %lf]", &h, &x0, &y0) != 3 ||
        std::sscanf(line.c_str() + tail, "# votes %u sum %lf %lf", &n, &sx, &sy) != 3) {
      message = "unreadable line: " + line;
      return false;
    }
    std::uint32_t i = 0;
    if (!index(x0 + 0.5 * config_.cell, y0 + 0.5 * config_.cell, i)) continue;
    cells[i] = {static_cast<float>(sx), static_cast<float>(sy), n};
    votes += n;
  }
  cells_ = std::move(cells);
  votes_ = votes;
  return true;
}

bool LearnedLanes::save(const std::string& path, std::string& error) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) {
      error = "cannot write " + tmp;
      return false;
    }
    f << to_yaml();
    if (!f) {
      error = "write to " + tmp + " failed";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = "cannot rename " + tmp + " to " + path;
    return false;
  }
  return true;
}

bool LearnedLanes::load(const std::string& path, std::string& message) {
  std::ifstream f(path);
  if (!f) {
    message.clear();  // nothing saved yet
    return false;
  }
  std::ostringstream s;
  s << f.rdbuf();
  return from_yaml(s.str(), message);
}

}  // namespace rt
