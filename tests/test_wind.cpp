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

// Seeded gusts (issue 14.6): the same seed gives the same gusts, another seed others; they come
// at the given rate (Poisson: 400 s at 0.1 / s, 40 expected, within 4 sigma); each is a 1-cosine
// within its bounds; and they leave the turbulence's random sequence untouched.
TEST(Wind, SeededGustsAreDeterministicBoundedAndApart) {
  WindParams w;
  w.dryden.enabled = true;
  w.dryden.sigma = Eigen::Vector3d(1, 1, 1);
  WindParams plain = w;
  w.random_gusts.rate = 0.1;
  w.random_gusts.amplitude = Eigen::Vector3d(2.0, 1.0, 0.5);
  w.random_gusts.duration_min = 1.0;
  w.random_gusts.duration_max = 3.0;
  w.random_gusts.start = 10.0;
  w.random_gusts.until = 410.0;
  WindState a, b, c, d;
  wind_init(w, a, 7);
  wind_init(w, b, 7);
  wind_init(w, c, 8);
  wind_init(plain, d, 7);
  ASSERT_EQ(a.n_random_gusts, b.n_random_gusts);
  EXPECT_NEAR(a.n_random_gusts, 40.0, 4.0 * std::sqrt(40.0));
  EXPECT_LT(a.n_random_gusts, kMaxRandomGusts);
  EXPECT_EQ(d.n_random_gusts, 0);
  for (int i = 0; i < a.n_random_gusts; ++i) {
    const GustParams& g = a.random_gusts[static_cast<std::size_t>(i)];
    EXPECT_EQ(g.start, b.random_gusts[static_cast<std::size_t>(i)].start);
    EXPECT_GE(g.start, 10.0);
    EXPECT_LT(g.start, 410.0);
    EXPECT_GE(g.duration, 1.0);
    EXPECT_LE(g.duration, 3.0);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(g.amplitude(k)), w.random_gusts.amplitude(k));
  }
  EXPECT_NE(a.random_gusts[0].start, c.random_gusts[0].start);
  // Nothing before the window; a lone gust peaks at its amplitude in its middle.
  EXPECT_EQ(random_gust_velocity(a, 9.99).norm(), 0.0);
  WindState one;
  one.n_random_gusts = 1;
  one.random_gusts[0] = {5.0, 2.0, Eigen::Vector3d(1.5, -1.0, 0.25)};
  EXPECT_LT((random_gust_velocity(one, 6.0) - Eigen::Vector3d(1.5, -1.0, 0.25)).norm(), 1e-12);
  EXPECT_EQ(random_gust_velocity(one, 7.01).norm(), 0.0);
  EXPECT_EQ(wind_velocity(plain, one, 6.0), random_gust_velocity(one, 6.0) + one.turbulence);
  // The turbulence is the same with and without the seeded gusts.
  for (int i = 0; i < 1000; ++i) {
    wind_advance(w, a, 0.01);
    wind_advance(plain, d, 0.01);
  }
  EXPECT_EQ(a.turbulence, d.turbulence);
}
