#include "preprocess/background_model.hpp"

#include "core/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace rt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kPi = 3.14159265358979323846F;
constexpr std::int16_t kMatchGain = 2;   // a matching return adds this, one seen through or unmatched takes 1
constexpr std::int16_t kSeeThrough = 2;  // a return farther than a mode (seen through it) takes this
constexpr float kRangeGain = 0.125F;     // a mode's range and spread follow its returns at this rate

// The file: a header, then the cells as stored in memory.
constexpr char kMagic[8] = {'R', 'T', 'B', 'G', 'M', 'D', 'L', '1'};
struct FileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t cell_bytes;
  std::int32_t rings;
  std::int32_t cols;
  double height, roll_deg, pitch_deg, yaw_deg;
  std::int64_t frames;
  std::int64_t created_ns;
  std::int64_t saved_ns;
};
constexpr std::uint32_t kFileVersion = 1;

// atan2(y, x) to about 1e-5 rad, branch-free (a polynomial on [0, 1]).
inline float fast_atan2(float y, float x) noexcept {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  const float a = mx > 0.0F ? mn / mx : 0.0F;
  const float s = a * a;
  float r = ((-0.0464964749F * s + 0.15931422F) * s - 0.327622764F) * s * a + a;
  r = ay > ax ? 0.5F * kPi - r : r;
  r = x < 0.0F ? kPi - r : r;
  return y < 0.0F ? -r : r;
}

bool same_mounting(const MountingConfig& a, const FileHeader& h) noexcept {
  constexpr double kTol = 1e-6;
  return std::abs(a.height - h.height) <= kTol && std::abs(a.roll_deg - h.roll_deg) <= kTol &&
         std::abs(a.pitch_deg - h.pitch_deg) <= kTol && std::abs(a.yaw_deg - h.yaw_deg) <= kTol;
}

}  // namespace

void BackgroundModel::configure(const BackgroundConfig& c, const MountingConfig& mounting) {
  int cols = 1;
  while (cols < c.azimuth_cells) cols <<= 1;  // a power of two
  const bool layout = cols != cols_ || c.rings != rings_ || !c.enabled != !config_.enabled;
  const bool moved = mounting.height != mounting_.height || mounting.roll_deg != mounting_.roll_deg ||
                     mounting.pitch_deg != mounting_.pitch_deg || mounting.yaw_deg != mounting_.yaw_deg;
  config_ = c;
  mounting_ = mounting;
  if (layout || moved || cells_.empty()) {
    cols_ = c.enabled ? cols : 0;
    rings_ = c.enabled ? c.rings : 0;
    col_shift_ = 0;
    while ((1 << col_shift_) < cols_) ++col_shift_;
    col_scale_ = static_cast<float>(cols_) / (2.0F * kPi);
    const std::size_t n = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rings_);
    cells_.assign(n, Cell{});
    th_.assign(n, Threshold{kInf, kInf});
    col_sin_.resize(static_cast<std::size_t>(cols_));
    col_cos_.resize(static_cast<std::size_t>(cols_));
    for (int k = 0; k < cols_; ++k) {  // column_of: az = atan2 + pi in [0, 2 pi)
      const double az = (static_cast<double>(k) + 0.5) / static_cast<double>(col_scale_) - static_cast<double>(kPi);
      col_sin_[static_cast<std::size_t>(k)] = static_cast<float>(std::sin(az));
      col_cos_[static_cast<std::size_t>(k)] = static_cast<float>(std::cos(az));
    }
    ring_shift_.assign(static_cast<std::size_t>(cols_), 0);
    ring_sum_.assign(static_cast<std::size_t>(rings_), 0.0);
    ring_n_.assign(static_cast<std::size_t>(rings_), 0.0);
    ring_step_ = 0.0;
    tilted_ = false;
    frames_ = 0;
    created_ns_ = 0;
  }
  set_thresholds(c);
  rebuild_thresholds();
}

