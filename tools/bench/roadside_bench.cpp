// roadside-bench (issue 5): the real stages in process over simulated frames.
//
// For each scenario the frames are rendered by the simulator, encoded as
// Ouster packets and decoded by the daemon's decoder and frame assembly once
// (bench_scenarios.cpp), then replayed from memory on one thread through
//   Preprocessor::process -> Tracker::step (detect + track) ->
//   Georeferencer::apply -> DdsPublisher::publish_objects (a real Cyclone write),
// timing each stage and end to end from the frame's last packet (stamped with
// CLOCK_REALTIME when the frame is handed in) to the DDS write returning.
// Heap allocations are counted by the hook of alloc_counter.cpp, on this
// thread, during the measured loop after the warm-up.
//
// Side by side, on the same frames: the project's voxel grid + clustering +
// box fit against the PCL reference chain (pcl_reference.hpp), with the ratio
// and an agreement check of clusters and boxes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "record/jsonl.hpp"
#include "record/jsonl_writer.hpp"
#include "traffic_bench.hpp"
#include "alloc_counter.hpp"
#include "app/cli.hpp"
#include "bench_scenarios.hpp"
#include "config/config_loader.hpp"
#include "dds/dds_publisher.hpp"
#include "dds/dds_subscriber.hpp"
#include "detect/detector.hpp"
#include "geo/georeferencer.hpp"
#include "pcl_reference.hpp"
#include "preprocess/preprocessor.hpp"
#include "preprocess/voxel_grid.hpp"
#include "track/tracker.hpp"

namespace {

using rt::bench::FrameStore;
using rt::bench::ScenarioDef;
using Json = nlohmann::json;

std::int64_t realtime_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Nearest-rank percentile of a copy.
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  // The epsilon keeps 99.9 % of 1000 samples at rank 999 (0.999 * 1000 rounds up to 999.0000000000001).
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()) - 1e-9);
  const auto k = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(v.size()))) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double median(std::vector<double> v) { return percentile(std::move(v), 50.0); }

struct Summary {
  double p50 = 0, p95 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

Summary summarise(const std::vector<double>& v) {
  Summary s;
  if (v.empty()) return s;
  s.p50 = percentile(v, 50);
  s.p95 = percentile(v, 95);
  s.p99 = percentile(v, 99);
  s.p999 = percentile(v, 99.9);
  s.max = *std::max_element(v.begin(), v.end());
  double sum = 0;
  for (const double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

// Field-wise median over the repeats.
Summary median_of(const std::vector<Summary>& runs) {
  auto field = [&](double Summary::*f) {
    std::vector<double> v;
    for (const Summary& s : runs) v.push_back(s.*f);
    return median(v);
  };
  return {field(&Summary::p50),  field(&Summary::p95), field(&Summary::p99),
          field(&Summary::p999), field(&Summary::max), field(&Summary::mean)};
}

Json to_json(const Summary& s) {
  return {{"p50", s.p50}, {"p95", s.p95}, {"p99", s.p99}, {"p99_9", s.p999}, {"max", s.max}, {"mean", s.mean}};
}

std::uint64_t proc_status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line)) {
    if (line.rfind(k, 0) == 0) return std::stoull(line.substr(k.size()));
  }
  return 0;
}

// Resets VmHWM to the current RSS (Linux clear_refs, value 5), so each scenario's peak is its own.
void reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
}

constexpr std::size_t kStages = 4;
const char* const kStageNames[kStages] = {"preprocess", "track", "georef", "publish"};

struct RunResult {
  std::array<Summary, kStages> stage;
  Summary e2e;
  double fps = 0;
  double allocs_per_frame = 0;
  std::array<double, kStages> stage_allocs{};
  double process_allocs_per_frame = 0;    // every thread (Cyclone's included)
  std::uint64_t dds_fallback_writes = 0;  // measured writes that took plain dds_write (serdata pool off or all held)
  double points_in = 0, points_object = 0, clusters = 0, detections = 0, tracks = 0;
  std::uint64_t digest = 0;  // of every frame's outputs (warm-up included), with --digest
};

struct Options {
  int frames = 1000;
  int warmup = 50;
  int repeat = 3;
  int distinct = 0;
  double store_mb = 200.0;
  int pcl_frames = 30;
  int domain = 79;
  bool subscriber = false;
  bool digest = false;
  // The JSON-lines recording in the publish stage: as the daemon records
  // (a writer thread), or formatted and written inline (--jsonl-inline).
  std::string jsonl;
  bool jsonl_inline = false;
};

// FNV-1a over bytes: a digest of the stages' outputs, to show that a faster
// build computes the same points, clusters and tracks (--digest).
struct Digest {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) noexcept {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  template <class T> void vec(const std::vector<T>& v) noexcept { bytes(v.data(), v.size() * sizeof(T)); }
  template <class T> void val(const T& v) noexcept { bytes(&v, sizeof(T)); }
};

void digest_outputs(Digest& d, const rt::PointCloud& base, const rt::ObjectList& list) noexcept {
  d.val(base.size());
  d.vec(base.x);
  d.vec(base.y);
  d.vec(base.z);
  d.vec(base.intensity);
  d.vec(base.ring);
  d.vec(base.t_offset_ns);
  d.val(list.objects.size());
  for (const rt::TrackedObject& o : list.objects) {
    d.val(o.id);
    d.val(o.state);
    d.val(o.covariance);
    d.val(o.z);
    d.val(o.dims);
    d.val(o.dims_std);
    d.val(o.existence);
    d.val(o.class_probs);
    d.val(o.class_smoothed);
    d.val(o.object_class);
    d.val(o.num_points);
    d.val(o.age_frames);
  }
}

