// The paper's state filter (section "State fusion"): x = [px py vx vy θ ω],
// z = [px py θ], constant velocity and constant yaw rate plus a known input
// u = [ax ay ω̇] through B, Q = B W Bᵀ (discretised Wiener process). The model
// is linear, so this is a linear Kalman filter; angles are wrapped in the
// innovation and the covariance update uses the Joseph form and is
// re-symmetrised, which keeps P symmetric positive definite.
#pragma once

#include <Eigen/Core>

namespace rt {

using State6 = Eigen::Matrix<double, 6, 1>;
using Cov6 = Eigen::Matrix<double, 6, 6>;

struct MotionNoise {
  double q_ax = 4.0;       // [m^2/s^4]
  double q_ay = 4.0;       // [m^2/s^4]
  double q_yaw_acc = 1.0;  // [rad^2/s^4]
};

// Predicts (x, P) by dt [s] >= 0 with input u (ax, ay [m/s^2], ω̇ [rad/s^2]).
void kf_predict(State6& x, Cov6& P, double dt, const Eigen::Vector3d& u, const MotionNoise& w) noexcept;

// Update with position (and heading when `with_yaw`): z = (px, py, θ),
// stds r_pos [m], r_yaw [rad]. Returns the squared Mahalanobis distance of the innovation.
double kf_update(State6& x, Cov6& P, const Eigen::Vector3d& z, bool with_yaw, double r_pos, double r_yaw) noexcept;

}  // namespace rt
