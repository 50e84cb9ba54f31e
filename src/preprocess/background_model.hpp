// The learned static background: a model per beam x azimuth cell of the
// sensor's range image, learned continuously from the frames themselves.
//
// Each cell keeps two range modes, each with a net evidence count: a return
// within the match tolerance of a mode adds to it; a return farther than a
// mode sees through it and takes from it (a vehicle that has left, the
// porous part of a crown); a return that matches neither mode takes from
// both and replaces one whose count has run out (a frequent-items count: a
// mode present in more than a third of the cell's returns cannot be pushed
// out by passing traffic). A mode whose count reaches learn_s worth of
// updates becomes background; one that appeared nearer than the cell's
// learned background (a vehicle that parks) needs park_s. A return is
// foreground when it is nearer than the nearest background of its cell and
// of its neighbour cells in azimuth by more than the margin (max of the base
// margin, margin_rel of its range and spread_factor times the learned spread
// of that background mode): swaying crowns and flags learn their spread, and
// a crown's edge that sways across cells is covered by its neighbours.
//
// Cost: every return above the ground is classified with one load (the
// cell's two thresholds side by side) and one compare; a block of returns
// learns in one frame in update_every (staggered by block: the decoders give
// the returns in a fixed order, so a block covers the same cells every
// frame), and the ground returns of the other blocks are not even located.
// The tables are allocated once (configure()); nothing is allocated per frame.
//
// The model is saved to state_dir/background.bin (save()) and loaded at
// start (load()); the file names the mounting and the cell layout it was
// learned with, and a file of another mounting or layout is discarded with a
// log line (the model relearns).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/background_status.hpp"
#include "core/mounting.hpp"
#include "preprocess/background_config.hpp"

namespace rt {

class BackgroundModel {
 public:
  BackgroundModel() = default;
  // (Re)allocates the tables for `c` and forgets what was learned when the
  // layout or the mounting changed (not per frame).
  void configure(const BackgroundConfig& c, const MountingConfig& mounting);
  // Applies the live fields of `c` (thresholds, times) without forgetting.
  void set_thresholds(const BackgroundConfig& c);
  bool enabled() const noexcept { return config_.enabled; }
  bool compensates() const noexcept { return config_.enabled && config_.shake_compensation; }

  // Starts a frame stamped `stamp_ns` (sensor time; 0 = unknown: 10 Hz assumed).
  void begin_frame(std::int64_t stamp_ns) noexcept;
  // Classifies one return (sensor frame x, y; its range) of beam `ring` and
  // learns from it when its cell's turn has come: true = background.
  bool classify(float sx, float sy, float range, std::uint16_t ring) noexcept;
  // Learns from a return that is not classified (the ground: a vehicle that
  // stops on the road is nearer than the road's background, so it needs park_s).
  void learn(float sx, float sy, float range, std::uint16_t ring) noexcept;
  // The same for a return whose azimuth cell is known (column(), or columns()
  // for a block): `learn` = the cell learns from it in this frame (learns()).
  bool classify_at(std::uint32_t col, float range, std::uint16_t ring, bool learn) noexcept;
  void learn_at(std::uint32_t col, float range, std::uint16_t ring) noexcept;
  // Whether the returns of block `block` (a run of consecutive returns of the
  // frame, in the decoder's fixed order: the same cells every frame) learn
  // in this frame: one frame in update_every, staggered by block.
  bool learns(std::size_t block) const noexcept { return ((static_cast<std::uint32_t>(block) + phase_) & update_mask_) == 0; }
  // The sensor's tilt in this frame against the reference attitude (the pole's
  // shake): the small rotation (sensor frame, rad, about x and y) that takes
  // this frame's rays to the reference's. Each return is then compared with,
  // and learns in, the beam whose elevation it has in the reference (the
  // beams' elevations are learned from the ground's returns: observe()).
  // (0, 0) or shake_compensation off: the beam as decoded.
  void set_tilt(double wx, double wy) noexcept;
  // A ground return of beam `ring` with the sine of its elevation `sin_el`.
  void observe(std::uint16_t ring, float sin_el) noexcept {
    if (ring >= rings_) return;
    ring_sum_[ring] += sin_el;
    ring_n_[ring] += 1.0;
  }
  // The azimuth cell of a return (sensor frame x, y).
  std::uint32_t column(float sx, float sy) const noexcept { return column_of(sx, sy); }
  // Ends the frame: updates the state and the share of background.
  void end_frame() noexcept;

