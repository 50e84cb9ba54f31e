// The shape every sensor family's decoder takes: bytes in, refusal reason or
// points of the frame under assembly out. Frame assembly is family specific
// (Ouster frames carry a frame id, spinning Velodyne/Hesai sensors are cut at
// an azimuth), so it lives with the decoder; the FrameSource glue on top of it
// is shared by all families and all packet sources.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/frame.hpp"
#include "core/ingest_types.hpp"

namespace rt {

class ScanDecoder {
 public:
  virtual ~ScanDecoder() = default;
  // Decodes one UDP payload. host_ns: host receive time of the packet [ns,
  // CLOCK_REALTIME or the capture's record time]. Returns a refusal reason when
  // the packet is not a valid packet of the configured format; nullopt when it
  // was accepted. Never throws, never reads outside [data, data + size).
  virtual std::optional<RefusalReason> feed(const std::uint8_t* data, std::size_t size, std::int64_t host_ns) noexcept = 0;
  // Moves a finished frame into `out` (swapping buffers, so no allocation once
  // warm). False when none is ready.
  virtual bool pop_frame(Frame& out) noexcept = 0;
  // End of stream: finish the frame under way (usually incomplete).
  virtual void flush() noexcept = 0;
  // Packets known lost so far (sequence / column gaps).
  virtual std::uint64_t packets_lost() const noexcept = 0;
  // Packets accepted but ignored by assembly (duplicates, late packets of a frame already published).
  virtual std::uint64_t packets_ignored() const noexcept = 0;
  virtual std::size_t max_points_per_frame() const noexcept = 0;
  // Bytes of frame buffers the decoder holds now. Right after construction
  // (what it preallocates) it is at most two frames of max_points_per_frame().
  virtual std::size_t memory_bytes() const noexcept = 0;
  virtual std::string describe() const = 0;
  // A host time [ns, the clock of feed()'s host_ns] before which the frame
  // under assembly (when none is, the next one) cannot be complete: the last
  // packet it took plus a lower bound of the part of the revolution still to
  // come at the sensor's pace; 0 when unknown. A live source need not receive
  // before then (UdpPacketStream::set_hold).
  virtual std::int64_t frame_due_host_ns() const noexcept { return 0; }
};

// Sensor clocks that are not synchronised (Ouster's internal oscillator,
// Velodyne's time past the hour without GPS) count from boot or the hour; only
// a stamp in a plausible UNIX-epoch range is used as the frame time.
inline bool plausible_epoch_ns(std::int64_t t) noexcept {
  constexpr std::int64_t kYear2000 = 946684800LL * 1000000000LL;
  constexpr std::int64_t kYear2100 = 4102444800LL * 1000000000LL;
  return t > kYear2000 && t < kYear2100;
}

// One frame under assembly and at most one finished frame waiting to be
// popped. Spinning sensors cut per channel: near the cut, a frame that has
// begun (pending) takes the points of the channels past the cut while the
// current one still takes the others; its points wait in a small buffer
// (`pending_points`, bounded like the frame) until promote().
class FrameAccumulator {
 public:
  explicit FrameAccumulator(std::size_t max_points = 0) { set_capacity(max_points); }

  // The frame buffer is sized (and its pages touched) here, once, so frame
  // assembly neither zero-fills nor page-faults while packets arrive. The
  // finished frame's buffer is not preallocated: it is the consumer's, which
  // pop() swaps in (a warm consumer's buffers already hold max_points).
  void set_capacity(std::size_t max_points, std::size_t pending_points = 0) {
    max_points_ = max_points;
    max_pending_ = pending_points;
    cur_.reserve(max_points);
    cur_.truncate(0);
    cur_.x.resize(max_points);
    cur_.y.resize(max_points);
    cur_.z.resize(max_points);
    cur_.intensity.resize(max_points);
    cur_.ring.resize(max_points);
    cur_.t_offset_ns.resize(max_points);
    next_.reserve(pending_points);
    reset();
  }