void BackgroundModel::set_thresholds(const BackgroundConfig& c) {
  const bool refresh = c.margin != config_.margin || c.margin_rel != config_.margin_rel ||
                       c.spread_factor != config_.spread_factor || c.neighbour_cells != config_.neighbour_cells;
  config_.learn_s = c.learn_s;
  config_.park_s = c.park_s;
  config_.margin = c.margin;
  config_.margin_rel = c.margin_rel;
  config_.spread_factor = c.spread_factor;
  config_.neighbour_cells = c.neighbour_cells;
  int every = 1;
  while (every < c.update_every) every <<= 1;  // a power of two (a mask per return, no division)
  config_.update_every = every;
  update_mask_ = static_cast<std::uint32_t>(every - 1);
  config_.stale_s = c.stale_s;
  config_.shake_compensation = c.shake_compensation;
  config_.save_period_s = c.save_period_s;
  margin_ = static_cast<float>(c.margin);
  margin_rel_ = static_cast<float>(c.margin_rel);
  spread_factor_ = static_cast<float>(c.spread_factor);
  // Evidence thresholds in count units: a cell learns every update_every frames.
  const double updates_per_s = 1.0 / (frame_dt_s_ * config_.update_every);
  const auto units = [&](double s) {
    return static_cast<std::int16_t>(std::clamp(std::ceil(kMatchGain * s * updates_per_s), 2.0, 16000.0));
  };
  learn_updates_ = units(config_.learn_s);
  park_updates_ = units(config_.park_s);
  count_cap_ = static_cast<std::int16_t>(std::min(32000, std::max<int>(learn_updates_, park_updates_) + learn_updates_));
  if (refresh) rebuild_thresholds();
}

void BackgroundModel::reset() noexcept {
  std::fill(cells_.begin(), cells_.end(), Cell{});
  std::fill(th_.begin(), th_.end(), Threshold{kInf, kInf});
  frames_ = 0;
  created_ns_ = 0;
  share_ = learned_share_ = 0.0;
}

void BackgroundModel::begin_frame(std::int64_t stamp_ns) noexcept {
  if (stamp_ns == 0) {
    synthetic_ns_ += 100000000LL;  // 10 Hz
    stamp_ns = synthetic_ns_;
  }
  if (last_stamp_ns_ != 0 && stamp_ns > last_stamp_ns_) {
    const double dt = std::clamp(static_cast<double>(stamp_ns - last_stamp_ns_) * 1e-9, 0.01, 1.0);
    const double before = frame_dt_s_;
    frame_dt_s_ += 0.05 * (dt - frame_dt_s_);
    if (std::abs(frame_dt_s_ - before) > 0.002) set_thresholds(config_);
  }
  last_stamp_ns_ = stamp_ns;
  if (created_ns_ == 0) created_ns_ = stamp_ns;
  ++phase_;
  n_returns_ = n_background_ = n_learned_ = 0;
}

std::uint32_t BackgroundModel::column_of(float sx, float sy) const noexcept {
  const float az = fast_atan2(sy, sx) + kPi;  // [0, 2 pi]
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(az * col_scale_)) & static_cast<std::uint32_t>(cols_ - 1);
}

bool BackgroundModel::classify(float sx, float sy, float range, std::uint16_t ring) noexcept {
  if (ring >= rings_ || !(range > 0.0F)) return false;  // not modelled: foreground
  const std::uint32_t col = column_of(sx, sy);
  return classify_at(col, range, ring, ((col + phase_) & update_mask_) == 0);
}

void BackgroundModel::learn(float sx, float sy, float range, std::uint16_t ring) noexcept {
  if (ring >= rings_ || !(range > 0.0F)) return;
  const std::uint32_t col = column_of(sx, sy);
  if (((col + phase_) & update_mask_) == 0) learn_at(col, range, ring);
}

bool BackgroundModel::classify_at(std::uint32_t col, float range, std::uint16_t ring, bool learn) noexcept {
  if (ring >= rings_ || !(range > 0.0F)) return false;  // not modelled: foreground
  const std::size_t c = cell_of(col, ring);
  const Threshold t = th_[c];
  const bool background = range >= t.fg;
  ++n_returns_;
  n_background_ += background ? 1U : 0U;
  n_learned_ += t.bg < kInf ? 1U : 0U;
  if (learn) update_cell(c, range);
  return background;
}

