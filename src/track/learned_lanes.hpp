// Directions of travel learned from traffic (tracking.learned_lanes).
//
// A ground grid below the sensor: each time a confirmed track moving faster
// than min_speed enters a cell, the cell takes one vote, the unit vector of
// the track's velocity. A cell whose votes come from at least min_votes
// passages and agree (the length of their mean vector at least min_share:
// one-way traffic, not the boundary between two opposing lanes) has a learned
// direction of travel, used where no lane is configured, as a hand-drawn
// lane's heading would be. The grid is written out as a `tracking.lanes`
// fragment (one square lane per learned cell) that the daemon reloads at
// restart and an operator can view, edit or paste into the configuration.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/mounting.hpp"
#include "core/config_fields.hpp"

namespace rt {

struct LearnedLanesConfig {
  bool enabled = false;
  double cell = 2.0;            // [m] side of a grid cell (about half a lane)
  double extent = 60.0;         // [m] the grid covers |x|, |y| <= extent around the pole's foot
  int min_votes = 3;            // [passages] a cell needs this many tracks through it
  double min_share = 0.8;       // [1] length of the mean unit vector of its votes (1 = all alike)
  double min_speed = 2.0;       // [m/s] only tracks moving faster vote
  std::string file;             // learned directions saved here and reloaded at start ("" = not saved)
  double save_period_s = 60.0;  // [s] saved this often and at shutdown

  template <class V> void visit(V& v) {
    v.field("enabled", enabled,
            {.doc = "learn the directions of travel from confirmed moving tracks and use them where no lane is configured"});
    v.field("cell", cell, {.unit = "m", .min = 0.25, .max = 20.0, .doc = "side of a cell of the learning grid"});
    v.field("extent", extent,
            {.unit = "m", .min = 1.0, .max = 500.0, .doc = "the grid covers |x| and |y| up to this around the pole's foot"});
    v.field("min_votes", min_votes,
            {.unit = "passages",
             .min = 1,
             .max = 100000,
             .doc = "a cell's direction is learned after this many tracks passed through it",
             .live = true});
    v.field("min_share", min_share,
            {.min = 0.0, .max = 1.0, .doc = "the votes must agree: length of their mean unit vector at least this", .live = true});
    v.field("min_speed", min_speed,
            {.unit = "m/s", .min = 0.0, .max = 50.0, .doc = "only tracks moving faster than this vote", .live = true});
    v.field(
        "file", file,
        {.doc = "the learned directions are saved here as a tracking.lanes fragment and reloaded at start (empty: not saved)"});
    v.field(
        "save_period_s", save_period_s,
        {.unit = "s", .min = 0.0, .max = 86400.0, .doc = "saved this often and at shutdown (0: at shutdown only)", .live = true});
  }
};

class LearnedLanes {
 public:
  static constexpr std::uint32_t kNoCell = 0xFFFFFFFFu;

  // Sizes the grid (allocates); keeps nothing learned when the layout changes.
  void configure(const LearnedLanesConfig& config, const MountingConfig& mounting);
  void clear();

  // A track at (x, y) moving (vx, vy); `last_cell` is the track's own memory
  // of the cell it voted in last (kNoCell at birth): one vote per passage.
  // Its first vote also covers the way it came, `behind` metres back along
  // its velocity (it was tracked there before it could vote: the entry into
  // the view, where headings matter most).
  void observe(double x, double y, double vx, double vy, double behind, std::uint32_t& last_cell) noexcept;

  // The learned direction of travel at (x, y) [rad], if any.
  bool heading_at(double x, double y, double& heading) const noexcept;
  // ... or that of the nearest learned cell within `reach` of (x, y) whose
  // direction runs along `axis` (either way, within 30°).
  bool heading_along(double x, double y, double axis, double reach, double& heading) const noexcept;

  std::size_t learned_cells() const noexcept;
  std::uint64_t votes() const noexcept { return votes_; }

  // The learned cells as a tracking.lanes YAML fragment (header: the mounting).
  std::string to_yaml() const;
  // Reads a fragment written by to_yaml(); false with `message` when the file
  // is unreadable, of another mounting or cell layout (then nothing is kept).
  bool from_yaml(const std::string& text, std::string& message);
  bool save(const std::string& path, std::string& error) const;
  bool load(const std::string& path, std::string& message);

 private:
  struct Cell {
    float sx = 0.0F, sy = 0.0F;  // sum of the votes' unit vectors
    std::uint32_t n = 0;         // votes
  };
  bool index(double x, double y, std::uint32_t& i) const noexcept;
  bool learned(const Cell& c) const noexcept;
  std::string header() const;

  LearnedLanesConfig config_;
  MountingConfig mounting_;
  std::uint32_t side_ = 0;  // cells per grid side
  std::vector<Cell> cells_;
  std::uint64_t votes_ = 0;
};

}  // namespace rt
