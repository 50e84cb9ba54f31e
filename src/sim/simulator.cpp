#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "sim/ray_geometry.hpp"

namespace rt::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Counter-based randomness: one hash per (seed, frame, pixel, stream), so the
// result does not depend on the order of evaluation (determinism for a seed).
inline std::uint64_t splitmix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
inline double uniform(std::uint64_t h) noexcept { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }
inline double gaussian(std::uint64_t h) noexcept {
  const double u1 = std::max(1e-300, uniform(splitmix(h ^ 0x1234ULL)));
  const double u2 = uniform(splitmix(h ^ 0x8765ULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

enum class Kind : std::uint8_t { kActor, kPole, kWall, kTrunk, kCrown };

struct Candidate {
  Kind kind;
  int index;       // into the scenario's list of that kind
  int m_lo, m_hi;  // measurement ids that may see it
  int b_lo, b_hi;  // beams that may see it
};

// Per-column geometry of one candidate.
struct Shape {
  Kind kind;
  int index;
  int b_lo, b_hi;
  Vec3 c;  // centre (box, sphere) or foot (cylinder)
  double yaw;
  double a, b, h;  // half sizes (box) | radius, z0, z1 (cylinder) | radius (sphere)
  double reflectivity;
};

Vec3 mat_vec(const std::array<double, 9>& r, const Vec3& v) noexcept {
  return {r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
          r[6] * v[0] + r[7] * v[1] + r[8] * v[2]};
}
std::array<double, 9> mat_mul(const std::array<double, 9>& a, const std::array<double, 9>& b) noexcept {
  std::array<double, 9> c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        c[static_cast<std::size_t>(i * 3 + j)] += a[static_cast<std::size_t>(i * 3 + k)] * b[static_cast<std::size_t>(k * 3 + j)];
  return c;
}
}  // namespace

struct Simulator::Impl {
  Scenario sc;
  SensorModel sm;
  RigidTransform mount;  // sensor -> base (core/mounting.hpp)
  RigidTransform base_to_lidar;
  std::vector<Trajectory> traj;
  std::vector<Vec3> dir_s;                 // [window column * P + beam], sensor frame, unit
  std::vector<Vec3> origin_s;              // [window column], sensor frame [m]
  std::vector<double> altitude;            // [rad] per beam
  double max_beam_az = 0;                  // [rad]
  double shake_pitch = 0, shake_roll = 0;  // amplitudes [rad]
  double margin = 0;                       // [rad] culling margin
  std::vector<Candidate> statics, cands;
  std::vector<Shape> shapes;
  std::vector<int> truth_of_actor;
  std::vector<ActorPose> stamp_pose;
  bool keep_points = false;

  explicit Impl(Scenario s) : sc(std::move(s)), sm(make_sensor_model(sc.sensor)) {
    mount = sensor_to_base(sc.mounting);
    // lidar -> sensor (mm -> m), then sensor -> base; invert for the culling frame.
    RigidTransform l2s;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        l2s.r[static_cast<std::size_t>(i * 3 + j)] = sm.lidar_to_sensor[static_cast<std::size_t>(i * 4 + j)];
      l2s.t[static_cast<std::size_t>(i)] = sm.lidar_to_sensor[static_cast<std::size_t>(i * 4 + 3)] * 1e-3;
    }
    RigidTransform l2b;
    l2b.r = mat_mul(mount.r, l2s.r);
    const Vec3 tt = mat_vec(mount.r, l2s.t);
    l2b.t = {tt[0] + mount.t[0], tt[1] + mount.t[1], tt[2] + mount.t[2]};
    base_to_lidar = l2b.inverse();
    for (const auto& a : sc.actors) traj.emplace_back(a);
    const int cols = sm.window_columns(), px = sm.pixels_per_column;
    dir_s.resize(static_cast<std::size_t>(cols * px));
    origin_s.resize(static_cast<std::size_t>(cols));
    for (int c = 0; c < cols; ++c) {
      for (int b = 0; b < px; ++b) {
        const Ray r = pixel_ray_sensor(sm, sm.window_first + c, b);
        dir_s[static_cast<std::size_t>(c * px + b)] = r.dir;
        if (b == 0) origin_s[static_cast<std::size_t>(c)] = r.origin;
      }
    }
    for (int b = 0; b < px; ++b) {
      const auto bi = static_cast<std::size_t>(b);
      altitude.push_back(sm.altitude_deg[bi] * kPi / 180.0);
      // A Velodyne laser's ray also turns with its firing time after the sequence's first.
      const double fire =
          sm.fire_ns.empty() ? 0.0 : 2 * kPi * static_cast<double>(sm.fire_ns[bi]) / static_cast<double>(sm.frame_period_ns());
      max_beam_az = std::max(max_beam_az, std::abs(sm.azimuth_deg[bi]) * kPi / 180.0 + fire);
    }
    // Shake: the pole sways about its foot, so the head at height h moving with
    // angle A sin(w t) has peak acceleration h A w^2; A = a_peak / (h w^2).
    const double h = std::max(0.5, sc.mounting.height);
    const double wp = 2 * kPi * sc.effects.shake.pitch_hz, wr = 2 * kPi * sc.effects.shake.roll_hz;
    shake_pitch = sc.effects.shake.peak_accel / (h * wp * wp);
    shake_roll = sc.effects.shake.peak_accel / (h * wr * wr);
    margin = max_beam_az + shake_pitch + shake_roll + 0.02;
    build_statics();
    cands.reserve(statics.size() + sc.actors.size());
    shapes.reserve(statics.size() + sc.actors.size());
    truth_of_actor.resize(sc.actors.size());
    stamp_pose.resize(sc.actors.size());
  }

  std::int64_t frames_per_run() const noexcept {
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(sc.duration_s * sm.frame_rate_hz + 1e-9)));
  }

  // The columns and beams that can see a sphere (c [base], radius R).
  bool cull(const Vec3& c, double R, Candidate& out) const noexcept {
    const auto l = base_to_lidar.apply(c[0], c[1], c[2]);
    const double dxy = std::hypot(l[0], l[1]);
    const double dist = std::hypot(dxy, l[2]);
    const double n = sm.origin_to_beam_mm * 1e-3;
    const double m_ang = margin + (dist > 0.1 ? n / dist : kPi);
    double half = dxy > R ? std::asin(R / dxy) + m_ang : kPi;
    const int N = sm.columns_per_frame;
    if (half >= 0.5 * kPi) {
      out.m_lo = sm.window_first;
      out.m_hi = sm.window_last;
    } else {
      double az = std::atan2(l[1], l[0]);
      if (az < 0) az += 2 * kPi;
      // theta_e = 2 pi (1 - m / N)  =>  m = N (1 - theta_e / 2 pi)
      out.m_lo = static_cast<int>(std::floor(N * (1.0 - (az + half) / (2 * kPi))));
      out.m_hi = static_cast<int>(std::ceil(N * (1.0 - (az - half) / (2 * kPi))));
      if ((out.m_lo < 0 || out.m_hi >= N) && sm.window_first == 0 && sm.window_last == N - 1) {
        // A full turn and the object across measurement id 0: every column may see it.
        out.m_lo = 0;
        out.m_hi = N - 1;
      }
      out.m_lo = std::max(out.m_lo, sm.window_first);
      out.m_hi = std::min(out.m_hi, sm.window_last);
      if (out.m_lo > out.m_hi) return false;
    }
    if (dist <= R) {
      out.b_lo = 0;
      out.b_hi = sm.pixels_per_column - 1;
    } else {
      const double el = std::atan2(l[2], dxy);
      const double eh = std::asin(std::min(1.0, R / dist)) + m_ang;
      out.b_lo = sm.pixels_per_column;
      out.b_hi = -1;
      for (int b = 0; b < sm.pixels_per_column; ++b) {
        if (std::abs(altitude[static_cast<std::size_t>(b)] - el) <= eh) {
          out.b_lo = std::min(out.b_lo, b);
          out.b_hi = std::max(out.b_hi, b);
        }
      }
      if (out.b_lo > out.b_hi) return false;
    }
    return true;
  }

  void build_statics() {
    const auto& g = sc.ground;
    for (std::size_t i = 0; i < sc.poles.size(); ++i) {
      const auto& p = sc.poles[i];
      Candidate c{Kind::kPole, static_cast<int>(i), 0, 0, 0, 0};
      if (cull({p.x, p.y, g.height(p.x, p.y) + p.height / 2}, std::hypot(p.radius, p.height / 2), c)) statics.push_back(c);
    }
    for (std::size_t i = 0; i < sc.walls.size(); ++i) {
      const auto& w = sc.walls[i];
      const double cx = 0.5 * (w.x0 + w.x1), cy = 0.5 * (w.y0 + w.y1);
      const double len = std::hypot(w.x1 - w.x0, w.y1 - w.y0);
      Candidate c{Kind::kWall, static_cast<int>(i), 0, 0, 0, 0};
      const double R = std::sqrt(0.25 * len * len + 0.25 * w.thickness * w.thickness + 0.25 * w.height * w.height);
      if (cull({cx, cy, g.height(cx, cy) + w.height / 2}, R, c)) statics.push_back(c);
    }
    for (std::size_t i = 0; i < sc.trees.size(); ++i) {
      const auto& t = sc.trees[i];
      Candidate c{Kind::kTrunk, static_cast<int>(i), 0, 0, 0, 0};
      const double gz = g.height(t.x, t.y);
      if (cull({t.x, t.y, gz + t.trunk_height / 2}, std::hypot(t.trunk_radius, t.trunk_height / 2), c)) statics.push_back(c);
      Candidate k{Kind::kCrown, static_cast<int>(i), 0, 0, 0, 0};
      if (cull({t.x, t.y, gz + t.trunk_height + t.crown_radius}, t.crown_radius + t.sway_amplitude, k)) statics.push_back(k);
    }
  }

  // Crown centre at time t: sways along a fixed wind direction, phase per tree.
  Vec3 crown_centre(std::size_t i, double t) const noexcept {
    const auto& tr = sc.trees[i];
    const double phase = 2 * kPi * uniform(splitmix(sc.seed ^ (0xC0FFEEULL + i)));
    const double s = tr.sway_amplitude * std::sin(2 * kPi * tr.sway_hz * t + phase);
    return {tr.x + 0.894 * s, tr.y + 0.447 * s, sc.ground.height(tr.x, tr.y) + tr.trunk_height + tr.crown_radius};
  }

  Shape static_shape(const Candidate& c, double t) const noexcept {
    const auto& g = sc.ground;
    const auto i = static_cast<std::size_t>(c.index);
    Shape s{c.kind, c.index, c.b_lo, c.b_hi, {0, 0, 0}, 0, 0, 0, 0, 0};
    switch (c.kind) {
      case Kind::kPole: {
        const auto& p = sc.poles[i];
        const double gz = g.height(p.x, p.y);
        s.c = {p.x, p.y, 0};
        s.a = p.radius;
        s.b = gz - 0.5;
        s.h = gz + p.height;
        s.reflectivity = 60;
        break;
      }
      case Kind::kWall: {
        const auto& w = sc.walls[i];
        const double cx = 0.5 * (w.x0 + w.x1), cy = 0.5 * (w.y0 + w.y1);
        // From 0.5 m below the ground at its centre (a sloped ground meets it) to its top.
        s.c = {cx, cy, g.height(cx, cy) + 0.5 * (w.height - 0.5)};
        s.yaw = std::atan2(w.y1 - w.y0, w.x1 - w.x0);
        s.a = 0.5 * std::hypot(w.x1 - w.x0, w.y1 - w.y0);
        s.b = 0.5 * w.thickness;
        s.h = 0.5 * (w.height + 0.5);
        s.reflectivity = 30;
        break;
      }
      case Kind::kTrunk: {
        const auto& tr = sc.trees[i];
        const double gz = g.height(tr.x, tr.y);
        s.c = {tr.x, tr.y, 0};
        s.a = tr.trunk_radius;
        s.b = gz - 0.5;
        s.h = gz + tr.trunk_height + tr.crown_radius;
        s.reflectivity = 20;
        break;
      }
      case Kind::kCrown:
        s.c = crown_centre(i, t);
        s.a = sc.trees[i].crown_radius;
        s.reflectivity = 25;
        break;
      case Kind::kActor: break;
    }
    return s;
  }

  Shape actor_shape(const Candidate& c, const ActorPose& p) const noexcept {
    const auto& a = sc.actors[static_cast<std::size_t>(c.index)];
    Shape s{Kind::kActor, c.index, c.b_lo,  c.b_hi,  {p.x, p.y, sc.ground.height(p.x, p.y) + a.h / 2},
            p.yaw,        a.l / 2, a.w / 2, a.h / 2, a.reflectivity};
    return s;
  }

  void render(std::int64_t k, FrameRender& out) noexcept {
    const int cols = sm.window_columns(), px = sm.pixels_per_column;
    const auto npx = static_cast<std::size_t>(cols * px);
    const std::int64_t period = sm.frame_period_ns();
    const std::int64_t F = frames_per_run();
    out.frame_index = k;
    out.frame_id = static_cast<std::uint16_t>(k & 0xFFFF);
    out.rotation_start_ns = sc.start_epoch_ns + k * period;
    out.stamp_ns = out.rotation_start_ns + sm.column_offset_ns(sm.window_first);
    out.range_mm.assign(npx, 0);
    out.reflectivity.assign(npx, 0);
    out.signal.assign(npx, 0);
    out.nir.assign(npx, 0);
    out.hit.assign(npx, kHitNone);
    if (keep_points) out.point_base.assign(npx * 3, 0.0);
    out.truth.clear();

    const double t_rot = static_cast<double>(k % F) * static_cast<double>(period) * 1e-9;  // scenario time [s]
    const double t_global = static_cast<double>(k) * static_cast<double>(period) * 1e-9;   // for the wind and shake
    auto col_dt = [&](int m) { return static_cast<double>(sm.column_offset_ns(m)) * 1e-9; };
    const double t_stamp = t_rot + col_dt(sm.window_first);
    const double t_last = t_rot + col_dt(sm.window_last);
    const double t_mid = 0.5 * (t_stamp + t_last);
    const bool rolling = sc.effects.rolling_shutter;

    // Ground truth at the stamp.
    for (std::size_t i = 0; i < sc.actors.size(); ++i) {
      const auto& a = sc.actors[i];
      const ActorPose p = traj[i].at(t_stamp);
      stamp_pose[i] = p;
      truth_of_actor[i] = -1;
      if (!p.active) continue;
      truth_of_actor[i] = static_cast<int>(out.truth.size());
      out.truth.push_back({a.id, a.cls, p.x, p.y, sc.ground.height(p.x, p.y) + a.h / 2, a.l, a.w, a.h, p.yaw, p.vx, p.vy, 0});
    }
    // Cull: statics (once), actors by a bounding sphere over the sweep.
    cands.assign(statics.begin(), statics.end());
    for (std::size_t i = 0; i < sc.actors.size(); ++i) {
      const auto& a = sc.actors[i];
      // Where the actor is during the sweep: mid-sweep, else whichever end it is active at
      // (it may appear or leave during the frame).
      ActorPose pc = rolling ? traj[i].at(t_mid) : stamp_pose[i];
      if (!pc.active) pc = stamp_pose[i];
      if (!pc.active && rolling) pc = traj[i].at(t_last);
      if (!pc.active) continue;
      double R = 0.5 * std::sqrt(a.l * a.l + a.w * a.w + a.h * a.h);
      if (rolling) R += std::hypot(pc.vx, pc.vy) * (t_last - t_stamp) * 0.5 + 0.3;
      Candidate c{Kind::kActor, static_cast<int>(i), 0, 0, 0, 0};
      if (cull({pc.x, pc.y, sc.ground.height(pc.x, pc.y) + a.h / 2}, R, c)) cands.push_back(c);
    }

    const auto& g = sc.ground;
    const double t_max = sm.max_range_m + 1.0;
    const double n_mm = sm.origin_to_beam_mm;
    const double sigma = sc.effects.range_noise_m;
    const double wpitch = 2 * kPi * sc.effects.shake.pitch_hz, wroll = 2 * kPi * sc.effects.shake.roll_hz;
    for (int ci = 0; ci < cols; ++ci) {
      const int m = sm.window_first + ci;
      const double t_col = rolling ? t_rot + col_dt(m) : t_stamp;
      // Shake: small rotation of the whole head about the pole's foot (base origin).
      std::array<double, 9> R = mount.r;
      Vec3 o = mat_vec(mount.r, origin_s[static_cast<std::size_t>(ci)]);
      o = {o[0] + mount.t[0], o[1] + mount.t[1], o[2] + mount.t[2]};
      if (shake_pitch > 0 || shake_roll > 0) {
        const double tg = t_global + col_dt(m);
        const double dp = shake_pitch * std::sin(wpitch * tg), dr = shake_roll * std::sin(wroll * tg + 1.0);
        const double cp = std::cos(dp), sp = std::sin(dp), cr = std::cos(dr), sr = std::sin(dr);
        const std::array<double, 9> Ry{cp, 0, sp, 0, 1, 0, -sp, 0, cp};
        const std::array<double, 9> Rx{1, 0, 0, 0, cr, -sr, 0, sr, cr};
        const auto S = mat_mul(Ry, Rx);
        R = mat_mul(S, R);
        o = mat_vec(S, o);
      }
      shapes.clear();
      for (const auto& c : cands) {
        if (m < c.m_lo || m > c.m_hi) continue;
        if (c.kind == Kind::kActor) {
          const ActorPose p =
              rolling ? traj[static_cast<std::size_t>(c.index)].at(t_col) : stamp_pose[static_cast<std::size_t>(c.index)];
          if (!p.active) continue;
          shapes.push_back(actor_shape(c, p));
        } else {
          shapes.push_back(static_shape(c, t_global + col_dt(m)));
        }
      }
      for (int b = 0; b < px; ++b) {
        const auto pix = static_cast<std::size_t>(ci * px + b);
        const Vec3 d = mat_vec(R, dir_s[pix]);
        double best = ray_plane(o, d, g.slope_x, g.slope_y, 0.0, t_max);
        std::int32_t what = best > 0 ? kHitGround : kHitNone;
        double refl = g.reflectivity;
        if (best < 0) best = t_max;
        const std::uint64_t h = splitmix(sc.seed * 0x100000001B3ULL ^ splitmix(static_cast<std::uint64_t>(k) * 1000003ULL + pix));
        for (const auto& s : shapes) {
          if (b < s.b_lo || b > s.b_hi) continue;
          double t = -1;
          switch (s.kind) {
            case Kind::kActor:
            case Kind::kWall: t = ray_box(o, d, s.c, s.yaw, s.a, s.b, s.h, best); break;
            case Kind::kPole:
            case Kind::kTrunk: t = ray_cylinder(o, d, s.c[0], s.c[1], s.a, s.b, s.h, best); break;
            case Kind::kCrown:
              t = ray_sphere(o, d, s.c, s.a, best);
              // Foliage: a fraction of the rays passes through.
              if (t > 0 && uniform(splitmix(h ^ 0xF01ULL)) < sc.trees[static_cast<std::size_t>(s.index)].porosity) t = -1;
              break;
          }
          if (t > 0 && t < best) {
            best = t;
            what = s.kind == Kind::kActor ? s.index : kHitStatic;
            refl = s.reflectivity;
          }
        }
        if (what == kHitNone || best < sm.min_range_m || best > sm.max_range_m) continue;
        if (uniform(splitmix(h ^ 0xD20ULL)) < sc.effects.dropout) continue;
        const double tn = std::max(0.0, best + sigma * gaussian(h));
        const double r_mm = tn * 1000.0 + n_mm;
        // In the format's distance unit (Ouster 1 mm, Velodyne 2 or 4 mm, Hesai 4 mm).
        const double unit = sm.distance_unit_mm;
        out.range_mm[pix] = static_cast<std::uint32_t>(std::llround(r_mm / unit) * static_cast<long long>(unit)) & 0x7FFFFU;
        const double rv = std::clamp(refl * (0.85 + 0.3 * uniform(splitmix(h ^ 0x5EFULL))), 1.0, 255.0);
        out.reflectivity[pix] = static_cast<std::uint8_t>(rv);
        out.signal[pix] = static_cast<std::uint16_t>(std::clamp(rv * 4000.0 / (1.0 + tn * tn), 1.0, 65535.0));
        out.nir[pix] = static_cast<std::uint16_t>(300 + (splitmix(h ^ 0x41ULL) & 0xFF));
        out.hit[pix] = what;
        if (what >= 0) {
          const int ti = truth_of_actor[static_cast<std::size_t>(what)];
          if (ti >= 0) ++out.truth[static_cast<std::size_t>(ti)].hits;
        }
        if (keep_points) {
          // The return as the decoder will see it: from the quantised range.
          const double tq = (static_cast<double>(out.range_mm[pix]) - n_mm) * 1e-3;
          for (std::size_t q = 0; q < 3; ++q) out.point_base[pix * 3 + q] = o[q] + tq * d[q];
        }
      }
    }
  }
};

Simulator::Simulator(Scenario scenario) : impl_(std::make_unique<Impl>(std::move(scenario))) {}
Simulator::~Simulator() = default;
const Scenario& Simulator::scenario() const noexcept { return impl_->sc; }
const SensorModel& Simulator::sensor() const noexcept { return impl_->sm; }
std::int64_t Simulator::frames_per_run() const noexcept { return impl_->frames_per_run(); }
void Simulator::set_start_epoch_ns(std::int64_t ns) noexcept { impl_->sc.start_epoch_ns = ns; }
void Simulator::set_keep_points(bool keep) noexcept { impl_->keep_points = keep; }
void Simulator::render(std::int64_t k, FrameRender& out) noexcept { impl_->render(k, out); }

}  // namespace rt::sim
