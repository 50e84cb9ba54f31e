#include "track/kalman_filter.hpp"

#include <Eigen/LU>

#include "detect/box_fitting.hpp"  // wrap_angle

namespace rt {

void kf_predict(State6& x, Cov6& P, double dt, const Eigen::Vector3d& u, const MotionNoise& w) noexcept {
  if (!(dt > 0.0)) return;  // dt <= 0 never reaches the filter (see Tracker::step)
  Cov6 F = Cov6::Identity();
  F(0, 2) = dt;
  F(1, 3) = dt;
  F(4, 5) = dt;
  Eigen::Matrix<double, 6, 3> B = Eigen::Matrix<double, 6, 3>::Zero();
  const double h = 0.5 * dt * dt;
  B(0, 0) = h;
  B(1, 1) = h;
  B(2, 0) = dt;
  B(3, 1) = dt;
  B(4, 2) = h;
  B(5, 2) = dt;
  x = F * x + B * u;
  x(4) = wrap_angle(x(4));
  const Eigen::Vector3d wd(w.q_ax, w.q_ay, w.q_yaw_acc);
  const Cov6 Q = B * wd.asDiagonal() * B.transpose();
  P = F * P * F.transpose() + Q;
  P = 0.5 * (P + P.transpose());
}

namespace {
// The update for the first M rows of z = (px, py, θ) (M = 2: position only).
template <int M> double update_rows(State6& x, Cov6& P, const Eigen::Vector3d& z, double r_pos, double r_yaw) noexcept {
  Eigen::Matrix<double, M, 6> H = Eigen::Matrix<double, M, 6>::Zero();
  Eigen::Matrix<double, M, M> R = Eigen::Matrix<double, M, M>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  R(0, 0) = r_pos * r_pos;
  R(1, 1) = r_pos * r_pos;
  if constexpr (M == 3) {
    H(2, 4) = 1.0;
    R(2, 2) = r_yaw * r_yaw;
  }
  Eigen::Matrix<double, M, 1> y = z.head<M>() - H * x;
  if constexpr (M == 3) y(2) = wrap_angle(y(2));  // the innovation of an angle lives on the circle
  const Eigen::Matrix<double, M, M> S = H * P * H.transpose() + R;
  const Eigen::Matrix<double, M, M> Si = S.inverse();
  const Eigen::Matrix<double, 6, M> K = P * H.transpose() * Si;
  x += K * y;
  x(4) = wrap_angle(x(4));
  const Cov6 IKH = Cov6::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
  P = 0.5 * (P + P.transpose());
  return y.dot(Si * y);
}
}  // namespace

double kf_update(State6& x, Cov6& P, const Eigen::Vector3d& z, bool with_yaw, double r_pos, double r_yaw) noexcept {
  return with_yaw ? update_rows<3>(x, P, z, r_pos, r_yaw) : update_rows<2>(x, P, z, r_pos, r_yaw);
}

}  // namespace rt