std::size_t copy_frame(const rt::Frame& src, rt::Frame& dst) noexcept {
  // assign() into reserved columns: no allocation once dst is warm.
  dst.points.x.assign(src.points.x.begin(), src.points.x.end());
  dst.points.y.assign(src.points.y.begin(), src.points.y.end());
  dst.points.z.assign(src.points.z.begin(), src.points.z.end());
  dst.points.intensity.assign(src.points.intensity.begin(), src.points.intensity.end());
  dst.points.ring.assign(src.points.ring.begin(), src.points.ring.end());
  dst.points.t_offset_ns.assign(src.points.t_offset_ns.begin(), src.points.t_offset_ns.end());
  dst.time_source = src.time_source;
  dst.completeness = src.completeness;
  return dst.points.size();
}

// Not inlined: tools/profile.sh switches callgrind's collection on by this name.
[[gnu::noinline]] RunResult run_stages(const rt::DaemonConfig& config, const FrameStore& store, const Options& opt,
                                       rt::DdsPublisher& pub) {
  const std::size_t max_points = std::max<std::size_t>(store.max_points, 1024);
  rt::Preprocessor pre(config.mounting, config.preprocess, max_points);
  rt::Tracker tracker(config.detection, config.tracking, max_points, rt::view_limits(config));
  rt::Georeferencer geo(config.georef);
  rt::Frame work;
  work.points.reserve(max_points);
  rt::PointCloud base;
  base.reserve(max_points);
  rt::ObjectList list;
  rt::PreprocessStats pstats;
  rt::TrackerStats tstats;

  const std::size_t k = store.frames.size();
  const std::int64_t t0_stamp = store.frames.front().stamp_ns;
  const int total = opt.warmup + opt.frames;
  std::array<std::vector<double>, kStages> stage_ms;
  for (auto& v : stage_ms) v.reserve(static_cast<std::size_t>(opt.frames));
  std::vector<double> e2e;
  e2e.reserve(static_cast<std::size_t>(opt.frames));
  RunResult r;
  std::uint64_t allocs = 0, proc_allocs = 0;
  std::array<std::uint64_t, kStages> st_allocs{};
  double sum_in = 0, sum_obj = 0, sum_cl = 0, sum_det = 0, sum_tr = 0;
  std::chrono::steady_clock::time_point loop_start;
  Digest dig;
  std::uint64_t fallbacks_at_start = 0;
  std::unique_ptr<rt::JsonlWriterThread> writer;
  std::unique_ptr<rt::JsonlRecorder> inline_recorder;
  if (!opt.jsonl.empty() && opt.jsonl_inline) inline_recorder = std::make_unique<rt::JsonlRecorder>(opt.jsonl);
  else if (!opt.jsonl.empty())
    writer = std::make_unique<rt::JsonlWriterThread>(opt.jsonl, "roadside-bench", 16,
                                                     static_cast<std::size_t>(config.tracking.max_tracks));
  for (int j = 0; j < total; ++j) {
    const bool measured = j >= opt.warmup;
    if (j == opt.warmup) {
      loop_start = std::chrono::steady_clock::now();
      fallbacks_at_start = pub.objects_fallback_writes();
    }
    const rt::Frame& src = store.frames[static_cast<std::size_t>(j) % k];
    copy_frame(src, work);
    // Replayed loops keep sensor time going forward (the tracker sees a continuous stream).
    work.seq = static_cast<std::uint64_t>(j);
    work.stamp_ns = t0_stamp + static_cast<std::int64_t>(j) * store.period_ns;
    work.last_packet_host_ns = realtime_now_ns();
    const std::uint64_t a0 = rt::bench::thread_allocations();
    const std::uint64_t p0 = rt::bench::process_allocations();
    const auto c0 = std::chrono::steady_clock::now();
    pre.process(work.points, base, pstats);
    const auto c1 = std::chrono::steady_clock::now();
    const std::uint64_t a1 = rt::bench::thread_allocations();
    tracker.step(base, work.stamp_ns, list, tstats);
    const auto c2 = std::chrono::steady_clock::now();
    const std::uint64_t a2 = rt::bench::thread_allocations();
    geo.apply(list);
    const auto c3 = std::chrono::steady_clock::now();
    const std::uint64_t a3 = rt::bench::thread_allocations();
    list.frame_seq = work.seq;
    list.sensor_stamp_ns = work.stamp_ns;
    const std::int64_t publish_ns = realtime_now_ns();
    const double latency_ms = static_cast<double>(publish_ns - work.last_packet_host_ns) * 1e-6;
    pub.publish_objects(list, publish_ns, latency_ms);
    if (writer) writer->submit(list, latency_ms);
    if (inline_recorder) inline_recorder->write(list, "roadside-bench", latency_ms);
    const std::int64_t done_ns = realtime_now_ns();
    const auto c4 = std::chrono::steady_clock::now();
    const std::uint64_t a4 = rt::bench::thread_allocations();
    if (opt.digest) digest_outputs(dig, base, list);
    if (!measured) continue;
    stage_ms[0].push_back(ms_between(c0, c1));
    stage_ms[1].push_back(ms_between(c1, c2));
    stage_ms[2].push_back(ms_between(c2, c3));
    stage_ms[3].push_back(ms_between(c3, c4));
    e2e.push_back(static_cast<double>(done_ns - work.last_packet_host_ns) * 1e-6);
    allocs += a4 - a0;
    proc_allocs += rt::bench::process_allocations() - p0;
    st_allocs[0] += a1 - a0;
    st_allocs[1] += a2 - a1;
    st_allocs[2] += a3 - a2;
    st_allocs[3] += a4 - a3;
    sum_in += pstats.input;
    sum_obj += pstats.after_voxel;
    sum_cl += tstats.clusters;
    sum_det += tstats.detections;
    sum_tr += static_cast<double>(list.objects.size());
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  const auto n = static_cast<double>(opt.frames);
  for (std::size_t s = 0; s < kStages; ++s) {
    r.stage[s] = summarise(stage_ms[s]);
    r.stage_allocs[s] = static_cast<double>(st_allocs[s]) / n;
  }
  if (writer) {
    writer->drain();
    std::fprintf(stderr, "recording on a writer thread: %llu lines written, the publish stage waited for the writer %llu times\n",
                 static_cast<unsigned long long>(writer->lines()), static_cast<unsigned long long>(writer->waits()));
  }
  r.e2e = summarise(e2e);
  r.fps = n / wall_s;
  r.allocs_per_frame = static_cast<double>(allocs) / n;
  r.process_allocs_per_frame = static_cast<double>(proc_allocs) / n;
  r.dds_fallback_writes = pub.objects_fallback_writes() - fallbacks_at_start;
  r.points_in = sum_in / n;
  r.points_object = sum_obj / n;
  r.clusters = sum_cl / n;
  r.detections = sum_det / n;
  r.tracks = sum_tr / n;
  r.digest = dig.h;
  return r;
}

// --- the PCL reference chain, side by side -----------------------------------

struct Comparison {
  int frames = 0;
  double ours_ms = 0, ours_voxel_ms = 0, ours_cluster_fit_ms = 0;
  double pcl_ms = 0, pcl_voxel_ms = 0, pcl_cluster_ms = 0, pcl_fit_ms = 0;
  double input_points = 0;
  std::uint64_t pcl_clusters = 0, our_clusters = 0, matched = 0, same_count = 0, our_huge = 0;
  std::uint64_t boxes = 0, boxes_ok = 0, cylinders = 0, cylinders_ok = 0;
  double worst_centre = 0, worst_dim = 0;
};

// Tolerances of the agreement check.
constexpr double kMatchRadius = 0.2;  // [m] cluster centroids matched within this distance
constexpr double kCentreTol = 0.1;    // [m] L-shape box centres
constexpr double kDimTol = 0.1;       // [m] sorted extents (l, w)
constexpr double kCylinderTol = 0.2;  // [m] our cylinder centre against PCL's box centre

Comparison compare_with_pcl(const rt::DaemonConfig& config, const FrameStore& store, int frames) {
  Comparison c;
  if (frames <= 0) return c;
  const std::size_t max_points = std::max<std::size_t>(store.max_points, 1024);
  // The same preprocessing as ours, without the 0.1 m voxel grid: the
  // smallest leaf the config allows (0.01 m) merges only coincident returns.
  rt::PreprocessConfig pc = config.preprocess;
  pc.voxel_leaf = 0.01;
  rt::Preprocessor pre(config.mounting, pc, max_points);
  rt::VoxelGrid voxel;
  voxel.reserve(max_points);
  rt::Detector detector(config.detection, max_points, static_cast<std::size_t>(config.tracking.max_tracks) * 4);
  rt::bench::ReferenceParams rp;
  rp.leaf = config.preprocess.voxel_leaf;
  rp.tolerance = config.detection.cluster_tolerance;
  rp.z_weight = config.detection.cluster_z_weight;
  rp.min_points = config.detection.min_cluster_points;
  rp.max_points = config.detection.max_cluster_points;
  rp.step_deg = config.detection.lshape_step_deg;
  rp.d0 = config.detection.closeness_d0;
  rt::bench::PclReference pcl(rp);

  rt::PointCloud in, vox;
  in.reserve(max_points);
  vox.reserve(max_points);
  std::vector<std::uint32_t> idx;
  idx.reserve(max_points);
  std::vector<rt::Detection> dets;
  std::vector<rt::bench::ReferenceBox> ref;
  const std::vector<rt::TrackHint> no_hints;
  std::vector<double> ours, ours_v, ours_cf, theirs, theirs_v, theirs_c, theirs_f, npts;
  std::vector<double> ocx, ocy;
  std::vector<char> taken;
  rt::PreprocessStats ps;
  rt::DetectorStats ds;
  const std::size_t k = store.frames.size();
  const auto n = static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(frames), k));
  for (std::size_t f = 0; f < n; ++f) {
    const rt::Frame& fr = store.frames[f * k / n];
    pre.process(fr.points, in, ps);
    idx.resize(in.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(i);
    // Ours: voxel grid, then clustering and box fit (the detector without track hints).
    vox.clear();
    const auto t0 = std::chrono::steady_clock::now();
    voxel.filter(in, idx, config.preprocess.voxel_leaf, vox);
    const auto t1 = std::chrono::steady_clock::now();
    detector.detect(vox, no_hints, dets, ds);
    const auto t2 = std::chrono::steady_clock::now();
    rt::bench::ReferenceTimes rt_times;
    pcl.run(in, ref, rt_times);
    ours_v.push_back(ms_between(t0, t1));
    ours_cf.push_back(ms_between(t1, t2));
    ours.push_back(ms_between(t0, t2));
    theirs_v.push_back(rt_times.voxel_ms);
    theirs_c.push_back(rt_times.cluster_ms);
    theirs_f.push_back(rt_times.fit_ms);
    theirs.push_back(rt_times.total());
    npts.push_back(static_cast<double>(in.size()));

    // Agreement: match clusters by centroid, then compare sizes and boxes.
    const auto& cl = detector.clusterer().clusters();
    const auto& ci = detector.clusterer().indices();
    ocx.assign(cl.size(), 0.0);
    ocy.assign(cl.size(), 0.0);
    for (std::size_t q = 0; q < cl.size(); ++q) {
      for (std::uint32_t m = cl[q].begin; m < cl[q].end; ++m) {
        ocx[q] += vox.x[ci[m]];
        ocy[q] += vox.y[ci[m]];
      }
      ocx[q] /= cl[q].size();
      ocy[q] /= cl[q].size();
      if (cl[q].size() > static_cast<std::uint32_t>(rp.max_points)) ++c.our_huge;
    }
    const bool boxes_aligned = dets.size() == cl.size();
    taken.assign(cl.size(), 0);
    c.pcl_clusters += ref.size();
    c.our_clusters += cl.size();
    for (const auto& b : ref) {
      double best = kMatchRadius;
      std::size_t arg = cl.size();
      for (std::size_t q = 0; q < cl.size(); ++q) {
        const double d = std::hypot(ocx[q] - b.cx, ocy[q] - b.cy);
        if (taken[q] == 0 && d <= best) {
          best = d;
          arg = q;
        }
      }
      if (arg == cl.size()) continue;
      taken[arg] = 1;
      ++c.matched;
      if (cl[arg].size() == b.points) ++c.same_count;
      if (!boxes_aligned) continue;
      const rt::Detection& d = dets[arg];
      const double dc = std::hypot(d.box.x - b.x, d.box.y - b.y);
      if (d.cylinder) {
        ++c.cylinders;
        if (dc <= kCylinderTol) ++c.cylinders_ok;
        continue;
      }
      ++c.boxes;
      const double ol = std::max(d.box.l, d.box.w), ow = std::min(d.box.l, d.box.w);
      const double pl = std::max(b.l, b.w), pw = std::min(b.l, b.w);
      const double dd = std::max(std::abs(ol - pl), std::abs(ow - pw));
      c.worst_centre = std::max(c.worst_centre, dc);
      c.worst_dim = std::max(c.worst_dim, dd);
      if (dc <= kCentreTol && dd <= kDimTol) ++c.boxes_ok;
    }
  }
  c.frames = static_cast<int>(n);
  c.ours_ms = median(ours);
  c.ours_voxel_ms = median(ours_v);
  c.ours_cluster_fit_ms = median(ours_cf);
  c.pcl_ms = median(theirs);
  c.pcl_voxel_ms = median(theirs_v);
  c.pcl_cluster_ms = median(theirs_c);
  c.pcl_fit_ms = median(theirs_f);
  c.input_points = median(npts);
  return c;
}

