#include "eval/plots.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace rt::eval {
namespace {
constexpr double kPi = 3.14159265358979323846;

struct Rgb {
  double r, g, b;
};

// A distinct colour per track id (golden-angle hues).
Rgb id_colour(std::int64_t id) {
  const double h = std::fmod(static_cast<double>(id) * 137.508, 360.0) / 60.0;
  const double c = 0.75, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = 0.15;
  Rgb o{0, 0, 0};
  switch (static_cast<int>(h)) {
    case 0: o = {c, x, 0}; break;
    case 1: o = {x, c, 0}; break;
    case 2: o = {0, c, x}; break;
    case 3: o = {0, x, c}; break;
    case 4: o = {x, 0, c}; break;
    default: o = {c, 0, x}; break;
  }
  return {o.r + m, o.g + m, o.b + m};
}

double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= f * p) return f * p;
  return 10 * p;
}

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h) {
    surf_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cr_ = cairo_create(surf_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surf_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  void save(const std::string& path) {
    if (cairo_surface_write_to_png(surf_, path.c_str()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(path + ": cannot write the PNG");
  }
  void text(double x, double y, const std::string& s, double size, double align = 0.0, double r = 0, double g = 0, double b = 0) {
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_set_source_rgb(cr_, r, g, b);
    cairo_move_to(cr_, x - align * e.x_advance, y);
    cairo_show_text(cr_, s.c_str());
  }
  void vtext(double x, double y, const std::string& s, double size) {
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, -kPi / 2);
    text(0, 0, s, size, 0.5);
    cairo_restore(cr_);
  }

 private:
  int w_, h_;
  cairo_surface_t* surf_;
  cairo_t* cr_;
};

// A plot area with data ranges, ticks and labels.
struct Axes {
  Canvas& c;
  double px0, py0, pw, ph;  // pixel rectangle
  double x0, x1, y0, y1;    // data ranges
  double X(double x) const { return px0 + (x - x0) / (x1 - x0) * pw; }
  double Y(double y) const { return py0 + ph - (y - y0) / (y1 - y0) * ph; }
  void frame(const std::string& title, const std::string& xl, const std::string& yl, bool xticks = true) {
    cairo_t* cr = c.cr();
    cairo_set_line_width(cr, 1);
    char b[64];
    const double ys = nice_step(y1 - y0, 6);
    for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-9; v += ys) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, px0, Y(v));
      cairo_line_to(cr, px0 + pw, Y(v));
      cairo_stroke(cr);
      std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
      c.text(px0 - 6, Y(v) + 4, b, 12, 1.0);
    }
    if (xticks) {
      const double xs = nice_step(x1 - x0, 8);
      for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9; v += xs) {
        cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
        cairo_move_to(cr, X(v), py0);
        cairo_line_to(cr, X(v), py0 + ph);
        cairo_stroke(cr);
        std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
        c.text(X(v), py0 + ph + 16, b, 12, 0.5);
      }
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_rectangle(cr, px0, py0, pw, ph);
    cairo_stroke(cr);
    c.text(px0 + pw / 2, py0 - 10, title, 15, 0.5);
    c.text(px0 + pw / 2, py0 + ph + 36, xl, 13, 0.5);
    c.vtext(px0 - 44, py0 + ph / 2, yl, 13);
  }
  void clip() {
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), px0, py0, pw, ph);
    cairo_clip(c.cr());
  }
  void unclip() { cairo_restore(c.cr()); }
};

