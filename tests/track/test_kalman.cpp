#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "track/kalman_filter.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;

bool spd(const rt::Cov6& P) {
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12) return false;
  Eigen::SelfAdjointEigenSolver<rt::Cov6> es(P);
  return es.eigenvalues().minCoeff() > 0.0;
}

rt::Cov6 initial() {
  rt::Cov6 P = rt::Cov6::Zero();
  P.diagonal() << 0.25, 0.25, 25.0, 25.0, 0.27, 0.25;
  return P;
}
}  // namespace

TEST_CASE("KF: a constant-velocity target's velocity converges, P stays SPD", "[track][kf]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> n_pos(0.0, 0.15), n_yaw(0.0, 0.05);
  const double vx = 8.0, vy = -3.0, dt = 0.1;
  rt::State6 x = rt::State6::Zero();
  x << 0.0, 0.0, 0.0, 0.0, std::atan2(vy, vx), 0.0;
  rt::Cov6 P = initial();
  const rt::MotionNoise w;
  double err_v = 0.0;
  for (int k = 1; k <= 60; ++k) {
    rt::kf_predict(x, P, dt, Eigen::Vector3d::Zero(), w);
    REQUIRE(spd(P));
    const double t = k * dt;
    rt::kf_update(x, P, Eigen::Vector3d(vx * t + n_pos(rng), vy * t + n_pos(rng), std::atan2(vy, vx) + n_yaw(rng)), true, 0.15,
                  0.1);
    REQUIRE(spd(P));
    err_v = std::hypot(x(2) - vx, x(3) - vy);
  }
  CHECK(err_v < 0.6);
  CHECK(std::sqrt(P(2, 2)) < 1.0);   // the velocity became observable
  CHECK(std::sqrt(P(0, 0)) < 0.15);  // better than one measurement
}

TEST_CASE("KF: the input u enters through B, Q = B W B^T", "[track][kf]") {
  rt::State6 x = rt::State6::Zero();
  rt::Cov6 P = rt::Cov6::Identity();
  rt::MotionNoise w{1.0, 2.0, 0.5};
  rt::kf_predict(x, P, 0.5, Eigen::Vector3d(2.0, 0.0, 1.0), w);
  CHECK(x(0) == Approx(0.5 * 2.0 * 0.25));  // a dt^2 / 2
  CHECK(x(2) == Approx(1.0));               // a dt
  CHECK(x(4) == Approx(0.125));
  CHECK(x(5) == Approx(0.5));
  // P = F I F^T + Q: P(0,0) = 1 + dt^2 + q_ax dt^4 / 4.
  CHECK(P(0, 0) == Approx(1.0 + 0.25 + 1.0 * 0.0625 / 4.0));
  CHECK(P(1, 3) == Approx(0.5 + 2.0 * 0.125 * 0.5));
}

TEST_CASE("KF: the heading innovation is wrapped (no 360 deg spin)", "[track][kf]") {
  rt::State6 x = rt::State6::Zero();
  x(4) = kPi - 0.05;
  rt::Cov6 P = initial();
  rt::kf_update(x, P, Eigen::Vector3d(0.0, 0.0, -kPi + 0.05), true, 0.15, 0.1);
  // The measurement is 0.1 rad away across the ±pi seam: the estimate moves across it, not through 0.
  CHECK(std::abs(std::abs(x(4)) - kPi) < 0.06);
  CHECK(std::abs(x(5)) < 0.5);
}

TEST_CASE("KF: dt <= 0 is a no-op", "[track][kf]") {
  rt::State6 x = rt::State6::Zero();
  x(2) = 5.0;
  rt::Cov6 P = initial();
  const rt::State6 x0 = x;
  const rt::Cov6 P0 = P;
  rt::kf_predict(x, P, -0.1, Eigen::Vector3d::Zero(), rt::MotionNoise{});
  rt::kf_predict(x, P, 0.0, Eigen::Vector3d::Zero(), rt::MotionNoise{});
  CHECK(x == x0);
  CHECK(P == P0);
}