double pct(std::uint64_t a, std::uint64_t b) { return b == 0 ? 100.0 : 100.0 * static_cast<double>(a) / static_cast<double>(b); }

Json comparison_json(const Comparison& c) {
  return {{"frames", c.frames},
          {"input_points_median", c.input_points},
          {"ours_ms", {{"total", c.ours_ms}, {"voxel", c.ours_voxel_ms}, {"cluster_fit", c.ours_cluster_fit_ms}}},
          {"pcl_ms", {{"total", c.pcl_ms}, {"voxel", c.pcl_voxel_ms}, {"cluster", c.pcl_cluster_ms}, {"fit", c.pcl_fit_ms}}},
          {"ratio", c.ours_ms > 0 ? c.pcl_ms / c.ours_ms : 0.0},
          {"agreement",
           {{"pcl_clusters", c.pcl_clusters},
            {"our_clusters", c.our_clusters},
            {"our_huge_clusters_kept", c.our_huge},
            {"matched", c.matched},
            {"same_point_count", c.same_count},
            {"lshape_boxes", c.boxes},
            {"lshape_boxes_within_tolerance", c.boxes_ok},
            {"cylinders", c.cylinders},
            {"cylinders_within_tolerance", c.cylinders_ok},
            {"worst_box_centre_m", c.worst_centre},
            {"worst_box_dim_m", c.worst_dim},
            {"tolerance",
             {{"match_radius_m", kMatchRadius},
              {"box_centre_m", kCentreTol},
              {"box_dims_m", kDimTol},
              {"cylinder_centre_m", kCylinderTol}}}}}};
}