void box_plot(Axes& ax, double xc, double half, const std::vector<double>& v, Rgb col) {
  if (v.empty()) return;
  const double q1 = percentile(v, 0.25), q2 = percentile(v, 0.5), q3 = percentile(v, 0.75);
  const double iqr = q3 - q1;
  double lo = q1, hi = q3;
  for (const double x : v) {
    if (x >= q1 - 1.5 * iqr) lo = std::min(lo, x);
    if (x <= q3 + 1.5 * iqr) hi = std::max(hi, x);
  }
  cairo_t* cr = ax.c.cr();
  cairo_set_line_width(cr, 1.5);
  cairo_set_source_rgba(cr, col.r, col.g, col.b, 0.35);
  cairo_rectangle(cr, ax.X(xc - half), ax.Y(q3), ax.X(xc + half) - ax.X(xc - half), ax.Y(q1) - ax.Y(q3));
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, col.r * 0.6, col.g * 0.6, col.b * 0.6);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 2.5);
  cairo_move_to(cr, ax.X(xc - half), ax.Y(q2));
  cairo_line_to(cr, ax.X(xc + half), ax.Y(q2));
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1.2);
  for (const auto& [a, b] : {std::pair{q3, hi}, std::pair{q1, lo}}) {
    cairo_move_to(cr, ax.X(xc), ax.Y(a));
    cairo_line_to(cr, ax.X(xc), ax.Y(b));
    cairo_move_to(cr, ax.X(xc - half / 2), ax.Y(b));
    cairo_line_to(cr, ax.X(xc + half / 2), ax.Y(b));
  }
  cairo_stroke(cr);
  // Outliers as small dots (at most a few hundred).
  int drawn = 0;
  for (const double x : v) {
    if ((x < lo || x > hi) && drawn++ < 300) {
      cairo_arc(cr, ax.X(xc), ax.Y(std::clamp(x, ax.y0, ax.y1)), 1.6, 0, 2 * kPi);
      cairo_fill(cr);
    }
  }
}

void deviation_panel(Canvas& c, double px, double pw, const std::string& title, const std::string& unit,
                     const std::vector<std::pair<std::string, const std::vector<double>*>>& series) {
  double lo = 0, hi = 0;
  for (const auto& [name, v] : series) {
    if (v->empty()) continue;
    const double q1 = percentile(*v, 0.25), q3 = percentile(*v, 0.75), iqr = q3 - q1;
    lo = std::min(lo, std::max(percentile(*v, 0.01), q1 - 3 * iqr));
    hi = std::max(hi, std::min(percentile(*v, 0.99), q3 + 3 * iqr));
  }
  if (hi - lo < 1e-6) {
    lo = -1;
    hi = 1;
  }
  const double pad = 0.08 * (hi - lo);
  Axes ax{c, px, 60, pw, 420, 0, static_cast<double>(series.size()), lo - pad, hi + pad};
  ax.frame(title, "", unit, false);
  ax.clip();
  cairo_set_source_rgb(c.cr(), 0.5, 0.5, 0.5);
  cairo_set_line_width(c.cr(), 1);
  cairo_move_to(c.cr(), ax.px0, ax.Y(0));
  cairo_line_to(c.cr(), ax.px0 + pw, ax.Y(0));
  cairo_stroke(c.cr());
  const Rgb cols[] = {{0.2, 0.45, 0.8}, {0.85, 0.45, 0.1}, {0.2, 0.65, 0.3}};
  for (std::size_t i = 0; i < series.size(); ++i)
    box_plot(ax, static_cast<double>(i) + 0.5, 0.28, *series[i].second, cols[i % 3]);
  ax.unclip();
  for (std::size_t i = 0; i < series.size(); ++i) {
    char b[96];
    std::snprintf(b, sizeof b, "%s (n=%zu)", series[i].first.c_str(), series[i].second->size());
    c.text(ax.X(static_cast<double>(i) + 0.5), ax.py0 + ax.ph + 18, b, 12, 0.5);
  }
}

void histogram(Axes& ax, const std::vector<double>& v, double bin, Rgb col, double alpha, double offset_frac, double width_frac) {
  std::map<long, int> counts;
  for (const double x : v) ++counts[static_cast<long>(std::floor(x / bin))];
  cairo_t* cr = ax.c.cr();
  for (const auto& [k, n] : counts) {
    const double x0 = static_cast<double>(k) * bin + offset_frac * bin;
    cairo_set_source_rgba(cr, col.r, col.g, col.b, alpha);
    cairo_rectangle(cr, ax.X(x0), ax.Y(n), ax.X(x0 + width_frac * bin) - ax.X(x0), ax.Y(0) - ax.Y(n));
    cairo_fill(cr);
  }
}

int max_count(const std::vector<double>& v, double bin) {
  std::map<long, int> counts;
  int m = 0;
  for (const double x : v) m = std::max(m, ++counts[static_cast<long>(std::floor(x / bin))]);
  return m;
}

void fov_wedge(cairo_t* cr, const Axes& ax, double fov_deg, double range) {
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1);
  const double h = fov_deg * kPi / 360.0;
  cairo_move_to(cr, ax.X(0), ax.Y(0));
  cairo_line_to(cr, ax.X(range * std::cos(h)), ax.Y(range * std::sin(h)));
  for (int i = 0; i <= 60; ++i) {
    const double a = h - 2 * h * i / 60.0;
    cairo_line_to(cr, ax.X(range * std::cos(a)), ax.Y(range * std::sin(a)));
  }
  cairo_close_path(cr);
  cairo_stroke(cr);
}

}  // namespace

