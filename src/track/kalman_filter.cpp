#include "track/kalman_filter.hpp"

#include <Eigen/LU>

#include "detect/box_fitting.hpp"  // wrap_angle

namespace rt {

namespace {

// The filter's matrix products, formed here rather than by Eigen: Eigen's
// vectorised products use fused multiply-adds on arm64 (NEON vfmaq_f64, an
// intrinsic that -ffp-contract=off does not reach) and separate multiplies and
// adds on x86-64 (SSE2), so the same expression rounds differently on the two
// ISAs. Here every element is a(i,0)*b(0,j) + a(i,1)*b(1,j) + ... summed in k
// order with one rounding per operation (the order of Eigen's small products),
// which gives the same bits on both.
template <int R, int K, int C>
Eigen::Matrix<double, R, C> mul(const Eigen::Matrix<double, R, K>& a, const Eigen::Matrix<double, K, C>& b) noexcept {
  Eigen::Matrix<double, R, C> c;
  for (int j = 0; j < C; ++j) {
    for (int i = 0; i < R; ++i) {
      double s = a(i, 0) * b(0, j);
      for (int k = 1; k < K; ++k) s += a(i, k) * b(k, j);
      c(i, j) = s;
    }
  }
  return c;
}

// a * bᵀ.
template <int R, int K, int C>
Eigen::Matrix<double, R, C> mul_t(const Eigen::Matrix<double, R, K>& a, const Eigen::Matrix<double, C, K>& b) noexcept {
  Eigen::Matrix<double, R, C> c;
  for (int j = 0; j < C; ++j) {
    for (int i = 0; i < R; ++i) {
      double s = a(i, 0) * b(j, 0);
      for (int k = 1; k < K; ++k) s += a(i, k) * b(j, k);
      c(i, j) = s;
    }
  }
  return c;
}

// (P + Pᵀ) / 2: element-wise, the same on both ISAs.
void symmetrise(Cov6& P) noexcept { P = 0.5 * (P + P.transpose()); }

}  // namespace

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
  x = mul(F, x) + mul(B, u);
  x(4) = wrap_angle(x(4));
  // Q = B W Bᵀ with W = diag(q_ax, q_ay, q_yaw_acc).
  Eigen::Matrix<double, 6, 3> BW = B;
  const double wd[3] = {w.q_ax, w.q_ay, w.q_yaw_acc};
  for (int k = 0; k < 3; ++k) BW.col(k) *= wd[k];
  const Cov6 Q = mul_t(BW, B);
  P = mul_t(mul(F, P), F) + Q;
  symmetrise(P);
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
  Eigen::Matrix<double, M, 1> y = z.head<M>() - mul(H, x);
  if constexpr (M == 3) y(2) = wrap_angle(y(2));  // the innovation of an angle lives on the circle
  const Eigen::Matrix<double, M, M> S = mul_t(mul(H, P), H) + R;
  const Eigen::Matrix<double, M, M> Si = S.inverse();  // cofactors: scalar operations on both ISAs
  const Eigen::Matrix<double, 6, M> K = mul(mul_t(P, H), Si);
  x += mul(K, y);
  x(4) = wrap_angle(x(4));
  const Cov6 IKH = Cov6::Identity() - mul(K, H);
  P = mul_t(mul(IKH, P), IKH) + mul_t(mul(K, R), K);  // Joseph form
  symmetrise(P);
  const Eigen::Matrix<double, M, 1> Siy = mul(Si, y);
  double d2 = y(0) * Siy(0);
  for (int i = 1; i < M; ++i) d2 += y(i) * Siy(i);
  return d2;
}
}  // namespace

double kf_update(State6& x, Cov6& P, const Eigen::Vector3d& z, bool with_yaw, double r_pos, double r_yaw) noexcept {
  return with_yaw ? update_rows<3>(x, P, z, r_pos, r_yaw) : update_rows<2>(x, P, z, r_pos, r_yaw);
}

}  // namespace rt