// --- the learned background's cost ---------------------------------------------

// Preprocess with the background model on and off, on the same frames (the
// stream's sensor time going on), one after the other: the difference is the
// model's per-frame cost. Allocations counted on the model-on loop after the
// warm-up; the model's tables are its memory.
Json measure_background(const rt::DaemonConfig& config, const FrameStore& store, const Options& opt) {
  const std::size_t max_points = std::max<std::size_t>(store.max_points, 1024);
  rt::PreprocessConfig on = config.preprocess, off = config.preprocess;
  on.background.enabled = true;
  on.background.state_dir.clear();
  off.background.enabled = false;
  rt::Preprocessor pre_on(config.mounting, on, max_points), pre_off(config.mounting, off, max_points);
  rt::PointCloud out, background;
  out.reserve(max_points);
  background.reserve(max_points / 2);  // as the pipeline: the background's returns for the tracker's hold
  rt::PreprocessStats st;
  const std::size_t k = store.frames.size();
  const std::int64_t t0 = store.frames.front().stamp_ns;
  std::vector<double> ms_on, ms_off;
  ms_on.reserve(static_cast<std::size_t>(opt.frames));
  ms_off.reserve(static_cast<std::size_t>(opt.frames));
  std::uint64_t allocs = 0;
  double points = 0, share = 0;
  for (int j = 0; j < opt.warmup + opt.frames; ++j) {
    const rt::Frame& f = store.frames[static_cast<std::size_t>(j) % k];
    const std::int64_t stamp = t0 + static_cast<std::int64_t>(j) * store.period_ns;
    const auto a = std::chrono::steady_clock::now();
    pre_off.process(f.points, out, st, stamp);
    const auto b = std::chrono::steady_clock::now();
    const std::uint64_t a0 = rt::bench::thread_allocations();
    pre_on.process(f.points, out, st, stamp, &background);
    const std::uint64_t a1 = rt::bench::thread_allocations();
    const auto c = std::chrono::steady_clock::now();
    if (j < opt.warmup) continue;
    ms_off.push_back(ms_between(a, b));
    ms_on.push_back(ms_between(b, c));
    allocs += a1 - a0;
    points += static_cast<double>(f.points.size());
    share += pre_on.background().status().share;
  }
  const double n = std::max(1.0, static_cast<double>(opt.frames));
  const rt::BackgroundStatus bs = pre_on.background().status();
  Json j;
  j["points_in"] = points / n;
  j["preprocess_off_ms_p50"] = percentile(ms_off, 50);
  j["preprocess_on_ms_p50"] = percentile(ms_on, 50);
  j["cost_ms_p50"] = percentile(ms_on, 50) - percentile(ms_off, 50);
  j["preprocess_on_ms_p99"] = percentile(ms_on, 99);
  j["allocs_per_frame"] = static_cast<double>(allocs) / n;
  j["memory_bytes"] = bs.memory_bytes;
  j["background_share_mean"] = share / n;
  j["state"] = rt::background_state_name(bs.state);
  return j;
}

