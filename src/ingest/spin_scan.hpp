// What spinning sensors (Velodyne, Hesai) share in frame assembly: the frame
// cut at an azimuth, the azimuth field of view and range gates, completeness
// as the share of 1-deg azimuth bins fired, packet-loss estimates from the
// azimuth advance between packets, and the azimuth trig tables. Azimuths are
// in the packets' unit, 0.01 deg, in [0, 36000).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rt {

struct SpinOptions {
  double cut_azimuth_deg = 0.0;  // [deg] a frame ends where the firing azimuth crosses this
  double min_range_m = 0.0;      // [m]
  double max_range_m = 1000.0;   // [m]
  double fov_min_deg = 0.0;      // [deg] keep points whose azimuth lies in [min, max] (wrapping when min > max)
  double fov_max_deg = 360.0;    // [deg]
  // Velodyne: interpolate firing azimuths like the ROS velodyne driver and
  // nebula (step to the raw next block) instead of by the manual's timing.
  bool ros_compatible_azimuth = false;
};

class SpinScan {
 public:
  static constexpr int kFull = 36000;  // 360 deg in 0.01 deg
  // Into [0, 36000); the branches cover the per-firing cases without a division.
  static int wrap(int a) noexcept {
    if (a >= 0 && a < kFull) return a;
    if (a >= kFull && a < 2 * kFull) return a - kFull;
    if (a < 0 && a >= -kFull) return a + kFull;
    return ((a % kFull) + kFull) % kFull;
  }

  explicit SpinScan(const SpinOptions& o) {
    cut_ = wrap(static_cast<int>(std::lround(o.cut_azimuth_deg * 100.0)));
    fov_min_ = wrap(static_cast<int>(std::lround(o.fov_min_deg * 100.0)));
    fov_max_ = o.fov_max_deg >= 360.0 ? kFull : wrap(static_cast<int>(std::lround(o.fov_max_deg * 100.0)));
    min_r_ = static_cast<float>(o.min_range_m);
    max_r_ = static_cast<float>(o.max_range_m);
    for (int b = 0; b < 360; ++b) fov_bins_ += in_fov(b * 100 + 50) ? 1 : 0;
    cos_.resize(kFull);
    sin_.resize(kFull);
    for (int i = 0; i < kFull; ++i) {
      const double a = i * 3.14159265358979323846 / 18000.0;
      cos_[static_cast<std::size_t>(i)] = static_cast<float>(std::cos(a));
      sin_[static_cast<std::size_t>(i)] = static_cast<float>(std::sin(a));
    }
  }

  bool in_fov(int a) const noexcept {
    return fov_min_ <= fov_max_ ? (a >= fov_min_ && a <= fov_max_) : (a >= fov_min_ || a <= fov_max_);
  }
  bool in_range(float r) const noexcept { return r >= min_r_ && r <= max_r_; }
  float cos(int a) const noexcept { return cos_[static_cast<std::size_t>(a)]; }
  float sin(int a) const noexcept { return sin_[static_cast<std::size_t>(a)]; }

  // The first azimuth of a packet: counts packets lost in a gap of the
  // azimuth advance (gaps of 90 deg or more are a field-of-view gap or a
  // restart). A late packet that falls into the last gap takes one back, so
  // small reordering is not counted as loss.
  void packet(int first_azimuth) noexcept {
    if (prev_packet_az_ >= 0) {
      const int adv = wrap(first_azimuth - prev_packet_az_);
      if (adv >= kFull / 2) {
        const int into_gap = wrap(first_azimuth - gap_from_);
        if (gap_open_ > 0 && into_gap > 0 && into_gap < wrap(gap_to_ - gap_from_)) {
          --gap_open_;
          --lost_;
          return;  // late: the stream's position stays where it was
        }
      } else if (span_ > 0 && adv > span_ * 3 / 2 && adv < 9000) {
        const auto n = static_cast<std::uint64_t>(std::lround(static_cast<double>(adv) / span_)) - 1;
        lost_ += n;
        gap_open_ = n;
        gap_from_ = prev_packet_az_;
        gap_to_ = first_azimuth;
      }
      if (adv > 0 && (span_ == 0 || adv <= span_ * 3 / 2)) span_ = adv;
    }
    prev_packet_az_ = first_azimuth;
  }