std::vector<std::string> write_plots(const std::string& dir, const std::vector<TruthFrame>& truth,
                                     const std::vector<TrackFrame>& tracks, const EvalResult& r) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  // 1. Bird's-eye trajectories.
  {
    std::map<std::int64_t, std::vector<std::pair<double, double>>> gt, tr;
    double x0 = -2, x1 = 32, y0 = -26, y1 = 26;
    for (const auto& f : truth)
      for (const auto& o : f.objects)
        if (o.hits > 0) gt[o.id].emplace_back(o.x, o.y);
    for (const auto& f : tracks)
      for (const auto& o : f.objects) tr[o.id].emplace_back(o.x, o.y);
    Canvas c(1000, 900);
    // Equal scale on both axes.
    const double pw = 860, ph = 780;
    const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph;
    if (sx > sy) {
      const double m = 0.5 * (y0 + y1), half = 0.5 * ph * sx;
      y0 = m - half;
      y1 = m + half;
    } else {
      const double m = 0.5 * (x0 + x1), half = 0.5 * pw * sy;
      x0 = m - half;
      x1 = m + half;
    }
    Axes ax{c, 90, 50, pw, ph, x0, x1, y0, y1};
    ax.frame("Trajectories: truth (grey, where observed) and tracks (coloured)", "x [m] (base frame)", "y [m]");
    ax.clip();
    cairo_t* cr = c.cr();
    fov_wedge(cr, ax, 120, 30);
    auto poly = [&](const std::vector<std::pair<double, double>>& p) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (i == 0) {
          cairo_move_to(cr, ax.X(p[i].first), ax.Y(p[i].second));
        } else {
          cairo_line_to(cr, ax.X(p[i].first), ax.Y(p[i].second));
        }
      }
      cairo_stroke(cr);
    };
    cairo_set_line_width(cr, 5);
    cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.35);
    for (const auto& [id, p] : gt) poly(p);
    cairo_set_line_width(cr, 1.6);
    for (const auto& [id, p] : tr) {
      const auto col = id_colour(id);
      cairo_set_source_rgb(cr, col.r, col.g, col.b);
      poly(p);
    }
    ax.unclip();
    char b[160];
    std::snprintf(b, sizeof b, "%d truth objects, %d track ids, MOTA %.3f, HOTA %.3f", r.clear.gt_ids, r.clear.track_ids,
                  r.clear.mota, r.hota.hota);
    c.text(90, 885, b, 13);
    files.push_back(dir + "/trajectories.png");
    c.save(files.back());
  }
  // 2. Box plots of the deviations.
  {
    Canvas c(1200, 560);
    deviation_panel(c, 80, 300, "Position (track - truth)", "[m]", {{"forward", &r.dev.forward}, {"lateral", &r.dev.lateral}});
    deviation_panel(c, 470, 200, "Orientation", "[deg]", {{"yaw", &r.dev.orientation_deg}});
    deviation_panel(c, 760, 400, "Dimensions (track - truth)", "[m]",
                    {{"length", &r.dev.dl}, {"width", &r.dev.dw}, {"height", &r.dev.dh}});
    files.push_back(dir + "/deviations.png");
    c.save(files.back());
  }
  // 3. Latency histogram with the 100 ms deadline.
  if (!r.lat.values.empty()) {
    Canvas c(1000, 520);
    const double bin = 2.0;
    const double xmax = std::max(120.0, std::ceil(r.lat.max / 10.0) * 10.0 + 10.0);
    Axes ax{c, 90, 50, 860, 380, 0, xmax, 0, std::max(1.0, max_count(r.lat.values, bin) * 1.1)};
    ax.frame("Latency: sensor stamp to published object list", "latency [ms] (bins of 2 ms)", "frames");
    ax.clip();
    histogram(ax, r.lat.values, bin, {0.2, 0.45, 0.8}, 0.85, 0.05, 0.9);
    cairo_t* cr = c.cr();
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, ax.X(100), ax.py0);
    cairo_line_to(cr, ax.X(100), ax.py0 + ax.ph);
    cairo_stroke(cr);
    ax.unclip();
    c.text(ax.X(100) - 6, ax.py0 + 20, "100 ms deadline", 13, 1.0, 0.85, 0.1, 0.1);
    char b[200];
    std::snprintf(b, sizeof b, "%d frames: mean %.1f ms, p95 %.1f ms, p99 %.1f ms, max %.1f ms; %.2f %% under 100 ms",
                  r.lat.frames, r.lat.mean, r.lat.p95, r.lat.p99, r.lat.max, 100.0 * r.lat.under_100);
    c.text(90, 505, b, 13);
    files.push_back(dir + "/latency.png");
    c.save(files.back());
  }
  // 4. Existence of true against false tracks.
  {
    Canvas c(1000, 520);
    const double bin = 0.05;
    const int m = std::max({1, max_count(r.ex.per_track_true, bin), max_count(r.ex.per_track_false, bin)});
    Axes ax{c, 90, 50, 860, 380, 0, 1, 0, m * 1.15};
    ax.frame("Mean existence probability per track", "existence [0, 1] (bins of 0.05)", "tracks");
    ax.clip();
    histogram(ax, r.ex.per_track_true, bin, {0.2, 0.65, 0.3}, 0.85, 0.05, 0.42);
    histogram(ax, r.ex.per_track_false, bin, {0.85, 0.25, 0.2}, 0.85, 0.53, 0.42);
    ax.unclip();
    char b[200];
    std::snprintf(b, sizeof b, "true tracks: %d, mean %.2f", r.ex.true_tracks, r.ex.mean_true);
    c.text(110, 80, b, 13, 0.0, 0.1, 0.5, 0.2);
    std::snprintf(b, sizeof b, "false tracks: %d, mean %.2f", r.ex.false_tracks, r.ex.mean_false);
    c.text(110, 100, b, 13, 0.0, 0.75, 0.2, 0.15);
    files.push_back(dir + "/existence.png");
    c.save(files.back());
  }
  return files;
}