void print_background(const std::vector<Json>& rows) {
  std::printf(
      "\nLearned background (preprocess.background), preprocess with the model on and off on the same frames:\n"
      "%-5s %8s | %10s %10s %10s %10s | %9s %9s | %8s %-8s\n",
      "name", "points", "off p50", "on p50", "cost p50", "on p99", "allocs/f", "memory MB", "bg share", "state");
  for (const Json& r : rows) {
    const Json& b = r["background"];
    std::printf("%-5s %8.0f | %10.3f %10.3f %10.3f %10.3f | %9.2f %9.2f | %8.3f %-8s\n", r["name"].get<std::string>().c_str(),
                b["points_in"].get<double>(), b["preprocess_off_ms_p50"].get<double>(), b["preprocess_on_ms_p50"].get<double>(),
                b["cost_ms_p50"].get<double>(), b["preprocess_on_ms_p99"].get<double>(), b["allocs_per_frame"].get<double>(),
                static_cast<double>(b["memory_bytes"].get<std::size_t>()) / 1e6, b["background_share_mean"].get<double>(),
                b["state"].get<std::string>().c_str());
  }
}

// --- one scenario --------------------------------------------------------------

Json run_scenario(const ScenarioDef& def, const rt::DaemonConfig& config, const Options& opt, rt::DdsPublisher& pub, bool quiet) {
  malloc_trim(0);
  reset_peak_rss();
  const double rss_before_mb = static_cast<double>(proc_status_kb("VmRSS")) / 1024.0;
  // Distinct frames: as many as fit the memory budget, replayed in a loop.
  const double frame_mb = 26000.0 * def.sub_sensors * 22.0 / 1e6;
  std::size_t distinct = opt.distinct > 0 ? static_cast<std::size_t>(opt.distinct)
                                          : static_cast<std::size_t>(std::clamp(opt.store_mb / frame_mb, 10.0, 200.0));
  distinct = std::min<std::size_t>(distinct, static_cast<std::size_t>(opt.warmup + opt.frames));
  const auto g0 = std::chrono::steady_clock::now();
  const FrameStore store = rt::bench::generate_frames(def, distinct);
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
  if (!quiet) {
    std::fprintf(stderr,
                 "%s: %zu distinct frames, %.0f points each (max %zu), %.1f MB, generated in %.1f s; "
                 "actors active %.1f, seen (>= 10 returns) %.1f\n",
                 def.name.c_str(), store.frames.size(), store.mean_points, store.max_points,
                 static_cast<double>(store.bytes) / 1e6, gen_s, store.actors_active, store.actors_seen);
  }
  std::vector<RunResult> runs;
  for (int r = 0; r < opt.repeat; ++r) runs.push_back(run_stages(config, store, opt, pub));
  const double rss_peak_mb = static_cast<double>(proc_status_kb("VmHWM")) / 1024.0;
  const Comparison cmp = compare_with_pcl(config, store, opt.pcl_frames);
  const Json background = measure_background(config, store, opt);

  auto med = [&](auto get) {
    std::vector<double> v;
    for (const RunResult& r : runs) v.push_back(get(r));
    return median(v);
  };
  Json j;
  j["name"] = def.name;
  j["description"] = def.description;
  j["sub_sensors"] = def.sub_sensors;
  j["actors"] = def.actors + (def.bus_beside_pole ? 1 : 0);
  j["frames"] = opt.frames;
  j["warmup"] = opt.warmup;
  j["repeats"] = opt.repeat;
  j["distinct_frames"] = store.frames.size();
  j["actors_active"] = store.actors_active;
  j["actors_seen"] = store.actors_seen;
  j["points_in"] = med([](const RunResult& r) { return r.points_in; });
  j["points_object"] = med([](const RunResult& r) { return r.points_object; });
  j["clusters"] = med([](const RunResult& r) { return r.clusters; });
  j["detections"] = med([](const RunResult& r) { return r.detections; });
  j["background"] = background;
  j["tracks"] = med([](const RunResult& r) { return r.tracks; });
  Json stages;
  for (std::size_t s = 0; s < kStages; ++s) {
    std::vector<Summary> v;
    for (const RunResult& r : runs) v.push_back(r.stage[s]);
    stages[kStageNames[s]] = to_json(median_of(v));
    stages[kStageNames[s]]["allocs_per_frame"] = med([s](const RunResult& r) { return r.stage_allocs[s]; });
  }
  j["stages_ms"] = stages;
  std::vector<Summary> e;
  for (const RunResult& r : runs) e.push_back(r.e2e);
  j["end_to_end_ms"] = to_json(median_of(e));
  // Each run's own figures, beside the medians above.
  Json per_run = Json::array();
  for (const RunResult& r : runs) {
    Json pr;
    pr["end_to_end_ms"] = {{"p50", r.e2e.p50}, {"p99", r.e2e.p99}};
    for (std::size_t s = 0; s < kStages; ++s)
      pr["stages_ms"][kStageNames[s]] = {{"p50", r.stage[s].p50}, {"p99", r.stage[s].p99}};
    pr["fps"] = r.fps;
    per_run.push_back(pr);
  }
  j["runs"] = per_run;
  j["fps"] = med([](const RunResult& r) { return r.fps; });
  j["allocs_per_frame"] = med([](const RunResult& r) { return r.allocs_per_frame; });
  j["allocs_per_frame_all_threads"] = med([](const RunResult& r) { return r.process_allocs_per_frame; });
  // The object lists' serdata pool (DdsPublisher): writes of the measured
  // frames, summed over the runs, that took plain dds_write instead.
  std::uint64_t fallbacks = 0;
  for (const RunResult& r : runs) fallbacks += r.dds_fallback_writes;
  j["dds_pool"] = {
      {"active", pub.objects_pool_off_reason().empty()}, {"slots", pub.objects_pool_slots()}, {"fallback_writes", fallbacks}};
  j["rss_before_mb"] = rss_before_mb;
  j["rss_peak_mb"] = rss_peak_mb;
  j["frame_store_mb"] = static_cast<double>(store.bytes) / (1024.0 * 1024.0);
  j["rss_peak_without_store_mb"] = rss_peak_mb - static_cast<double>(store.bytes) / (1024.0 * 1024.0);
  j["packets_decoded"] = store.packets;
  j["packets_refused"] = store.packets_refused;
  if (opt.pcl_frames > 0) j["pcl"] = comparison_json(cmp);
  if (opt.digest) {
    // Every run replays the same frames from a fresh state: one digest for all, or a sign of nondeterminism.
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(runs.front().digest));
    j["output_digest"] = hex;
    bool same = true;
    for (const RunResult& r : runs) same = same && r.digest == runs.front().digest;
    j["output_digest_repeatable"] = same;
    std::fprintf(stderr, "%s output digest %s%s\n", def.name.c_str(), hex, same ? "" : " (differs between runs!)");
  }
  return j;
}