  // The frame cut per channel. A channel's corrected azimuth is the firing
  // azimuth plus its offset (Hesai: the angle-correction azimuth; Velodyne:
  // minus rot_correction); a frame holds every channel's own revolution of
  // corrected azimuths from the cut, as a channel's points near the cut come
  // from firings on both sides of it. With offsets in [min_off, max_off] a
  // frame begins when the firing azimuth + max_off crosses the cut (the first
  // channel) and the one before ends when the firing azimuth + min_off does
  // (the last channel); in between, a point goes by its corrected azimuth.
  void set_channel_offsets(int min_off, int max_off) noexcept {
    // One unit of margin each way for the rounding of interpolated azimuths.
    min_off_ = min_off < max_off ? min_off - 1 : min_off;
    max_off_ = min_off < max_off ? max_off + 1 : max_off;
  }
  int channel_offset_span() const noexcept { return max_off_ - min_off_; }
  struct Step {
    bool finish_pending = false;  // a frame begun earlier ends now, before `begin` (a gap or restart)
    bool begin = false;           // the next frame begins: its points go to in_next() until `finish`
    bool finish = false;          // the current frame ends; the begun one becomes current
  };
  // A firing at azimuth a (before the channel offsets).
  Step advance(int a) noexcept {
    Step s;
    if (lead_.cuts(wrap(a + max_off_ - cut_))) {
      s.finish_pending = pending_;
      s.begin = true;
      pending_ = true;
    }
    if (trail_.cuts(wrap(a + min_off_ - cut_)) && pending_) {
      s.finish = true;
      pending_ = false;
    }
    return s;
  }
  // A point at corrected azimuth a belongs to the frame that has begun.
  bool in_next(int a) const noexcept { return pending_ && wrap(a - cut_) < kFull / 2; }
  // The begun frame becomes current: its completeness bins with it.
  void promote_bins() noexcept {
    bins_ = next_bins_;
    next_bins_.fill(0);
  }

  // Completeness bins, marked per firing at its corrected azimuth, for the
  // frame the firing belongs to.
  void mark(int a, bool next = false) noexcept {
    if (in_fov(a)) (next ? next_bins_ : bins_)[static_cast<std::size_t>(a / 100)] = 1;
  }

  // Share of the field of view's 1-deg bins fired in the current frame.
  float completeness() const noexcept {
    int marked = 0;
    for (auto b : bins_) marked += b;
    return fov_bins_ > 0 ? static_cast<float>(marked) / static_cast<float>(fov_bins_) : 1.0F;
  }
  std::uint64_t lost() const noexcept { return lost_; }

 private:
  int cut_ = 0, fov_min_ = 0, fov_max_ = kFull;
  float min_r_ = 0.0F, max_r_ = 1000.0F;
  std::vector<float> cos_, sin_;
  std::array<std::uint8_t, 360> bins_{}, next_bins_{};
  int fov_bins_ = 0;
  // Phase after the cut of the first and last channel to cross it: a cut
  // where the phase drops by more than 90 deg; a step back across the cut
  // right after it (the repeated azimuth of a dual-return block) stays after
  // the cut without re-arming it.
  struct PhaseTracker {
    int prev = -1;
    bool cuts(int phase) noexcept {
      const bool cut = prev < 0 || phase < prev - 9000;
      if (!(phase > prev + 27000)) prev = phase;
      return cut;
    }
  };
  PhaseTracker lead_, trail_;
  int min_off_ = 0, max_off_ = 0;
  bool pending_ = false;
  int prev_packet_az_ = -1, span_ = 0;
  std::uint64_t gap_open_ = 0;  // packets of the last gap not yet seen late
  int gap_from_ = 0, gap_to_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace rt
