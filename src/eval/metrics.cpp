#include "eval/metrics.hpp"

#include "core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

namespace rt::eval {
namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap(double a) noexcept {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

double centre_dist(const TruthObject& g, const TrackObject& t) noexcept { return std::hypot(t.x - g.x, t.y - g.y); }

double rms(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (const double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double median_step(const std::vector<TruthFrame>& truth) {
  std::vector<double> d;
  for (std::size_t i = 1; i < truth.size(); ++i) d.push_back(truth[i].stamp - truth[i - 1].stamp);
  if (d.empty()) return 0.1;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2] > 0 ? d[d.size() / 2] : 0.1;
}

// Gated optimal assignment of gt x trk by centre distance; `skip_gt/skip_trk`
// mark rows/cols already taken.
void gated_assignment(const std::vector<TruthObject>& gt, const std::vector<TrackObject>& trk, double gate,
                      const std::vector<int>& gt_taken, const std::vector<int>& trk_taken, std::vector<Match>& out) {
  std::vector<int> rows, cols;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (gt_taken[i] < 0) rows.push_back(static_cast<int>(i));
  for (std::size_t j = 0; j < trk.size(); ++j)
    if (trk_taken[j] < 0) cols.push_back(static_cast<int>(j));
  if (rows.empty() || cols.empty()) return;
  const double forbidden = 1e9;
  std::vector<double> cost(rows.size() * cols.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double d = centre_dist(gt[static_cast<std::size_t>(rows[r])], trk[static_cast<std::size_t>(cols[c])]);
      cost[r * cols.size() + c] = d <= gate ? d : forbidden;
    }
  const auto a = assign_min_cost(cost, static_cast<int>(rows.size()), static_cast<int>(cols.size()), forbidden);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (a[r] < 0) continue;
    const int gi = rows[r], tj = cols[static_cast<std::size_t>(a[r])];
    out.push_back({gi, tj, centre_dist(gt[static_cast<std::size_t>(gi)], trk[static_cast<std::size_t>(tj)])});
  }
}
}  // namespace

std::vector<int> assign_min_cost(const std::vector<double>& cost, int rows, int cols, double forbidden) {
  std::vector<int> result(static_cast<std::size_t>(std::max(rows, 0)), -1);
  if (rows <= 0 || cols <= 0) return result;
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows, m = transpose ? rows : cols;
  // A forbidden pair costs more than any set of allowed ones, so the optimum
  // first maximises the number of allowed pairs, then minimises their cost.
  double max_ok = 0;
  for (const double c : cost)
    if (c < forbidden) max_ok = std::max(max_ok, std::abs(c));
  const double big = (max_ok + 1.0) * (n + 1) * 2.0;
  auto a = [&](int i, int j) {  // 1-based, in the (possibly transposed) n x m problem
    const double c = transpose ? cost[static_cast<std::size_t>((j - 1) * cols + (i - 1))]
                               : cost[static_cast<std::size_t>((i - 1) * cols + (j - 1))];
    return c >= forbidden ? big : c;
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n + 1), 0.0), v(static_cast<std::size_t>(m + 1), 0.0);
  std::vector<int> p(static_cast<std::size_t>(m + 1), 0), way(static_cast<std::size_t>(m + 1), 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(m + 1), inf);
    std::vector<char> used(static_cast<std::size_t>(m + 1), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) continue;
        const double cur = a(i0, j) - u[static_cast<std::size_t>(i0)] - v[static_cast<std::size_t>(j)];
        if (cur < minv[static_cast<std::size_t>(j)]) {
          minv[static_cast<std::size_t>(j)] = cur;
          way[static_cast<std::size_t>(j)] = j0;
        }
        if (minv[static_cast<std::size_t>(j)] < delta) {
          delta = minv[static_cast<std::size_t>(j)];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[static_cast<std::size_t>(j)]) {
          u[static_cast<std::size_t>(p[static_cast<std::size_t>(j)])] += delta;
          v[static_cast<std::size_t>(j)] -= delta;
        } else {
          minv[static_cast<std::size_t>(j)] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j) {
    const int i = p[static_cast<std::size_t>(j)];
    if (i == 0) continue;
    const int row = transpose ? j - 1 : i - 1, col = transpose ? i - 1 : j - 1;
    if (cost[static_cast<std::size_t>(row * cols + col)] >= forbidden) continue;
    result[static_cast<std::size_t>(row)] = col;
  }
  return result;
}