void print_table(const std::vector<Json>& rows, bool with_pcl) {
  std::printf("\n%-4s %7s %6s %4s %5s | %-33s | %-33s | %7s %-19s %9s %6s", "name", "points", "voxel", "obj", "trk",
              "end to end p50/p95/p99/p99.9/max ms", "stage p50 ms pre/track/geo/publish", "fps", "allocs/f stg/dds/all",
              "RSS MB", "store");
  if (with_pcl) std::printf(" | %-27s", "ours/PCL ms, ratio, agree");
  std::printf("\n");
  for (const Json& j : rows) {
    const Json& e = j["end_to_end_ms"];
    const Json& s = j["stages_ms"];
    // Allocations per frame: the stages (preprocess, track, georef), the DDS
    // write (publish stage), and every thread of the process (Cyclone's too).
    const double stage_allocs = s["preprocess"]["allocs_per_frame"].get<double>() + s["track"]["allocs_per_frame"].get<double>() +
                                s["georef"]["allocs_per_frame"].get<double>();
    char allocs[32];
    std::snprintf(allocs, sizeof allocs, "%.2f/%.2f/%.2f", stage_allocs, s["publish"]["allocs_per_frame"].get<double>(),
                  j["allocs_per_frame_all_threads"].get<double>());
    std::printf(
        "%-4s %7.0f %6.0f %4.0f %5.1f | %5.2f %5.2f %5.2f %6.2f %7.2f | %6.3f %7.3f %7.4f %7.3f | %7.0f %-19s %9.1f %6.1f",
        j["name"].get<std::string>().c_str(), j["points_in"].get<double>(), j["points_object"].get<double>(),
        j["clusters"].get<double>(), j["tracks"].get<double>(), e["p50"].get<double>(), e["p95"].get<double>(),
        e["p99"].get<double>(), e["p99_9"].get<double>(), e["max"].get<double>(), s["preprocess"]["p50"].get<double>(),
        s["track"]["p50"].get<double>(), s["georef"]["p50"].get<double>(), s["publish"]["p50"].get<double>(),
        j["fps"].get<double>(), allocs, j["rss_peak_mb"].get<double>(), j["frame_store_mb"].get<double>());
    if (with_pcl && j.contains("pcl")) {
      const Json& p = j["pcl"];
      const Json& a = p["agreement"];
      std::printf(" | %5.2f/%6.2f %5.1fx %5.1f%%", p["ours_ms"]["total"].get<double>(), p["pcl_ms"]["total"].get<double>(),
                  p["ratio"].get<double>(), pct(a["matched"].get<std::uint64_t>(), a["pcl_clusters"].get<std::uint64_t>()));
    }
    std::printf("\n");
  }
}

