// Size-based classification (paper, section "Classification"): per dimension
// i and class j a normal prior N(μ_j^i, σ_j^i); the likelihood of the
// estimate d̃ uses σ² = σ_j² + σ_d̃²; Bayes with the marginal over classes;
// the class vector is the product over length and width, renormalised
// (height is not used, as in the paper). "Other" has a flat likelihood (the
// project's rule, see TrackingConfig). A soft speed limit per class is the
// project's addition: a 6 m/s "pedestrian" is a cyclist.
#pragma once

#include <array>

#include "core/object_list.hpp"
#include "track/tracking_config.hpp"

namespace rt {

using ClassVector = std::array<double, kNumClasses>;

// The posterior over classes for one dimension (0 = length, 1 = width, 2 = height), uniform class priors.
// lower_bound: d is only a lower bound of the dimension; the likelihood is P(D >= d).
ClassVector classify_dimension(const TrackingConfig& cfg, int dim, double d, double d_std, bool lower_bound = false) noexcept;

// The instantaneous class vector from the estimated l and w (and speed [m/s],
// and height h [m]; < 0 to ignore either). length_hidden: l is a lower bound
// (only the front or back is seen, or the view cut it). min_speed_applies
// (with length_hidden): the classes' min_speed applies, because the track
// moves along the line of sight (TrackingConfig::hidden_length_speed).
ClassVector classify(const TrackingConfig& cfg, double l, double l_std, double w, double w_std, double speed, double h = -1.0,
                     double h_std = 0.0, bool length_hidden = false, bool min_speed_applies = true) noexcept;

// Temporal smoothing of the class vector: c_s <- β c_s + (1 - β) c.
void smooth_classes(ClassVector& smoothed, const ClassVector& instant, double beta) noexcept;

ObjectClass argmax_class(const ClassVector& c) noexcept;

// The expected size [m] of dimension `dim` (0 = length, 1 = width) of an
// object of which at least `at_least` [m] is seen, its far end hidden: over
// the classes of `c`, the mean of each class's prior truncated below
// at_least, E[D | D >= at_least] = mu + sigma phi(a) / (1 - Phi(a)),
// a = (at_least - mu) / sigma; "other" (no prior) contributes what is seen.
// `weights` need not sum to 1 (they are normalised).
double expected_extent(const TrackingConfig& cfg, const ClassVector& weights, int dim, double at_least) noexcept;

}  // namespace rt
