#include "track/classifier.hpp"

#include <algorithm>
#include <cmath>

#include "core/portable_math.hpp"

namespace rt {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kOther = static_cast<int>(ObjectClass::kOther);

double normal_pdf(double x, double mu, double var) noexcept {
  return std::exp(-0.5 * (x - mu) * (x - mu) / var) / std::sqrt(2.0 * kPi * var);
}

void normalise(ClassVector& c) noexcept {
  double s = 0.0;
  for (double v : c) s += v;
  if (!(s > 0.0)) {
    c = {};
    c[kOther] = 1.0;
    return;
  }
  for (double& v : c) v /= s;
}
}  // namespace

ClassVector classify_dimension(const TrackingConfig& cfg, int dim, double d, double d_std, bool lower_bound) noexcept {
  ClassVector p{};
  for (int j = 0; j < kOther; ++j) {
    const ClassPrior& c = cfg.class_priors[static_cast<std::size_t>(j)];
    const double mu = dim == 0 ? c.length_mean : (dim == 1 ? c.width_mean : c.height_mean);
    const double sd = dim == 0 ? c.length_std : (dim == 1 ? c.width_std : c.height_std);
    const double var = sd * sd + d_std * d_std;
    p[static_cast<std::size_t>(j)] = lower_bound ? 0.5 * rt::erfc((d - mu) / std::sqrt(2.0 * var)) : normal_pdf(d, mu, var);
  }
  // Other: uniform over [0, d_max] of that dimension (its density, or P(D >= d)).
  const double d_max = cfg.dim_max[static_cast<std::size_t>(dim)] > 0.0 ? cfg.dim_max[static_cast<std::size_t>(dim)] : 1.0;
  p[kOther] = lower_bound ? std::clamp(1.0 - d / d_max, 0.0, 1.0) : cfg.other_density_scale / d_max;
  normalise(p);  // Bayes with uniform class priors: divide by the marginal
  return p;
}

ClassVector classify(const TrackingConfig& cfg, double l, double l_std, double w, double w_std, double speed, double h,
                     double h_std, bool length_hidden, bool min_speed_applies) noexcept {
  const ClassVector pl = classify_dimension(cfg, 0, l, l_std, length_hidden);
  const ClassVector pw = classify_dimension(cfg, 1, w, w_std);
  ClassVector c{};
  for (std::size_t j = 0; j < c.size(); ++j) c[j] = pl[j] * pw[j];
  if (h >= 0.0) {
    const ClassVector ph = classify_dimension(cfg, 2, h, h_std);
    for (std::size_t j = 0; j < c.size(); ++j) c[j] *= ph[j];
  }
  if (speed >= 0.0) {
    for (int j = 0; j < kOther; ++j) {
      const double vmax = cfg.class_priors[static_cast<std::size_t>(j)].max_speed;
      c[static_cast<std::size_t>(j)] *= 1.0 / (1.0 + std::exp((speed - vmax) / 0.5));  // 0.5 m/s soft edge
      const double vmin = cfg.class_priors[static_cast<std::size_t>(j)].min_speed;
      if (length_hidden && min_speed_applies && vmin > 0.0)
        c[static_cast<std::size_t>(j)] *= 1.0 / (1.0 + std::exp((vmin - speed) / 0.5));
    }
  }
  normalise(c);
  return c;
}

void smooth_classes(ClassVector& smoothed, const ClassVector& instant, double beta) noexcept {
  for (std::size_t j = 0; j < smoothed.size(); ++j) smoothed[j] = beta * smoothed[j] + (1.0 - beta) * instant[j];
  normalise(smoothed);
}

ObjectClass argmax_class(const ClassVector& c) noexcept {
  std::size_t best = static_cast<std::size_t>(kOther);
  for (std::size_t j = 0; j < c.size(); ++j) {
    if (c[j] > c[best]) best = j;
  }
  return static_cast<ObjectClass>(best);
}

double expected_extent(const TrackingConfig& cfg, const ClassVector& weights, int dim, double at_least) noexcept {
  ClassVector c = weights;
  normalise(c);
  double e = c[kOther] * at_least;
  for (int j = 0; j < kOther; ++j) {
    const ClassPrior& p = cfg.class_priors[static_cast<std::size_t>(j)];
    const double mu = dim == 0 ? p.length_mean : p.width_mean;
    const double sd = dim == 0 ? p.length_std : p.width_std;
    const double a = (at_least - mu) / sd;
    // Beyond 8 sigma the tail's mean is at_least itself (and the ratio underflows).
    const double tail = a > 8.0 ? at_least : mu + sd * normal_pdf(a, 0.0, 1.0) / (0.5 * rt::erfc(a / std::sqrt(2.0)));
    e += c[static_cast<std::size_t>(j)] * std::max(tail, at_least);
  }
  return e;
}

}  // namespace rt