// Per stage p50 / p99, each the median over the runs.
void print_stage_percentiles(const std::vector<Json>& rows, int repeats) {
  std::printf("\nper stage p50 / p99 [ms], median over %d run%s:\n%-4s | %-15s | %-15s | %-15s | %-15s | %-15s\n", repeats,
              repeats == 1 ? "" : "s", "name", "end to end", "preprocess", "track", "georef", "publish");
  for (const Json& j : rows) {
    std::printf("%-4s | %6.3f / %6.3f", j["name"].get<std::string>().c_str(), j["end_to_end_ms"]["p50"].get<double>(),
                j["end_to_end_ms"]["p99"].get<double>());
    for (const char* st : kStageNames) {
      const Json& s = j["stages_ms"][st];
      std::printf(" | %6.3f / %6.3f", s["p50"].get<double>(), s["p99"].get<double>());
    }
    std::printf("\n");
  }
}

void print_agreement(const std::vector<Json>& rows) {
  std::printf("\nPCL reference chain (VoxelGrid + EuclideanClusterExtraction/KdTree + 1 deg L-shape), same input points:\n");
  std::printf(
      "tolerance: centroids within %.2f m; L-shape box centre %.2f m and sorted extents %.2f m; our cylinder centre %.2f m\n",
      kMatchRadius, kCentreTol, kDimTol, kCylinderTol);
  for (const Json& j : rows) {
    if (!j.contains("pcl")) continue;
    const Json& p = j["pcl"];
    const Json& a = p["agreement"];
    const auto g = [&](const char* k) { return a[k].get<std::uint64_t>(); };
    std::printf(
        "%-4s %d frames, %6.0f pts: ours %.3f ms (voxel %.3f, cluster+fit %.3f)  PCL %.2f ms (voxel %.2f, cluster %.2f, fit "
        "%.2f)  ratio %.1fx\n",
        j["name"].get<std::string>().c_str(), p["frames"].get<int>(), p["input_points_median"].get<double>(),
        p["ours_ms"]["total"].get<double>(), p["ours_ms"]["voxel"].get<double>(), p["ours_ms"]["cluster_fit"].get<double>(),
        p["pcl_ms"]["total"].get<double>(), p["pcl_ms"]["voxel"].get<double>(), p["pcl_ms"]["cluster"].get<double>(),
        p["pcl_ms"]["fit"].get<double>(), p["ratio"].get<double>());
    std::printf(
        "     clusters PCL %llu, ours %llu (%llu huge kept by design, PCL drops them); matched %.2f%% of PCL's, same point count "
        "%.2f%% of matched;\n"
        "     L-shape boxes within tolerance %.2f%% of %llu (worst centre %.3f m, extent %.3f m); cylinders within %.2f m: "
        "%.2f%% of %llu\n",
        static_cast<unsigned long long>(g("pcl_clusters")), static_cast<unsigned long long>(g("our_clusters")),
        static_cast<unsigned long long>(g("our_huge_clusters_kept")), pct(g("matched"), g("pcl_clusters")),
        pct(g("same_point_count"), g("matched")), pct(g("lshape_boxes_within_tolerance"), g("lshape_boxes")),
        static_cast<unsigned long long>(g("lshape_boxes")), a["worst_box_centre_m"].get<double>(),
        a["worst_box_dim_m"].get<double>(), kCylinderTol, pct(g("cylinders_within_tolerance"), g("cylinders")),
        static_cast<unsigned long long>(g("cylinders")));
  }
}