std::vector<EvalFrame> align_frames(const std::vector<TruthFrame>& truth_in, const std::vector<TrackFrame>& tracks_in,
                                    const EvalOptions& opt, double period_s) {
  std::vector<TruthFrame> truth = truth_in;
  std::vector<TrackFrame> tracks = tracks_in;
  std::sort(truth.begin(), truth.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  std::sort(tracks.begin(), tracks.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  const double period = period_s > 0 ? period_s : median_step(truth);
  std::vector<EvalFrame> out;
  if (tracks.empty()) return out;
  const double lo = tracks.front().stamp - 0.5 * period, hi = tracks.back().stamp + 0.5 * period;
  std::size_t j = 0;
  for (const auto& tf : truth) {
    if (tf.stamp < lo || tf.stamp > hi) continue;
    while (j + 1 < tracks.size() && std::abs(tracks[j + 1].stamp - tf.stamp) <= std::abs(tracks[j].stamp - tf.stamp)) ++j;
    EvalFrame f;
    f.stamp = tf.stamp;
    f.gt = tf.objects;
    if (std::abs(tracks[j].stamp - tf.stamp) < 0.5 * period) {
      f.trk = tracks[j].objects;
      f.latency_ms = tracks[j].latency_ms;
    } else {
      f.has_tracks = false;
    }
    // Ignored (unobservable) truth: tracks matched to it are taken out too.
    std::vector<int> none_g(f.gt.size(), -1), none_t(f.trk.size(), -1);
    std::vector<Match> ms;
    gated_assignment(f.gt, f.trk, opt.gate_m, none_g, none_t, ms);
    std::vector<char> drop_trk(f.trk.size(), 0);
    for (const auto& mm : ms)
      if (f.gt[static_cast<std::size_t>(mm.gt)].hits < opt.min_hits) drop_trk[static_cast<std::size_t>(mm.trk)] = 1;
    std::vector<TrackObject> kept;
    for (std::size_t k = 0; k < f.trk.size(); ++k)
      if (!drop_trk[k]) kept.push_back(f.trk[k]);
    f.trk = std::move(kept);
    f.gt.erase(std::remove_if(f.gt.begin(), f.gt.end(), [&](const TruthObject& g) { return g.hits < opt.min_hits; }), f.gt.end());
    out.push_back(std::move(f));
  }
  return out;
}

ClearMot clear_mot(const std::vector<EvalFrame>& frames, const EvalOptions& opt, FrameMatches* matches_out) {
  ClearMot r;
  FrameMatches all(frames.size());
  std::unordered_map<std::int64_t, std::int64_t> prev;  // gt id -> track id in the previous frame
  std::unordered_map<std::int64_t, std::int64_t> last;  // gt id -> track id of its last match
  struct GtLife {
    int present = 0, matched = 0, runs = 0;
    bool was_matched = false;
  };
  std::map<std::int64_t, GtLife> life;
  std::set<std::int64_t> track_ids;
  double dist_sum = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& fr = frames[f];
    for (const auto& t : fr.trk) track_ids.insert(t.id);
    std::vector<int> gt_taken(fr.gt.size(), -1), trk_taken(fr.trk.size(), -1);
    auto& ms = all[f];
    // 1. Keep the previous correspondences that are still valid (B&S 2008, step 1).
    for (std::size_t i = 0; i < fr.gt.size(); ++i) {
      const auto it = prev.find(fr.gt[i].id);
      if (it == prev.end()) continue;
      for (std::size_t j = 0; j < fr.trk.size(); ++j) {
        if (fr.trk[j].id != it->second || trk_taken[j] >= 0) continue;
        const double d = centre_dist(fr.gt[i], fr.trk[j]);
        if (d <= opt.gate_m) {
          gt_taken[i] = static_cast<int>(j);
          trk_taken[j] = static_cast<int>(i);
          ms.push_back({static_cast<int>(i), static_cast<int>(j), d});
        }
        break;
      }
    }
    // 2. The rest by an optimal assignment within the gate.
    const std::size_t kept = ms.size();
    gated_assignment(fr.gt, fr.trk, opt.gate_m, gt_taken, trk_taken, ms);
    (void)kept;
    // 3. Count.
    prev.clear();
    std::vector<char> gt_matched(fr.gt.size(), 0);
    for (const auto& m : ms) {
      const auto gid = fr.gt[static_cast<std::size_t>(m.gt)].id, tid = fr.trk[static_cast<std::size_t>(m.trk)].id;
      const auto it = last.find(gid);
      if (it != last.end() && it->second != tid) ++r.idsw;
      last[gid] = tid;
      prev[gid] = tid;
      gt_matched[static_cast<std::size_t>(m.gt)] = 1;
      dist_sum += m.dist;
    }
    r.gt += static_cast<std::int64_t>(fr.gt.size());
    r.tp += static_cast<std::int64_t>(ms.size());
    r.fn += static_cast<std::int64_t>(fr.gt.size() - ms.size());
    r.fp += static_cast<std::int64_t>(fr.trk.size() - ms.size());
    for (std::size_t i = 0; i < fr.gt.size(); ++i) {
      auto& l = life[fr.gt[i].id];
      ++l.present;
      if (gt_matched[i]) {
        ++l.matched;
        if (!l.was_matched) ++l.runs;
      }
      l.was_matched = gt_matched[i] != 0;
    }
  }
  r.mota = r.gt > 0 ? 1.0 - static_cast<double>(r.fn + r.fp + r.idsw) / static_cast<double>(r.gt) : kNaN;
  r.motp = r.tp > 0 ? dist_sum / static_cast<double>(r.tp) : kNaN;
  r.gt_ids = static_cast<int>(life.size());
  r.track_ids = static_cast<int>(track_ids.size());
  for (const auto& [id, l] : life) {
    r.frag += std::max(0, l.runs - 1);
    const double ratio = static_cast<double>(l.matched) / std::max(1, l.present);
    if (ratio >= opt.mostly_tracked) {
      ++r.mostly_tracked;
    } else if (ratio < opt.mostly_lost) {
      ++r.mostly_lost;
    } else {
      ++r.partially_tracked;
    }
  }
  if (matches_out != nullptr) *matches_out = std::move(all);
  return r;
}

Hota hota(const std::vector<EvalFrame>& frames, const EvalOptions& opt) {
  Hota h;
  std::unordered_map<std::int64_t, int> gidx, tidx;
  for (const auto& f : frames) {
    for (const auto& g : f.gt) gidx.emplace(g.id, static_cast<int>(gidx.size()));
    for (const auto& t : f.trk) tidx.emplace(t.id, static_cast<int>(tidx.size()));
  }
  const auto G = gidx.size(), T = tidx.size();
  for (int a = 1; a <= 19; ++a) h.alpha.push_back(0.05 * a);
  const std::size_t A = h.alpha.size();
  auto sim = [&](const TruthObject& g, const TrackObject& t) { return std::max(0.0, 1.0 - centre_dist(g, t) / opt.gate_m); };
  // Pass 1: global alignment between ids (Luiten et al. 2021, eq. for A_max).
  std::vector<double> potential(G * T, 0.0), gt_count(G, 0.0), trk_count(T, 0.0);
  for (const auto& f : frames) {
    const std::size_t ng = f.gt.size(), nt = f.trk.size();
    std::vector<double> s(ng * nt), rs(ng, 0.0), cs(nt, 0.0);
    for (std::size_t i = 0; i < ng; ++i)
      for (std::size_t j = 0; j < nt; ++j) {
        s[i * nt + j] = sim(f.gt[i], f.trk[j]);
        rs[i] += s[i * nt + j];
        cs[j] += s[i * nt + j];
      }
    for (std::size_t i = 0; i < ng; ++i) {
      const auto gi = static_cast<std::size_t>(gidx[f.gt[i].id]);
      gt_count[gi] += 1;
      for (std::size_t j = 0; j < nt; ++j) {
        const double den = rs[i] + cs[j] - s[i * nt + j];
        if (den > 1e-12) potential[gi * T + static_cast<std::size_t>(tidx[f.trk[j].id])] += s[i * nt + j] / den;
      }
    }
    for (std::size_t j = 0; j < nt; ++j) trk_count[static_cast<std::size_t>(tidx[f.trk[j].id])] += 1;
  }
  std::vector<double> global(G * T, 0.0);
  for (std::size_t g = 0; g < G; ++g)
    for (std::size_t t = 0; t < T; ++t) {
      const double den = gt_count[g] + trk_count[t] - potential[g * T + t];
      global[g * T + t] = den > 0 ? potential[g * T + t] / den : 0.0;
    }
  // Pass 2: per frame, the assignment maximising S x global score; TP at each alpha.
  std::vector<double> tp(A, 0), fn(A, 0), fp(A, 0), loc(A, 0);
  std::vector<std::vector<double>> mc(A, std::vector<double>(G * T, 0.0));
  for (const auto& f : frames) {
    const std::size_t ng = f.gt.size(), nt = f.trk.size();
    if (ng == 0 || nt == 0) {
      for (std::size_t a = 0; a < A; ++a) {
        fn[a] += static_cast<double>(ng);
        fp[a] += static_cast<double>(nt);
      }
      continue;
    }
    std::vector<double> s(ng * nt), cost(ng * nt);
    for (std::size_t i = 0; i < ng; ++i)
      for (std::size_t j = 0; j < nt; ++j) {
        s[i * nt + j] = sim(f.gt[i], f.trk[j]);
        const auto gi = static_cast<std::size_t>(gidx[f.gt[i].id]), tj = static_cast<std::size_t>(tidx[f.trk[j].id]);
        cost[i * nt + j] = -global[gi * T + tj] * s[i * nt + j];
      }
    const auto as = assign_min_cost(cost, static_cast<int>(ng), static_cast<int>(nt), std::numeric_limits<double>::infinity());
    for (std::size_t a = 0; a < A; ++a) {
      double n = 0;
      for (std::size_t i = 0; i < ng; ++i) {
        if (as[i] < 0) continue;
        const auto j = static_cast<std::size_t>(as[i]);
        const double sv = s[i * nt + j];
        if (sv < h.alpha[a] - 1e-12) continue;
        n += 1;
        loc[a] += sv;
        mc[a][static_cast<std::size_t>(gidx[f.gt[i].id]) * T + static_cast<std::size_t>(tidx[f.trk[j].id])] += 1;
      }
      tp[a] += n;
      fn[a] += static_cast<double>(ng) - n;
      fp[a] += static_cast<double>(nt) - n;
    }
  }
  double sh = 0, sd = 0, sa = 0, sl = 0;
  int with_tp = 0;
  for (std::size_t a = 0; a < A; ++a) {
    double ass = 0;
    for (std::size_t g = 0; g < G; ++g)
      for (std::size_t t = 0; t < T; ++t) {
        const double c = mc[a][g * T + t];
        if (c > 0) ass += c * c / std::max(1.0, gt_count[g] + trk_count[t] - c);
      }
    const double assa = ass / std::max(1.0, tp[a]);
    const double den = tp[a] + fn[a] + fp[a];
    const double deta = den > 0 ? tp[a] / den : 0.0;
    const double loca = tp[a] > 0 ? loc[a] / tp[a] : 0.0;
    h.deta_a.push_back(deta);
    h.assa_a.push_back(assa);
    h.loca_a.push_back(loca);
    h.hota_a.push_back(std::sqrt(deta * assa));
    sh += h.hota_a.back();
    sd += deta;
    sa += assa;
    if (tp[a] > 0) {
      sl += loca;
      ++with_tp;
    }
  }
  const auto na = static_cast<double>(A);
  h.hota = sh / na;
  h.deta = sd / na;
  h.assa = sa / na;
  // LocA over the alphas that have true positives (undefined without any).
  h.loca = with_tp > 0 ? sl / with_tp : kNaN;
  return h;
}

Deviations deviations(const std::vector<EvalFrame>& frames, const FrameMatches& m) {
  Deviations d;
  std::vector<double> dist, dims, vel;
  std::unordered_map<std::int64_t, bool> moved;  // truth id -> moves faster than 0.3 m/s at some time
  for (const auto& f : frames) {
    for (const auto& g : f.gt) moved[g.id] = moved[g.id] || std::hypot(g.vx, g.vy) > 0.3;
  }
  std::size_t unmoved = 0, reversed = 0;
  for (std::size_t f = 0; f < frames.size() && f < m.size(); ++f) {
    for (const auto& mm : m[f]) {
      const auto& g = frames[f].gt[static_cast<std::size_t>(mm.gt)];
      const auto& t = frames[f].trk[static_cast<std::size_t>(mm.trk)];
      const double dx = t.x - g.x, dy = t.y - g.y, c = std::cos(g.yaw), s = std::sin(g.yaw);
      d.forward.push_back(dx * c + dy * s);
      d.lateral.push_back(-dx * s + dy * c);
      const double yaw_err = wrap(t.yaw - g.yaw) * 180.0 / kPi;
      if (g.cls != ObjectClass::kPedestrian) d.orientation_deg.push_back(yaw_err);
      if (g.cls == ObjectClass::kCar || g.cls == ObjectClass::kTruck || g.cls == ObjectClass::kMotorcycle) {
        d.orientation_vehicle_deg.push_back(yaw_err);
        if (moved[g.id]) {
          d.orientation_vehicle_moved_deg.push_back(yaw_err);
        } else {
          ++unmoved;
          reversed += std::abs(yaw_err) > 90.0 ? 1 : 0;
          d.orientation_vehicle_unmoved_axis_deg.push_back(std::abs(yaw_err) > 90.0 ? yaw_err - std::copysign(180.0, yaw_err)
                                                                                    : yaw_err);
        }
      } else if ((g.cls == ObjectClass::kPedestrian || g.cls == ObjectClass::kCyclist) && std::hypot(g.vx, g.vy) > 0.5) {
        d.orientation_vru_deg.push_back(yaw_err);
      }
      d.dl.push_back(t.l - g.l);
      d.dw.push_back(t.w - g.w);
      d.dh.push_back(t.h - g.h);
      dims.insert(dims.end(), {t.l - g.l, t.w - g.w, t.h - g.h});
      dist.push_back(mm.dist);
      vel.push_back(std::hypot(t.vx - g.vx, t.vy - g.vy));
      d.speed.push_back(std::hypot(t.vx, t.vy) - std::hypot(g.vx, g.vy));
    }
  }
  d.pose_rmse = rms(dist);
  d.dimension_rmse = rms(dims);
  d.length_rmse = rms(d.dl);
  d.width_rmse = rms(d.dw);
  d.height_rmse = rms(d.dh);
  d.orientation_rmse_deg = rms(d.orientation_deg);
  d.orientation_vehicle_rmse_deg = rms(d.orientation_vehicle_deg);
  d.orientation_vru_rmse_deg = rms(d.orientation_vru_deg);
  d.orientation_vehicle_moved_rmse_deg = rms(d.orientation_vehicle_moved_deg);
  d.orientation_vehicle_unmoved_axis_rmse_deg = rms(d.orientation_vehicle_unmoved_axis_deg);
  d.vehicle_unmoved_reversed_share = unmoved > 0 ? static_cast<double>(reversed) / static_cast<double>(unmoved) : kNaN;
  d.velocity_rmse = rms(vel);
  return d;
}

ClassStats classes(const std::vector<EvalFrame>& frames, const FrameMatches& m) {
  ClassStats c;
  std::map<std::int64_t, std::map<std::int64_t, int>> gt_of_track;     // track -> gt id -> frames
  std::map<std::int64_t, std::array<int, kNumClasses>> pred_of_track;  // track -> class votes
  std::map<std::int64_t, ObjectClass> cls_of_gt;
  int pairs = 0, pairs_ok = 0;
  for (std::size_t f = 0; f < frames.size() && f < m.size(); ++f) {
    for (const auto& mm : m[f]) {
      const auto& g = frames[f].gt[static_cast<std::size_t>(mm.gt)];
      const auto& t = frames[f].trk[static_cast<std::size_t>(mm.trk)];
      ++gt_of_track[t.id][g.id];
      ++pred_of_track[t.id][static_cast<std::size_t>(t.cls)];
      cls_of_gt[g.id] = g.cls;
      ++pairs;
      pairs_ok += t.cls == g.cls ? 1 : 0;
    }
  }
  for (const auto& [tid, gts] : gt_of_track) {
    const auto best_gt = std::max_element(gts.begin(), gts.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    const auto truth = cls_of_gt[best_gt->first];
    const auto& votes = pred_of_track[tid];
    const auto pred = static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    ++c.tracks;
    c.correct += pred == static_cast<std::size_t>(truth) ? 1 : 0;
    ++c.confusion[static_cast<std::size_t>(truth)][pred];
  }
  c.accuracy = c.tracks > 0 ? static_cast<double>(c.correct) / c.tracks : kNaN;
  c.frame_accuracy = pairs > 0 ? static_cast<double>(pairs_ok) / pairs : kNaN;
  return c;
}

ExistenceStats existence(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt) {
  ExistenceStats e;
  struct Acc {
    double sum = 0;
    int frames = 0, matched = 0;
    bool confirmed = false;
  };
  std::map<std::int64_t, Acc> acc;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::vector<char> matched(frames[f].trk.size(), 0);
    if (f < m.size())
      for (const auto& mm : m[f]) matched[static_cast<std::size_t>(mm.trk)] = 1;
    for (std::size_t j = 0; j < frames[f].trk.size(); ++j) {
      auto& a = acc[frames[f].trk[j].id];
      a.sum += frames[f].trk[j].existence;
      ++a.frames;
      a.matched += matched[j];
      a.confirmed = a.confirmed || confirmed(frames[f].trk[j], opt);
    }
  }
  double st = 0, sf = 0;
  for (const auto& [id, a] : acc) {
    const double mean = a.sum / a.frames;
    if (static_cast<double>(a.matched) >= opt.true_track_ratio * a.frames) {
      e.per_track_true.push_back(mean);
      st += mean;
    } else {
      e.per_track_false.push_back(mean);
      sf += mean;
      e.false_confirmed += a.confirmed ? 1 : 0;
    }
  }
  e.true_tracks = static_cast<int>(e.per_track_true.size());
  e.false_tracks = static_cast<int>(e.per_track_false.size());
  e.mean_true = e.true_tracks > 0 ? st / e.true_tracks : kNaN;
  e.mean_false = e.false_tracks > 0 ? sf / e.false_tracks : kNaN;
  return e;
}

ConfirmationStats confirmation(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt) {
  ConfirmationStats c;
  std::map<std::int64_t, std::size_t> first_seen;  // truth id -> first frame with visible_hits returns
  std::map<std::int64_t, std::size_t> first_confirmed;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& g : frames[f].gt)
      if (g.hits >= opt.visible_hits) first_seen.emplace(g.id, f);
    if (f >= m.size()) continue;
    for (const auto& mm : m[f]) {
      const auto id = frames[f].gt[static_cast<std::size_t>(mm.gt)].id;
      const auto seen = first_seen.find(id);
      if (seen != first_seen.end() && confirmed(frames[f].trk[static_cast<std::size_t>(mm.trk)], opt))
        first_confirmed.emplace(id, f);
    }
  }
  c.objects = static_cast<int>(first_seen.size());
  for (const auto& [id, f1] : first_confirmed) c.frames.push_back(static_cast<double>(f1 - first_seen[id] + 1));
  c.confirmed = static_cast<int>(c.frames.size());
  c.median = percentile(c.frames, 0.5);
  c.p90 = percentile(c.frames, 0.9);
  return c;
}