void BackgroundModel::learn_at(std::uint32_t col, float range, std::uint16_t ring) noexcept {
  if (ring >= rings_ || !(range > 0.0F)) return;
  update_cell(cell_of(col, ring), range);
}

void BackgroundModel::set_tilt(double wx, double wy) noexcept {
  const bool was = tilted_;
  tilted_ = false;
  if (!config_.shake_compensation || cells_.empty() || !(std::abs(ring_step_) > 1e-5)) {
    if (was) std::fill(ring_shift_.begin(), ring_shift_.end(), std::int8_t{0});
    return;
  }
  // A ray of azimuth a (near the horizon) turns in elevation by wx sin a - wy cos a.
  const float kx = static_cast<float>(wx / ring_step_), ky = static_cast<float>(wy / ring_step_);
  bool any = false;
  for (std::size_t k = 0; k < ring_shift_.size(); ++k) {
    const float beams = kx * col_sin_[k] - ky * col_cos_[k];
    const auto shift = static_cast<std::int8_t>(std::clamp(std::lround(beams), -8L, 8L));
    ring_shift_[k] = shift;
    any = any || shift != 0;
  }
  tilted_ = any;
}

void BackgroundModel::update_cell(std::size_t c, float r) noexcept {
  Cell& e = cells_[c];
  const float tol = std::max(margin_, margin_rel_ * r);
  int matched = -1;
  float best = kInf;
  for (int k = 0; k < 2; ++k) {
    const float d = std::fabs(r - e.range[k]);
    if (e.count[k] > 0 && d <= tol && d < best) {
      best = d;
      matched = k;
    }
  }
  bool has_bg_farther = false;
  for (int k = 0; k < 2; ++k) {
    if (e.count[k] > 0 && (e.flags & kBg[k]) != 0 && e.range[k] > r + tol) has_bg_farther = true;
  }
  if (matched >= 0) {
    const int k = matched;
    const float d = r - e.range[k];
    e.range[k] += kRangeGain * d;
    e.spread[k] += kRangeGain * (std::fabs(d) - e.spread[k]);
    const int cap = (e.flags & kPark[k]) != 0 ? count_cap_ : 2 * learn_updates_;
    e.count[k] = static_cast<std::int16_t>(std::min<int>(cap, e.count[k] + kMatchGain));
    const int o = 1 - k;
    if (e.count[o] > 0 && e.range[o] < r - tol) e.count[o] = static_cast<std::int16_t>(e.count[o] - kSeeThrough);
  } else {
    // Neither mode: both lose one (a frequent-items count), and an empty slot takes the new range.
    int slot = -1;
    for (int k = 0; k < 2; ++k) {
      if (e.count[k] > 0) --e.count[k];
      if (e.count[k] <= 0 && slot < 0) slot = k;
    }
    if (slot >= 0) {
      e.range[slot] = r;
      e.spread[slot] = 0.0F;
      e.count[slot] = kMatchGain;
      e.flags = static_cast<std::uint8_t>(e.flags & ~(kBg[slot] | kPark[slot]));
      if (has_bg_farther) e.flags = static_cast<std::uint8_t>(e.flags | kPark[slot]);
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (e.count[k] <= 0) {
      e.count[k] = 0;
      e.flags = static_cast<std::uint8_t>(e.flags & ~(kBg[k] | kPark[k]));
      continue;
    }
    const std::int16_t need = (e.flags & kPark[k]) != 0 ? park_updates_ : learn_updates_;
    if (e.count[k] >= need) {
      e.flags = static_cast<std::uint8_t>(e.flags | kBg[k]);
    } else if (2 * e.count[k] < need) {
      e.flags = static_cast<std::uint8_t>(e.flags & ~kBg[k]);  // hysteresis: background down to half the evidence
    }
  }
  refresh_threshold(c);
}

float BackgroundModel::background_threshold(const Cell& e) const noexcept {
  // The nearest learned mode less its margin; none learned: no threshold.
  float t = kInf;
  for (int k = 0; k < 2; ++k) {
    if ((e.flags & kBg[k]) == 0) continue;
    const float m = std::max({margin_, margin_rel_ * e.range[k], spread_factor_ * e.spread[k]});
    t = std::min(t, e.range[k] - m);
  }
  return t;
}

void BackgroundModel::refresh_foreground(std::size_t col, std::size_t ring) noexcept {
  // A return is foreground only when nearer than the background of its cell
  // and of neighbour_cells cells either side in azimuth.
  const std::size_t rings = static_cast<std::size_t>(rings_);
  const std::size_t mask = static_cast<std::size_t>(cols_ - 1);
  const int w = config_.neighbour_cells;
  float t = kInf;
  for (int dd = -w; dd <= w; ++dd) {
    const std::size_t n = (col + static_cast<std::size_t>(cols_) + static_cast<std::size_t>(dd)) & mask;
    t = std::min(t, th_[n * rings + ring].bg);
  }
  th_[col * rings + ring].fg = t;
}

void BackgroundModel::refresh_threshold(std::size_t c) noexcept {
  const float t = background_threshold(cells_[c]);
  const float old = th_[c].bg;
  th_[c].bg = t;
  // The neighbours' thresholds only when this one moved noticeably (its
  // range follows the returns by millimetres every update).
  if (old == t || (old < kInf && t < kInf && std::fabs(old - t) < 0.05F)) {
    th_[c].fg = std::min(th_[c].fg, t);
    return;
  }
  const std::size_t rings = static_cast<std::size_t>(rings_);
  const std::size_t col = c / rings, ring = c % rings;
  const std::size_t mask = static_cast<std::size_t>(cols_ - 1);
  const int w = config_.neighbour_cells;
  for (int dc = -w; dc <= w; ++dc) {
    refresh_foreground((col + static_cast<std::size_t>(cols_) + static_cast<std::size_t>(dc)) & mask, ring);
  }
}

void BackgroundModel::rebuild_thresholds() noexcept {
  if (cells_.empty()) return;
  for (std::size_t c = 0; c < cells_.size(); ++c) th_[c].bg = background_threshold(cells_[c]);
  for (std::size_t col = 0; col < static_cast<std::size_t>(cols_); ++col) {
    for (std::size_t ring = 0; ring < static_cast<std::size_t>(rings_); ++ring) refresh_foreground(col, ring);
  }
}

void BackgroundModel::end_frame() noexcept {
  ++frames_;
  // The beams' elevation per index (least squares over the beams seen on the ground).
  if (!ring_n_.empty() && (frames_ & 15) == 0) {
    double sn = 0, si = 0, sii = 0, se = 0, sie = 0;
    for (std::size_t r = 0; r < ring_n_.size(); ++r) {
      if (ring_n_[r] < 1.0) continue;
      const double e = std::asin(std::clamp(ring_sum_[r] / ring_n_[r], -1.0, 1.0));
      const double i = static_cast<double>(r);
      sn += 1.0;
      si += i;
      sii += i * i;
      se += e;
      sie += i * e;
    }
    const double den = sn * sii - si * si;
    ring_step_ = sn >= 4.0 && den > 0.0 ? (sn * sie - si * se) / den : 0.0;
  }
  if (n_returns_ > 0) {
    share_ = static_cast<double>(n_background_) / static_cast<double>(n_returns_);
    learned_share_ = static_cast<double>(n_learned_) / static_cast<double>(n_returns_);
  } else {
    share_ = learned_share_ = 0.0;
  }
}

std::size_t BackgroundModel::learned_cells() const noexcept {
  return static_cast<std::size_t>(std::count_if(th_.begin(), th_.end(), [](const Threshold& t) { return t.bg < kInf; }));
}

BackgroundStatus BackgroundModel::status() const noexcept { return status_at(last_stamp_ns_); }

BackgroundStatus BackgroundModel::status_at(std::int64_t stamp_ns) const noexcept {
  BackgroundStatus s;
  s.memory_bytes = cells_.capacity() * sizeof(Cell) + th_.capacity() * sizeof(Threshold);
  if (!config_.enabled) return s;
  s.share = share_;
  s.learned_share = learned_share_;
  s.age_s = created_ns_ != 0 && last_stamp_ns_ > created_ns_ ? static_cast<double>(last_stamp_ns_ - created_ns_) * 1e-9 : 0.0;
  if (last_stamp_ns_ == 0 || static_cast<double>(stamp_ns - last_stamp_ns_) * 1e-9 > config_.stale_s) {
    s.state = frames_ > 0 ? BackgroundState::kStale : BackgroundState::kLearning;
  } else {
    // Ready once it has learned for twice learn_s (a loaded model: since it began).
    s.state = s.age_s >= 2.0 * config_.learn_s ? BackgroundState::kReady : BackgroundState::kLearning;
  }
  return s;
}

std::string BackgroundModel::file_path(const std::string& dir) { return dir + "/background.bin"; }

bool BackgroundModel::save(const std::string& dir, std::string& error) const {
  if (dir.empty() || cells_.empty()) {
    error = dir.empty() ? "no state directory" : "the model is off";
    return false;
  }
  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.version = kFileVersion;
  h.cell_bytes = sizeof(Cell);
  h.rings = rings_;
  h.cols = cols_;
  h.height = mounting_.height;
  h.roll_deg = mounting_.roll_deg;
  h.pitch_deg = mounting_.pitch_deg;
  h.yaw_deg = mounting_.yaw_deg;
  h.frames = frames_;
  h.created_ns = created_ns_;
  h.saved_ns = last_stamp_ns_;
  const std::string path = file_path(dir);
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    error = tmp + ": " + std::strerror(errno);
    return false;
  }
  bool ok = std::fwrite(&h, sizeof(h), 1, f) == 1 && std::fwrite(cells_.data(), sizeof(Cell), cells_.size(), f) == cells_.size();
  return finish_atomic_write(f, ok, tmp, path, error);
}

