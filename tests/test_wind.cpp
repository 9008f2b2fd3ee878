// Wind model: 1-cosine gust shape, Dryden intensity, determinism by seed.
#include <gtest/gtest.h>

#include <cmath>

#include "slung/dynamics/wind.hpp"

using namespace slung;

TEST(Wind, OneMinusCosineGust) {
  WindParams w;
  w.gusts.push_back({2.0, 4.0, Eigen::Vector3d(0, 3, 0)});
  EXPECT_EQ(gust_velocity(w, 1.9).norm(), 0.0);
  EXPECT_NEAR(gust_velocity(w, 4.0).y(), 3.0, 1e-12);
  EXPECT_NEAR(gust_velocity(w, 3.0).y(), 1.5, 1e-12);
  EXPECT_EQ(gust_velocity(w, 6.1).norm(), 0.0);
}

// Stationary standard deviation of each Dryden component within 5 % of sigma, estimated from
// 10,000 nearly independent samples (one every 5 correlation times).
TEST(Wind, DrydenIntensity) {
  WindParams w;
  w.dryden.enabled = true;
  w.dryden.sigma = Eigen::Vector3d(1.0, 0.8, 0.5);
  w.dryden.length = Eigen::Vector3d(20, 20, 10);
  w.dryden.airspeed = 10.0;
  WindState s;
  wind_init(w, s, 42);
  const double dt = 0.05, spacing = 10.0;  // 5 time constants of the slowest filter (2 s)
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < static_cast<int>(spacing / dt); ++k) wind_advance(w, s, dt);
    sum += s.turbulence;
    sq += s.turbulence.cwiseProduct(s.turbulence);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sd = (sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sd(k) / w.dryden.sigma(k), 1.0, 0.05) << "axis " << k;
}

TEST(Wind, SameSeedSameTurbulence) {
  WindParams w;
  w.dryden.enabled = true;
  w.dryden.sigma = Eigen::Vector3d(1, 1, 1);
  WindState a, b, c;
  wind_init(w, a, 7);
  wind_init(w, b, 7);
  wind_init(w, c, 8);
  for (int i = 0; i < 1000; ++i) {
    wind_advance(w, a, 0.01);
    wind_advance(w, b, 0.01);
    wind_advance(w, c, 0.01);
  }
  EXPECT_EQ(a.turbulence, b.turbulence);
  EXPECT_NE(a.turbulence, c.turbulence);
}