BoxOverlapStats box_overlap(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt) {
  BoxOverlapStats b;
  b.min_range_m = opt.overlap_min_range_m;
  b.max_range_m = opt.overlap_max_range_m;
  b.min_iou = opt.overlap_iou;
  std::set<std::int64_t> started, counted;  // vehicles matched to a confirmed track by now; with frames in the band
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& fr = frames[f];
    std::vector<int> match_of(fr.gt.size(), -1);
    if (f < m.size())
      for (const auto& mm : m[f]) match_of[static_cast<std::size_t>(mm.gt)] = mm.trk;
    for (std::size_t g = 0; g < fr.gt.size(); ++g) {
      const TruthObject& t = fr.gt[g];
      if (t.cls != ObjectClass::kCar && t.cls != ObjectClass::kTruck) continue;
      const int k = match_of[g];
      if (k >= 0 && confirmed(fr.trk[static_cast<std::size_t>(k)], opt)) started.insert(t.id);
      if (started.count(t.id) == 0) continue;
      const double r = std::hypot(t.x, t.y);
      if (r < opt.overlap_min_range_m || r > opt.overlap_max_range_m) continue;
      counted.insert(t.id);
      ++b.frames;
      if (k < 0) continue;
      const TrackObject& o = fr.trk[static_cast<std::size_t>(k)];
      const double iou = rectangle_iou(rectangle(t.x, t.y, t.l, t.w, t.yaw), rectangle(o.x, o.y, o.l, o.w, o.yaw));
      b.iou.push_back(iou);
      b.good += iou >= opt.overlap_iou ? 1 : 0;
    }
  }
  b.vehicles = static_cast<int>(counted.size());
  b.share = b.frames > 0 ? static_cast<double>(b.good) / b.frames : kNaN;
  b.iou_median = percentile(b.iou, 0.5);
  return b;
}