  BackgroundStatus status() const noexcept;
  // The status at host time now (stale when no frame came for stale_s).
  BackgroundStatus status_at(std::int64_t stamp_ns) const noexcept;

  // Saves to dir/background.bin (written to a temporary file, then renamed).
  // False, with `error` set, on failure.
  bool save(const std::string& dir, std::string& error) const;
  // Loads dir/background.bin. False when absent or discarded; `message` then
  // says why (empty when there was no file).
  bool load(const std::string& dir, std::string& message);
  static std::string file_path(const std::string& dir);

  // Forgets everything (a moved sensor).
  void reset() noexcept;
  std::size_t cells() const noexcept { return th_.size(); }
  std::size_t learned_cells() const noexcept;
  std::int64_t frames_seen() const noexcept { return frames_; }

 private:
  struct Cell {
    float range[2];         // the two modes [m]; 0 = empty slot
    float spread[2];        // mean absolute deviation of the mode's returns [m]
    std::int16_t count[2];  // net evidence [updates]
    std::uint8_t flags;     // kBg0, kBg1 (mode is background), kPark0, kPark1 (appeared nearer than the background)
    std::uint8_t pad;
    std::uint16_t pad2;
  };
  static constexpr std::uint8_t kBg[2] = {1, 2};
  static constexpr std::uint8_t kPark[2] = {4, 8};

  BackgroundConfig config_;
  MountingConfig mounting_;
  std::vector<Cell> cells_;
  // Per cell, the two thresholds side by side (one cache line access per return):
  struct Threshold {
    float fg;  // min of bg over the cell and its azimuth neighbours: a return nearer is foreground
    float bg;  // the nearest background range minus its margin (own cell), +inf none
  };
  std::vector<Threshold> th_;
  std::vector<float> col_sin_, col_cos_;   // per azimuth cell: its centre's sin and cos
  std::vector<std::int8_t> ring_shift_;    // per azimuth cell: beams to add this frame (the tilt, to the nearest beam)
  std::vector<double> ring_sum_, ring_n_;  // per beam: the ground returns' sum of sin(elevation), their count
  double ring_step_ = 0.0;                 // [rad] elevation per beam index (signed), 0 = unknown
  bool tilted_ = false;                    // ring_shift_ is not all 0
  int cols_ = 0, rings_ = 0, col_shift_ = 0;
  float col_scale_ = 0.0F;
  std::int64_t frames_ = 0;      // frames learned from (kept across restarts)
  std::int64_t created_ns_ = 0;  // stamp of the first frame learned from
  std::int64_t last_stamp_ns_ = 0;
  std::int64_t synthetic_ns_ = 0;
  double frame_dt_s_ = 0.1;
  std::uint32_t phase_ = 0;
  std::uint32_t update_mask_ = 0;
  std::int16_t learn_updates_ = 0, park_updates_ = 0, count_cap_ = 0;
  float margin_ = 0.3F, margin_rel_ = 0.01F, spread_factor_ = 3.0F;
  // Counts of the current frame.
  std::uint64_t n_returns_ = 0, n_background_ = 0, n_learned_ = 0;
  double share_ = 0.0, learned_share_ = 0.0;

  void update_cell(std::size_t c, float r) noexcept;
  float background_threshold(const Cell& e) const noexcept;
  void refresh_foreground(std::size_t col, std::size_t ring) noexcept;
  void refresh_threshold(std::size_t c) noexcept;
  void rebuild_thresholds() noexcept;
  std::uint32_t column_of(float sx, float sy) const noexcept;
  std::size_t cell_of(std::uint32_t col, std::uint16_t ring) const noexcept {
    int r = ring;
    if (tilted_) r = std::clamp(r + ring_shift_[col], 0, rings_ - 1);
    return static_cast<std::size_t>(col) * static_cast<std::size_t>(rings_) + static_cast<std::size_t>(r);
  }
};

}  // namespace rt