namespace {

// Zones tinted by kind, lines with their counted direction, a label each
// (name and counts); events as crosses with their value; approaches listed
// top left.
template <class Proj> void draw_traffic(cairo_t* cr, Proj P, const TrafficTimeline& tl, std::size_t frame, double stamp) {
  const std::vector<std::string>* labels = frame < tl.labels.size() ? &tl.labels[frame] : nullptr;
  auto label_of = [&](std::size_t i) { return labels != nullptr && i < labels->size() ? (*labels)[i] : tl.zones[i].name; };
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  double legend_y = 66;
  std::vector<std::pair<double, double>> placed;  // label anchors so far [px]
  for (std::size_t i = 0; i < tl.zones.size(); ++i) {
    const TrafficZoneView& z = tl.zones[i];
    const std::string text = label_of(i);
    if (z.kind == "approach") {
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.45);
      cairo_move_to(cr, 90, legend_y);
      cairo_show_text(cr, text.c_str());
      legend_y += 14;
      continue;
    }
    if (z.vertices.size() < 2) continue;
    double cx = 0.0, cy = 0.0;
    for (std::size_t k = 0; k < z.vertices.size(); ++k) {
      auto [px, py] = P(z.vertices[k][0], z.vertices[k][1]);
      if (k == 0) cairo_move_to(cr, px, py);
      else cairo_line_to(cr, px, py);
      cx += z.vertices[k][0];
      cy += z.vertices[k][1];
    }
    cx /= static_cast<double>(z.vertices.size());
    cy /= static_cast<double>(z.vertices.size());
    if (z.kind == "line") {
      cairo_set_source_rgb(cr, 0.1, 0.3, 0.85);
      cairo_set_line_width(cr, 3);
      cairo_stroke(cr);
    } else {
      cairo_close_path(cr);
      if (z.kind == "crosswalk") cairo_set_source_rgba(cr, 0.9, 0.9, 0.2, 0.25);
      else if (z.kind == "stop_area") cairo_set_source_rgba(cr, 0.9, 0.3, 0.1, 0.15);
      else if (z.kind == "carriageway") cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.10);
      else cairo_set_source_rgba(cr, 0.2, 0.4, 0.9, 0.10);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.2, 0.3, 0.6, 0.6);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
    }
    if (z.directed) {  // the direction of travel, 1.5 m
      const double hx = std::cos(z.heading), hy = std::sin(z.heading);
      auto [tx, ty] = P(cx - 0.75 * hx, cy - 0.75 * hy);
      auto [ex, ey] = P(cx + 0.75 * hx, cy + 0.75 * hy);
      cairo_set_source_rgb(cr, 0.1, 0.3, 0.85);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, tx, ty);
      cairo_line_to(cr, ex, ey);
      cairo_stroke(cr);
      const double a = std::atan2(ey - ty, ex - tx);
      cairo_move_to(cr, ex, ey);
      cairo_line_to(cr, ex - 7 * std::cos(a - 0.45), ey - 7 * std::sin(a - 0.45));
      cairo_line_to(cr, ex - 7 * std::cos(a + 0.45), ey - 7 * std::sin(a + 0.45));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    auto [lx, ly] = P(cx, cy);
    // Zones sharing a centre (a stop area in its lane): each label a line lower.
    double shift = 0.0;
    for (const auto& q : placed)
      if (std::abs(q.first - lx) < 160.0 && std::abs(q.second - ly) < 8.0) shift += 13.0;
    placed.emplace_back(lx, ly);
    cairo_set_source_rgb(cr, 0.1, 0.2, 0.5);
    cairo_move_to(cr, lx + 6, ly + shift + (z.kind == "line" ? -6 : 12));
    cairo_show_text(cr, text.c_str());
  }
  for (const TrafficEventView& e : tl.events) {
    if (e.t > stamp + 1e-6) continue;
    const double alpha = stamp - e.t <= 3.0 ? 1.0 : 0.35;
    auto [px, py] = P(e.x, e.y);
    cairo_set_source_rgba(cr, 0.85, 0.05, 0.05, alpha);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, px - 7, py - 7);
    cairo_line_to(cr, px + 7, py + 7);
    cairo_move_to(cr, px + 7, py - 7);
    cairo_line_to(cr, px - 7, py + 7);
    cairo_stroke(cr);
    cairo_move_to(cr, px + 9, py + 4);
    cairo_show_text(cr, e.label.c_str());
  }
}

}  // namespace