void print_scaling(const char* title, const std::vector<Json>& rows) {
  std::printf("\n%s\n%-5s %8s %7s %6s %6s | %8s %8s %8s | %8s %8s | %10s %10s\n", title, "name", "points", "voxels", "actors",
              "clust", "pre p50", "trk p50", "e2e p50", "e2e p99", "fps", "pre ns/pt", "e2e ns/pt");
  for (const Json& j : rows) {
    const double pts = j["points_in"].get<double>();
    const double pre = j["stages_ms"]["preprocess"]["p50"].get<double>();
    const double e2e = j["end_to_end_ms"]["p50"].get<double>();
    std::printf("%-5s %8.0f %7.0f %6.0f %6.0f | %8.3f %8.3f %8.3f | %8.3f %8.0f | %10.1f %10.1f\n",
                j["name"].get<std::string>().c_str(), pts, j["points_object"].get<double>(), j["actors_active"].get<double>(),
                j["clusters"].get<double>(), pre, j["stages_ms"]["track"]["p50"].get<double>(), e2e,
                j["end_to_end_ms"]["p99"].get<double>(), j["fps"].get<double>(), pts > 0 ? pre * 1e6 / pts : 0.0,
                pts > 0 ? e2e * 1e6 / pts : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"roadside-bench: latency, throughput, memory and allocations of the real stages, and the PCL reference chain"};
  Options opt;
  std::vector<std::string> scenarios;
  std::string json_path, config_path;
  bool scaling = false;
  app.add_option("--frames", opt.frames, "measured frames per scenario and repeat")->check(CLI::PositiveNumber);
  app.add_option("--warmup", opt.warmup, "frames run before measuring (caches warm, buffers grown)")->check(CLI::NonNegativeNumber);
  app.add_option("--repeat", opt.repeat, "runs per scenario; figures are medians over them")->check(CLI::PositiveNumber);
  app.add_option("--scenario", scenarios, "scenarios to run (S0..S6; default all)")->delimiter(',');
  app.add_option("--distinct", opt.distinct, "distinct frames kept in memory and replayed (0 = from --store-mb)");
  app.add_option("--store-mb", opt.store_mb, "memory budget of the frame store [MB]");
  app.add_option("--pcl-frames", opt.pcl_frames, "frames for the PCL comparison (0 = off)")->check(CLI::NonNegativeNumber);
  rt::app::add_domain_option(app, opt.domain, "DDS domain id of the publisher");
  app.add_option("--config", config_path, "daemon config file (default: the built-in defaults)");
  app.add_flag("--subscriber", opt.subscriber, "match a DDS reader in this process (the write then delivers locally)");
  app.add_option("--jsonl", opt.jsonl,
                 "record every object list to this JSON-lines file in the publish stage, on a writer thread as the daemon does "
                 "(output.jsonl)");
  app.add_flag("--jsonl-inline", opt.jsonl_inline, "with --jsonl: format and write each line in the publish stage itself");
  app.add_flag("--digest", opt.digest, "digest of every frame's outputs (points, tracks), to compare builds");
  app.add_flag("--scaling", scaling, "run the scaling sweeps (points 26k..300k, objects 10..200) instead of S0..S6");
  app.add_option("--json", json_path, "write the figures as JSON to this file");
  bool traffic = false;
  app.add_flag("--traffic", traffic, "measure the traffic stage alone (100 tracks, 20 lanes and lines) instead of S0..S6");
  CLI11_PARSE(app, argc, argv);
  if (traffic) return rt::bench::run_traffic_bench(opt.frames, opt.warmup);

  rt::DaemonConfig config = rt::load_config(config_path);
  config.dds.domain_id = opt.domain;
  config.preprocess.static_boxes = rt::bench::static_crop_boxes();
  std::vector<ScenarioDef> defs;
  if (scaling) {
    for (auto& d : rt::bench::points_sweep()) defs.push_back(d);
    for (auto& d : rt::bench::objects_sweep()) defs.push_back(d);
  } else {
    defs = rt::bench::standard_scenarios();
  }
  if (!scenarios.empty()) {
    std::vector<ScenarioDef> chosen;
    for (const std::string& s : scenarios) {
      bool found = false;
      for (const ScenarioDef& d : defs) {
        if (d.name == s) {
          chosen.push_back(d);
          found = true;
        }
      }
      if (!found) {
        std::fprintf(stderr, "roadside-bench: unknown scenario '%s'\n", s.c_str());
        return 2;
      }
    }
    defs = chosen;
  }

  rt::DdsPublisher pub(config.dds, "roadside-bench", static_cast<std::size_t>(config.tracking.max_tracks));
  std::unique_ptr<rt::DdsSubscriber> sub;
  std::thread drain;
  std::atomic<bool> stop{false};
  if (opt.subscriber) {
    sub = std::make_unique<rt::DdsSubscriber>(config.dds);
    for (int i = 0; i < 100 && sub->matched_object_writers() == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    drain = std::thread([&] {
      while (!stop.load())
        sub->poll(
            std::chrono::milliseconds(20), [](const auto&) {}, [](const auto&) {});
    });
  }

  std::vector<Json> rows;
  for (const ScenarioDef& d : defs) {
    rows.push_back(run_scenario(d, config, opt, pub, false));
    std::fprintf(stderr, "%s done\n", d.name.c_str());
  }
  stop = true;
  if (drain.joinable()) drain.join();

  std::printf(
      "roadside-bench: %d frames per scenario after %d warm-up frames, median of %d runs; one thread runs every stage "
      "in turn; RelWithDebInfo (-O2) build; %u hardware threads shared with other work; JSON-lines recording %s; DDS %s; object "
      "lists %s\n",
      opt.frames, opt.warmup, opt.repeat, std::thread::hardware_concurrency(),
      opt.jsonl.empty() ? "off" : (opt.jsonl_inline ? "inline in the publish stage" : "on a writer thread"),
      opt.subscriber ? "with a reader matched in process" : "without a matched reader",
      pub.objects_pool_off_reason().empty() ? "from the serdata pool (dds_writecdr)"
                                            : ("by plain dds_write: " + pub.objects_pool_off_reason()).c_str());
  if (scaling) {
    std::vector<Json> pts, objs;
    for (const Json& j : rows) (j["name"].get<std::string>()[0] == 'P' ? pts : objs).push_back(j);
    print_scaling("Cost against points per frame (20 objects):", pts);
    print_scaling("Cost against objects (one E1R-class sensor):", objs);
    print_background(rows);
  } else {
    print_table(rows, opt.pcl_frames > 0);
    print_stage_percentiles(rows, opt.repeat);
    print_background(rows);
  }
  if (opt.pcl_frames > 0) print_agreement(rows);

  if (!json_path.empty()) {
    Json out;
    out["tool"] = "roadside-bench";
    out["frames"] = opt.frames;
    out["warmup"] = opt.warmup;
    out["repeats"] = opt.repeat;
    out["hardware_threads"] = std::thread::hardware_concurrency();
    out["dds_reader_matched"] = opt.subscriber;
    out["allocation_hook"] = rt::bench::allocation_hook_active();
    out["scenarios"] = rows;
    std::ofstream f(json_path);
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "roadside-bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}