  // Back to the state after set_capacity(): no frame under assembly, begun or
  // waiting; the buffers are kept.
  void reset() noexcept {
    n_ = 0;
    bind();
    next_.clear();
    pending_ = false;
    next_id_ = 0;
    next_sensor_ns_ = next_host_ns_ = 0;
    has_ready_ = false;
    active_ = false;
    frame_id_ = 0;
    stamp_ns_ = 0;
    time_source_ = TimeSource::kHost;
    last_host_ns_ = 0;
  }

  // Bytes the buffers hold now (capacities): after set_capacity() one frame
  // of max_points and the pending buffer; while a finished frame waits to
  // be popped, its buffer too.
  std::size_t memory_bytes() const noexcept { return bytes_of(cur_) + bytes_of(next_) + bytes_of(ready_.points); }
  // Bytes of one frame of max_points points.
  static constexpr std::size_t kBytesPerPoint = 4 * sizeof(float) + sizeof(std::uint16_t) + sizeof(std::uint32_t);

  bool active() const noexcept { return active_; }
  std::uint32_t frame_id() const noexcept { return frame_id_; }
  std::size_t size() const noexcept { return n_; }

  // Starts a new frame (the previous one must have been finished).
  // Reserving here allocates only while the consumer's buffers are cold. The
  // buffer keeps its size: points are written by index over the old ones and
  // the columns grow (value-initialised) only past it, in chunks; finish()
  // cuts them to the points written.
  void start(std::uint32_t frame_id, std::int64_t sensor_ns, std::int64_t host_ns) noexcept {
    if (cur_.capacity() < max_points_) cur_.reserve(max_points_);
    if (cur_.size() > max_points_) cur_.truncate(max_points_);
    n_ = 0;
    bind();
    active_ = true;
    frame_id_ = frame_id;
    if (plausible_epoch_ns(sensor_ns)) {
      stamp_ns_ = sensor_ns;
      time_source_ = TimeSource::kSensor;
    } else {
      stamp_ns_ = host_ns;
      time_source_ = TimeSource::kHost;
    }
    last_host_ns_ = host_ns;
  }
  void touch(std::int64_t host_ns) noexcept { last_host_ns_ = host_ns; }
  std::int64_t stamp_ns() const noexcept { return stamp_ns_; }
  TimeSource time_source() const noexcept { return time_source_; }

  // Appends a point unless the frame is full (a malformed stream cannot make
  // the buffers grow beyond the preallocated bound): six index writes.
  void add(float x, float y, float z, float intensity, std::uint16_t ring, std::uint32_t t_ns) noexcept {
    if (n_ >= room_ && !grow()) return;
    const std::size_t i = n_++;
    px_[i] = x;
    py_[i] = y;
    pz_[i] = z;
    pi_[i] = intensity;
    pr_[i] = ring;
    pt_[i] = t_ns;
  }

  // For hot loops: the columns as raw pointers, written by index from n;
  // commit() takes the points written. writer() guarantees room for k points
  // from size() and fails (use add()) when the frame's bound leaves less.
  struct Writer {
    float *x, *y, *z, *intensity;
    std::uint16_t* ring;
    std::uint32_t* t_ns;
    std::size_t n;
  };
  bool writer(std::size_t k, Writer& w) noexcept {
    if (n_ + k > room_ && !grow_to(n_ + k)) return false;
    w = Writer{px_, py_, pz_, pi_, pr_, pt_, n_};
    return true;
  }
  void commit(const Writer& w) noexcept { n_ = w.n; }

  // Begins the next frame while the current one (if any) still takes points.
  void begin_next(std::uint32_t frame_id, std::int64_t sensor_ns, std::int64_t host_ns) noexcept {
    next_.clear();
    pending_ = true;
    next_id_ = frame_id;
    next_sensor_ns_ = sensor_ns;
    next_host_ns_ = host_ns;
  }
  bool pending() const noexcept { return pending_; }
  void add_next(float x, float y, float z, float intensity, std::uint16_t ring, std::uint32_t t_ns) noexcept {
    if (next_.size() >= max_pending_) return;
    next_.push_back(x, y, z, intensity, ring, t_ns);
  }
  // Finishes the current frame (if any; completeness as finish()) and makes
  // the begun one current, its points first.
  void promote(float completeness) noexcept {
    if (!pending_) return;
    finish(completeness);
    start(next_id_, next_sensor_ns_, next_host_ns_);
    const std::size_t n = std::min(next_.size(), max_points_);
    for (std::size_t i = 0; i < n; ++i) {
      add(next_.x[i], next_.y[i], next_.z[i], next_.intensity[i], next_.ring[i], next_.t_offset_ns[i]);
    }
    next_.clear();
    pending_ = false;
  }