std::vector<EvalFrame> confirmed_only(std::vector<EvalFrame> frames, const EvalOptions& opt) {
  for (auto& f : frames)
    f.trk.erase(std::remove_if(f.trk.begin(), f.trk.end(), [&](const TrackObject& o) { return !confirmed(o, opt); }), f.trk.end());
  return frames;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * f : v[i];
}

LatencyStats latency(const std::vector<TrackFrame>& tracks) {
  LatencyStats l;
  for (const auto& f : tracks)
    if (std::isfinite(f.latency_ms)) l.values.push_back(f.latency_ms);
  l.frames = static_cast<int>(l.values.size());
  if (l.values.empty()) return l;
  double s = 0;
  int u50 = 0, u100 = 0;
  for (const double v : l.values) {
    s += v;
    u50 += v < 50.0 ? 1 : 0;
    u100 += v < 100.0 ? 1 : 0;
  }
  const auto n = static_cast<double>(l.values.size());
  l.mean = s / n;
  l.p50 = percentile(l.values, 0.50);
  l.p90 = percentile(l.values, 0.90);
  l.p95 = percentile(l.values, 0.95);
  l.p99 = percentile(l.values, 0.99);
  l.max = *std::max_element(l.values.begin(), l.values.end());
  l.under_50 = u50 / n;
  l.under_100 = u100 / n;
  return l;
}