void draw_frame_png(const std::string& path, const FrameView& v, int width_px) {
  double x0 = v.x_min, x1 = v.x_max, y0 = v.y_min, y1 = v.y_max;
  // Base frame seen from above with +x up the page and +y to the left, as a
  // driver in front of the sensor would see it on a map.
  const double pw = width_px - 120.0;
  const double ph = pw * (x1 - x0) / (y1 - y0);
  Canvas c(width_px, static_cast<int>(ph) + 110);
  // Axes over (-y, x): horizontal = -y, vertical = x.
  Axes ax{c, 80, 50, pw, ph, -y1, -y0, x0, x1};
  ax.frame(v.title.empty() ? std::string("frame") : v.title, "-y [m] (left of the sensor is left)", "x [m]");
  ax.clip();
  cairo_t* cr = c.cr();
  auto P = [&](double x, double y) { return std::pair{ax.X(-y), ax.Y(x)}; };
  // Wedge.
  {
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 1);
    const double h = v.fov_deg * kPi / 360.0;
    auto [ox, oy] = P(0, 0);
    cairo_move_to(cr, ox, oy);
    for (int i = 0; i <= 60; ++i) {
      const double a = -h + 2 * h * i / 60.0;
      auto [px, py] = P(v.range_m * std::cos(a), v.range_m * std::sin(a));
      cairo_line_to(cr, px, py);
    }
    cairo_close_path(cr);
    cairo_stroke(cr);
  }
  // Lanes: faint green polygons, an arrow along each one's direction of travel.
  for (const LaneView& lane : v.lanes) {
    if (lane.vertices.size() < 3) continue;
    double cx = 0.0, cy = 0.0;
    for (std::size_t i = 0; i < lane.vertices.size(); ++i) {
      auto [px, py] = P(lane.vertices[i][0], lane.vertices[i][1]);
      if (i == 0) {
        cairo_move_to(cr, px, py);
      } else {
        cairo_line_to(cr, px, py);
      }
      cx += lane.vertices[i][0];
      cy += lane.vertices[i][1];
    }
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 0.3, 0.7, 0.3, 0.12);
    cairo_fill(cr);
    cx /= static_cast<double>(lane.vertices.size());
    cy /= static_cast<double>(lane.vertices.size());
    const double len = 0.7, hx = std::cos(lane.heading), hy = std::sin(lane.heading);
    auto [tx, ty] = P(cx - 0.5 * len * hx, cy - 0.5 * len * hy);
    auto [hx1, hy1] = P(cx + 0.5 * len * hx, cy + 0.5 * len * hy);
    cairo_set_source_rgba(cr, 0.2, 0.55, 0.2, 0.8);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, tx, ty);
    cairo_line_to(cr, hx1, hy1);
    cairo_stroke(cr);
    cairo_arc(cr, hx1, hy1, 1.8, 0, 2 * kPi);
    cairo_fill(cr);
  }
  // Points: the ground (z < 0.25 m) faint blue-grey, everything above from orange
  // (low) to dark red (3 m and up), so objects stand out from the road.
  for (std::size_t i = 0; i + 2 < v.points.size(); i += 3) {
    const double z = v.points[i + 2];
    auto [px, py] = P(v.points[i], v.points[i + 1]);
    if (z < 0.25) {
      cairo_set_source_rgba(cr, 0.55, 0.6, 0.8, 0.5);
      cairo_rectangle(cr, px - 0.7, py - 0.7, 1.4, 1.4);
    } else {
      const double t = std::clamp((z - 0.25) / 2.75, 0.0, 1.0);
      cairo_set_source_rgba(cr, 0.95 - 0.4 * t, 0.55 - 0.5 * t, 0.1, 0.8);
      cairo_rectangle(cr, px - 1.0, py - 1.0, 2.0, 2.0);
    }
    cairo_fill(cr);
  }
  if (v.traffic != nullptr) draw_traffic(cr, P, *v.traffic, v.traffic_frame, v.stamp);
  auto box = [&](double x, double y, double l, double w, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    const double cx[4] = {l / 2, l / 2, -l / 2, -l / 2}, cy[4] = {w / 2, -w / 2, -w / 2, w / 2};
    for (int i = 0; i < 4; ++i) {
      auto [px, py] = P(x + cs * cx[i] - sn * cy[i], y + sn * cx[i] + cs * cy[i]);
      if (i == 0) {
        cairo_move_to(cr, px, py);
      } else {
        cairo_line_to(cr, px, py);
      }
    }
    cairo_close_path(cr);
    cairo_stroke(cr);
    auto [ax0, ay0] = P(x, y);
    auto [ax1, ay1] = P(x + cs * l / 2, y + sn * l / 2);
    cairo_move_to(cr, ax0, ay0);
    cairo_line_to(cr, ax1, ay1);
    cairo_stroke(cr);
  };
  if (v.truth != nullptr) {
    const double dash[] = {5.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, 0.1, 0.6, 0.2);
    for (const auto& o : v.truth->objects) box(o.x, o.y, o.l, o.w, o.yaw);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  if (v.tracks != nullptr) {
    for (const auto& o : v.tracks->objects) {
      const auto col = id_colour(o.id);
      cairo_set_source_rgb(cr, col.r, col.g, col.b);
      cairo_set_line_width(cr, 2);
      box(o.x, o.y, std::max(o.l, 0.2), std::max(o.w, 0.2), o.yaw);
      // Velocity arrow: 1 s ahead.
      auto [sx, sy] = P(o.x, o.y);
      auto [ex, ey] = P(o.x + o.vx, o.y + o.vy);
      if (std::hypot(o.vx, o.vy) > 0.2) {
        cairo_move_to(cr, sx, sy);
        cairo_line_to(cr, ex, ey);
        cairo_stroke(cr);
        const double a = std::atan2(ey - sy, ex - sx);
        cairo_move_to(cr, ex, ey);
        cairo_line_to(cr, ex - 9 * std::cos(a - 0.4), ey - 9 * std::sin(a - 0.4));
        cairo_line_to(cr, ex - 9 * std::cos(a + 0.4), ey - 9 * std::sin(a + 0.4));
        cairo_close_path(cr);
        cairo_fill(cr);
      }
      char b[64];
      std::snprintf(b, sizeof b, "%lld %s", static_cast<long long>(o.id), class_name(o.cls));
      c.text(sx + 8, sy - 8, b, 12, 0.0, col.r * 0.7, col.g * 0.7, col.b * 0.7);
    }
  }
  ax.unclip();
  c.text(80, ph + 100,
         "points: ground blue-grey, above 0.25 m orange (low) to red (3 m); solid: tracks (id, class, velocity arrow = 1 s); "
         "dashed green: truth",
         12);
  c.save(path);
}

}  // namespace rt::eval