bool BackgroundModel::load(const std::string& dir, std::string& message) {
  message.clear();
  if (dir.empty() || cells_.empty()) return false;
  const std::string path = file_path(dir);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    if (errno != ENOENT) message = path + ": " + std::strerror(errno);
    return false;
  }
  FileHeader h{};
  bool ok = std::fread(&h, sizeof(h), 1, f) == 1;
  if (!ok || std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0 || h.version != kFileVersion || h.cell_bytes != sizeof(Cell)) {
    message = path + ": not a background model of this version: discarded, relearning";
  } else if (!same_mounting(mounting_, h)) {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "the mounting changed (height %.3f m, roll %.2f, pitch %.2f, yaw %.2f deg in the model; %.3f m, "
                  "%.2f, %.2f, %.2f deg now): discarded, relearning",
                  h.height, h.roll_deg, h.pitch_deg, h.yaw_deg, mounting_.height, mounting_.roll_deg, mounting_.pitch_deg,
                  mounting_.yaw_deg);
    message = path + ": " + buf;
    ok = false;
  } else if (h.rings != rings_ || h.cols != cols_) {
    message = path + ": learned with " + std::to_string(h.rings) + " beams x " + std::to_string(h.cols) +
              " azimuth cells, configured " + std::to_string(rings_) + " x " + std::to_string(cols_) + ": discarded, relearning";
    ok = false;
  } else {
    ok = std::fread(cells_.data(), sizeof(Cell), cells_.size(), f) == cells_.size();
    if (!ok) message = path + ": truncated: discarded, relearning";
  }
  std::fclose(f);
  if (!ok || !message.empty()) {
    if (message.empty()) message = path + ": unreadable: discarded, relearning";
    reset();
    return false;
  }
  frames_ = h.frames;
  created_ns_ = h.created_ns;
  // The loaded cells are what was learned; a frame that finds its returns
  // in learned cells is ready at once.
  rebuild_thresholds();
  return true;
}

}  // namespace rt
