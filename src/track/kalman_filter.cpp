#include "track/kalman_filter.hpp"

#include <Eigen/Cholesky>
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

double kf_update(State6& x, Cov6& P, const Eigen::Vector3d& z, bool with_yaw, double r_pos, double r_yaw) noexcept {
  if (with_yaw) {
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H(0, 0) = 1.0;
    H(1, 1) = 1.0;
    H(2, 4) = 1.0;
    Eigen::Vector3d y = z - H * x;
    y(2) = wrap_angle(y(2));  // the innovation of an angle lives on the circle
    Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
    R(0, 0) = r_pos * r_pos;
    R(1, 1) = r_pos * r_pos;
    R(2, 2) = r_yaw * r_yaw;
    const Eigen::Matrix3d S = H * P * H.transpose() + R;
    const Eigen::Matrix3d Si = S.inverse();
    const Eigen::Matrix<double, 6, 3> K = P * H.transpose() * Si;
    x += K * y;
    x(4) = wrap_angle(x(4));
    const Cov6 IKH = Cov6::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
    P = 0.5 * (P + P.transpose());
    return y.dot(Si * y);
  }
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Vector2d y = z.head<2>() - H * x;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * (r_pos * r_pos);
  const Eigen::Matrix2d S = H * P * H.transpose() + R;
  const Eigen::Matrix2d Si = S.inverse();
  const Eigen::Matrix<double, 6, 2> K = P * H.transpose() * Si;
  x += K * y;
  x(4) = wrap_angle(x(4));
  const Cov6 IKH = Cov6::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  return y.dot(Si * y);
}

}  // namespace rt
