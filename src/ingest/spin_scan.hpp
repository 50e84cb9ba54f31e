// What spinning sensors (Velodyne, Hesai) share in frame assembly: the frame
// cut at an azimuth, the azimuth field of view and range gates, completeness
// as the share of 1-deg azimuth bins fired, packet-loss estimates from the
// azimuth advance between packets, and the azimuth trig tables. Azimuths are
// in the packets' unit, 0.01 deg, in [0, 36000).
#pragma once

#include <algorithm>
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

  // The same for a in [-36000, 72000) (a firing azimuth plus a channel offset
  // or an interpolation step), without branches.
  static int wrap_near(int a) noexcept {
    a += a < 0 ? kFull : 0;
    a -= a >= kFull ? kFull : 0;
    return a;
  }

  // floor(v + 0.5) (lround's rounding of halves upward) for |v| < 2^22, in
  // float arithmetic only, so that loops over arrays vectorise: adding and
  // subtracting 1.5 * 2^23 rounds to the nearest integer (ties to even); a
  // tie that went down (v - r is exactly 0.5) goes up.
  static int round_half_up(float v) noexcept {
    constexpr float kMagic = 12582912.0F;
    const float r = (v + kMagic) - kMagic;
    return static_cast<int>(r) + (v - r == 0.5F ? 1 : 0);
  }

  explicit SpinScan(const SpinOptions& o) {
    set_gates(o);
    trig_.resize(kFull);
    for (int i = 0; i < kFull; ++i) {
      const double a = i * 3.14159265358979323846 / 18000.0;
      trig_[static_cast<std::size_t>(i)] = {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))};
    }
  }

  // A new stream with options o: the state of a scan just constructed with
  // them, the trig table and the channel offsets kept (no allocation).
  void restart(const SpinOptions& o) noexcept {
    set_gates(o);
    bins_.fill(0);
    next_bins_.fill(0);
    lead_ = {};
    trail_ = {};
    pending_ = false;
    prev_packet_az_ = -1;
    span_ = 0;
    gap_open_ = 0;
    gap_from_ = gap_to_ = 0;
    lost_ = 0;
    last_end_ns_ = period_ns_ = last_host_ns_ = 0;
    dt_ns_ = {};
  }

 private:
  void set_gates(const SpinOptions& o) noexcept {
    cut_ = wrap(static_cast<int>(std::lround(o.cut_azimuth_deg * 100.0)));
    fov_min_ = wrap(static_cast<int>(std::lround(o.fov_min_deg * 100.0)));
    fov_max_ = o.fov_max_deg >= 360.0 ? kFull : wrap(static_cast<int>(std::lround(o.fov_max_deg * 100.0)));
    min_r_ = static_cast<float>(o.min_range_m);
    max_r_ = static_cast<float>(o.max_range_m);
    // The field of view as one unsigned range test: [min, max], or outside
    // the gap (max, min) when it wraps.
    if (fov_min_ <= fov_max_) {
      fov_lo_ = fov_min_;
      fov_len_ = static_cast<unsigned>(fov_max_ - fov_min_ + 1);
      fov_out_ = 0;
    } else {
      fov_lo_ = fov_max_ + 1;
      fov_len_ = static_cast<unsigned>(fov_min_ - fov_max_ - 1);
      fov_out_ = 1;
    }
    fov_bins_ = 0;
    for (int b = 0; b < 360; ++b) fov_bins_ += in_fov(b * 100 + 50) ? 1 : 0;
  }

 public:
  // 1 when a in [0, 36000) lies in the field of view: an int throughout, so
  // that loops over arrays of azimuths vectorise at the width of an int.
  static int fov_test(int a, int lo, unsigned len, int out) noexcept {
    return (static_cast<unsigned>(a - lo) < len ? 1 : 0) ^ out;
  }
  // a in [0, 36000) lies in [fov_min, fov_max] (wrapping when min > max).
  bool in_fov(int a) const noexcept { return fov_test(a, fov_lo_, fov_len_, fov_out_) != 0; }
  bool in_range(float r) const noexcept { return r >= min_r_ && r <= max_r_; }
  // cos and sin of azimuth a side by side: one cache line per lookup.
  struct CosSin {
    float c, s;
  };
  const CosSin& trig(int a) const noexcept { return trig_[static_cast<std::size_t>(a)]; }
  float cos(int a) const noexcept { return trig_[static_cast<std::size_t>(a)].c; }
  float sin(int a) const noexcept { return trig_[static_cast<std::size_t>(a)].s; }

  // The first azimuth of a packet: counts packets lost in a gap of the
  // azimuth advance (gaps of 90 deg or more are a field-of-view gap or a
  // restart). A late packet that falls into the last gap takes one back, so
  // small reordering is not counted as loss.
  void packet(int first_azimuth, std::int64_t host_ns) noexcept {
    last_host_ns_ = host_ns;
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
  // The firings of one block, azimuths a0 <= ... <= a1 (unwrapped, less than
  // 90 deg apart): when none of them can cut, the trackers are left as
  // advance() on each would leave them and true; otherwise nothing changes
  // (false: advance() each firing).
  bool advance_quiet(int a0, int a1) noexcept {
    const int l0 = wrap(a0 + max_off_ - cut_), l1 = wrap(a1 + max_off_ - cut_);
    const int t0 = wrap(a0 + min_off_ - cut_), t1 = wrap(a1 + min_off_ - cut_);
    if (!lead_.quiet(l0, l1) || !trail_.quiet(t0, t1)) return false;
    lead_.prev = l1;
    trail_.prev = t1;
    return true;
  }
  // A point at corrected azimuth a belongs to the frame that has begun.
  bool in_next(int a) const noexcept { return pending_ && wrap(a - cut_) < kFull / 2; }
  // A frame has begun (near the cut): points go by in_next(). Otherwise every
  // point belongs to the current frame.
  bool pending() const noexcept { return pending_; }
  // The begun frame becomes current: its completeness bins with it.
  void promote_bins() noexcept {
    bins_ = next_bins_;
    next_bins_.fill(0);
  }

  // What a hot loop needs of the current frame, by value: the gates, the
  // trig table and the current frame's completeness bins as raw pointers.
  // Held in locals they stay in registers, while every byte written to the
  // bins through a member could alias any other member and reload it.
  struct Hot {
    const CosSin* trig;
    std::uint8_t* bins;
    int fov_lo;
    unsigned fov_len;
    int fov_out;
    float min_r, max_r;
    bool in_fov(int a) const noexcept { return fov_test(a, fov_lo, fov_len, fov_out) != 0; }
    bool in_range(float r) const noexcept { return (r >= min_r) & (r <= max_r); }
    void mark(int a) const noexcept {
      if (in_fov(a)) bins[static_cast<unsigned>(a) / 100U] = 1;
    }
    // The bin mark() marks for a: outside the field of view kNoBin, which counts for nothing.
    // (a / 100 as (a + 0.5) * 0.01 in float, exact for a in [0, 36000): vectorises.)
    int bin(int a) const noexcept {
      const int b = static_cast<int>((static_cast<float>(a) + 0.5F) * 0.01F);
      return fov_test(a, fov_lo, fov_len, fov_out) != 0 ? b : kNoBin;
    }
  };
  // Valid until the next promote_bins().
  Hot hot() noexcept { return Hot{trig_.data(), bins_.data(), fov_lo_, fov_len_, fov_out_, min_r_, max_r_}; }

  static constexpr int kNoBin = 360;
  // mark() by a bin from Hot::bin().
  void mark_bin(int bin, bool next) noexcept { (next ? next_bins_ : bins_)[static_cast<std::size_t>(bin)] = 1; }

  // Completeness bins, marked per firing at its corrected azimuth, for the
  // frame the firing belongs to.
  void mark(int a, bool next = false) noexcept {
    if (in_fov(a)) (next ? next_bins_ : bins_)[static_cast<unsigned>(a) / 100U] = 1;
  }

  // The revolution period from the host times of successive regular frame
  // ends (the last channel's cut), for frame_due_host_ns(): the median of the last
  // three plausible intervals (the shorter of the first two), so that one
  // short revolution (a replay's loop, a frame ended late and the next one
  // early) does not count. The interval across a frame cut short (a gap, a
  // restart) is not one.
  void frame_end(std::int64_t host_ns) noexcept {
    const std::int64_t dt = last_end_ns_ > 0 ? host_ns - last_end_ns_ : 0;
    last_end_ns_ = host_ns;
    if (dt < kMinPeriodNs || dt > kMaxPeriodNs) return;
    dt_ns_[2] = dt_ns_[1];
    dt_ns_[1] = dt_ns_[0];
    dt_ns_[0] = dt;
    if (dt_ns_[2] > 0) {
      period_ns_ = std::max(std::min(dt_ns_[0], dt_ns_[1]), std::min(std::max(dt_ns_[0], dt_ns_[1]), dt_ns_[2]));
    } else if (dt_ns_[1] > 0) {
      period_ns_ = std::min(dt_ns_[0], dt_ns_[1]);
    }
  }
  void frame_cut_short() noexcept { last_end_ns_ = 0; }
  // The last packet's host time plus a lower bound of the time until the
  // current frame ends (its last channel crosses the cut) [ns]: 90 % of the
  // revolution still to go at the period above; 0 while unknown.
  std::int64_t frame_due_host_ns() const noexcept {
    if (period_ns_ <= 0 || trail_.prev < 0) return 0;
    const std::int64_t to_go = kFull - trail_.prev;  // (0, 36000]
    return last_host_ns_ + period_ns_ / 10 * 9 / kFull * to_go;
  }

  // Share of the field of view's 1-deg bins fired in the current frame.
  float completeness() const noexcept {
    int marked = 0;
    for (int b = 0; b < 360; ++b) marked += bins_[static_cast<std::size_t>(b)];
    return fov_bins_ > 0 ? static_cast<float>(marked) / static_cast<float>(fov_bins_) : 1.0F;
  }
  std::uint64_t lost() const noexcept { return lost_; }

 private:
  int cut_ = 0, fov_min_ = 0, fov_max_ = kFull;
  int fov_lo_ = 0;
  unsigned fov_len_ = kFull + 1;
  int fov_out_ = 0;
  float min_r_ = 0.0F, max_r_ = 1000.0F;
  std::vector<CosSin> trig_;
  // 360 1-deg bins and one (kNoBin) for azimuths outside the field of view.
  std::array<std::uint8_t, 361> bins_{}, next_bins_{};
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
    // cuts() on phases rising from p0 to p1 (no wrap between) would not cut
    // and would end with prev = p1.
    bool quiet(int p0, int p1) const noexcept {
      return prev >= 0 && p1 >= p0 && p0 >= prev - 9000 && p0 <= prev + 27000 && p1 - p0 <= 9000;
    }
  };
  PhaseTracker lead_, trail_;
  int min_off_ = 0, max_off_ = 0;
  bool pending_ = false;
  int prev_packet_az_ = -1, span_ = 0;
  std::uint64_t gap_open_ = 0;  // packets of the last gap not yet seen late
  int gap_from_ = 0, gap_to_ = 0;
  std::uint64_t lost_ = 0;
  // Revolution period (frame_end()): 20-300 ms covers 200-3000 rpm.
  static constexpr std::int64_t kMinPeriodNs = 20000000, kMaxPeriodNs = 300000000;
  std::int64_t last_end_ns_ = 0, period_ns_ = 0;
  std::int64_t last_host_ns_ = 0;        // host time of the last packet (packet())
  std::array<std::int64_t, 3> dt_ns_{};  // the last three intervals, newest first
};

}  // namespace rt
