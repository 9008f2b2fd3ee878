#include <gtest/gtest.h>

#include <random>

#include "slung/math/rotation.hpp"

using namespace slung;

TEST(Rotation, ZyxMatchesProductOfPrincipalRotations) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 100; ++i) {
    const double ph = u(rng), th = u(rng), ps = 2 * u(rng);
    const Mat3 ref = (Eigen::AngleAxisd(ps, Vec3::UnitZ()) * Eigen::AngleAxisd(th, Vec3::UnitY()) *
                      Eigen::AngleAxisd(ph, Vec3::UnitX()))
                         .toRotationMatrix();
    EXPECT_LT((rotation_zyx(ph, th, ps) - ref).norm(), 1e-14);
    EXPECT_LT((quat_from_euler(ph, th, ps).toRotationMatrix() - ref).norm(), 1e-14);
    const Vec3 e = euler_zyx(ref);
    EXPECT_NEAR(e.x(), ph, 1e-12);
    EXPECT_NEAR(e.y(), th, 1e-12);
    EXPECT_NEAR(e.z(), ps, 1e-12);
  }
}

TEST(Rotation, SkewIsCrossProduct) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((skew(a) + skew(a).transpose()).norm(), 1e-15);
}

// (3.4): Theta' = T(Theta) omega, checked against a finite difference of the attitude.
TEST(Rotation, EulerRateMatrixMatchesFiniteDifference) {
  const Quat q = quat_from_euler(0.3, -0.4, 1.0);
  const Vec3 w(0.5, -0.2, 0.8);
  const double h = 1e-6;
  const Vec3 e1 = euler_zyx(quat_integrate(q, w, h).toRotationMatrix());
  const Vec3 e0 = euler_zyx(quat_integrate(q, w, -h).toRotationMatrix());
  const Vec3 fd = (e1 - e0) / (2 * h);
  const Vec3 e = euler_zyx(q.toRotationMatrix());
  EXPECT_LT((euler_rate_matrix(e.x(), e.y()) * w - fd).norm(), 1e-7);
}

// Quaternion kinematics agree with the exact exponential map for a constant body rate.
TEST(Rotation, QuaternionDerivativeMatchesExponentialMap) {
  const Quat q = quat_from_euler(0.2, 0.1, -0.5);
  const Vec3 w(1.0, 2.0, -0.5);
  const double h = 1e-6;
  const Quat q1 = quat_integrate(q, w, h);
  const Eigen::Vector4d fd = (Eigen::Vector4d(q1.w(), q1.x(), q1.y(), q1.z()) -
                              Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())) /
                             h;
  EXPECT_LT((quat_derivative(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), w) - fd).norm(), 1e-5);
}

TEST(Rotation, AttitudeErrorIsSmallAngleDifference) {
  const Quat q = quat_from_euler(0.0, 0.0, 0.3);
  const Quat qd = quat_from_euler(0.01, -0.02, 0.3);
  const Vec3 e = attitude_error(q, qd);
  EXPECT_NEAR(e.x(), 0.01, 1e-3);
  EXPECT_NEAR(e.y(), -0.02, 1e-3);
  EXPECT_NEAR(e.z(), 0.0, 1e-3);
}