IdStats id_stats(const std::vector<EvalFrame>& frames, const FrameMatches& m, const EvalOptions& opt, double period_s) {
  IdStats s;
  std::map<std::int64_t, int> visible;
  std::map<std::int64_t, std::set<std::int64_t>> tracks_of;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const auto& g : frames[f].gt) {
      auto& v = visible[g.id];
      v += g.hits >= opt.visible_hits ? 1 : 0;
    }
    if (f < m.size())
      for (const auto& mm : m[f])
        tracks_of[frames[f].gt[static_cast<std::size_t>(mm.gt)].id].insert(frames[f].trk[static_cast<std::size_t>(mm.trk)].id);
  }
  for (const auto& [id, n] : visible) {
    const bool long_enough = n * period_s >= opt.visible_s - 1e-9;
    const auto it = tracks_of.find(id);
    if (long_enough && it == tracks_of.end()) {
      ++s.missed_objects;
      s.missed_ids.push_back(id);
    }
    if (it != tracks_of.end() && it->second.size() > 1) ++s.broken;
  }
  return s;
}

EvalResult evaluate(const std::vector<TruthFrame>& truth, const std::vector<TrackFrame>& tracks, const EvalOptions& opt) {
  EvalResult r;
  r.period_s = median_step(truth);
  const auto frames = align_frames(truth, tracks, opt, r.period_s);
  r.frames = static_cast<int>(frames.size());
  for (const auto& f : frames) r.frames_without_tracks += f.has_tracks ? 0 : 1;
  FrameMatches m;
  r.clear = clear_mot(frames, opt, &m);
  r.clear_confirmed = clear_mot(confirmed_only(frames, opt), opt);
  r.confirm = confirmation(frames, m, opt);
  r.hota = hota(frames, opt);
  r.dev = deviations(frames, m);
  r.cls = classes(frames, m);
  r.ex = existence(frames, m, opt);
  r.lat = latency(tracks);
  r.ids = id_stats(frames, m, opt, r.period_s);
  r.overlap = box_overlap(frames, m, opt);
  return r;
}

}  // namespace rt::eval