  // Finishes the frame under way; completeness in [0, 1]. Replaces a finished
  // frame that nobody popped (the FrameSource pops after every packet).
  void finish(float completeness) noexcept {
    if (!active_) return;
    using std::swap;
    cur_.truncate(n_);
    swap(ready_.points, cur_);
    n_ = 0;
    bind();
    ready_.sensor_frame_id = frame_id_;
    ready_.stamp_ns = stamp_ns_;
    ready_.time_source = time_source_;
    ready_.completeness = completeness < 0.0F ? 0.0F : (completeness > 1.0F ? 1.0F : completeness);
    ready_.last_packet_host_ns = last_host_ns_;
    has_ready_ = true;
    active_ = false;
  }

  bool pop(Frame& out) noexcept {
    if (!has_ready_) return false;
    using std::swap;
    swap(out.points, ready_.points);
    out.sensor_frame_id = ready_.sensor_frame_id;
    out.stamp_ns = ready_.stamp_ns;
    out.time_source = ready_.time_source;
    out.completeness = ready_.completeness;
    out.last_packet_host_ns = ready_.last_packet_host_ns;
    has_ready_ = false;
    return true;
  }

 private:
  static constexpr std::size_t kGrowPoints = 512;
  static std::size_t bytes_of(const PointCloud& c) noexcept {
    return (c.x.capacity() + c.y.capacity() + c.z.capacity() + c.intensity.capacity()) * sizeof(float) +
           c.ring.capacity() * sizeof(std::uint16_t) + c.t_offset_ns.capacity() * sizeof(std::uint32_t);
  }
  // The column pointers and writable room of cur_ (its size).
  void bind() noexcept {
    room_ = cur_.size();
    px_ = cur_.x.data();
    py_ = cur_.y.data();
    pz_ = cur_.z.data();
    pi_ = cur_.intensity.data();
    pr_ = cur_.ring.data();
    pt_ = cur_.t_offset_ns.data();
  }
  // More room, within the reserved capacity (no allocation); false when full.
  // The columns grow by half their size (at least kGrowPoints), so a frame
  // zero-fills at most half its points again however it grows, and a small
  // frame does not zero-fill much more than itself.
  bool grow() noexcept { return grow_to(room_ + 1); }
  bool grow_to(std::size_t need) noexcept {
    if (need > max_points_) return false;
    const std::size_t n = std::min(max_points_, std::max(need, room_ + std::max(kGrowPoints, room_ / 2)));
    cur_.x.resize(n);
    cur_.y.resize(n);
    cur_.z.resize(n);
    cur_.intensity.resize(n);
    cur_.ring.resize(n);
    cur_.t_offset_ns.resize(n);
    bind();
    return true;
  }

  std::size_t max_points_ = 0;
  std::size_t n_ = 0, room_ = 0;
  float *px_ = nullptr, *py_ = nullptr, *pz_ = nullptr, *pi_ = nullptr;
  std::uint16_t* pr_ = nullptr;
  std::uint32_t* pt_ = nullptr;
  std::size_t max_pending_ = 0;
  PointCloud cur_, next_;
  Frame ready_;
  bool pending_ = false;
  std::uint32_t next_id_ = 0;
  std::int64_t next_sensor_ns_ = 0, next_host_ns_ = 0;
  bool has_ready_ = false;
  bool active_ = false;
  std::uint32_t frame_id_ = 0;
  std::int64_t stamp_ns_ = 0;
  TimeSource time_source_ = TimeSource::kHost;
  std::int64_t last_host_ns_ = 0;
};

}  // namespace rt
