// Reference model (3.70)-(3.75), ZV shaper (3.76)-(3.79), delayed feedback (3.80)-(3.82) and the
// sigmoid schedule (3.83)-(3.85).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "slung/guidance/reference_model.hpp"
#include "slung/guidance/swing_damping.hpp"
#include "slung/sim/integrators.hpp"

using namespace slung;
using Eigen::Vector3d;

// Cascade gains reproduce the coefficients of the linear model (3.70).
TEST(ReferenceModel, GainsMatchLinearModel) {
  const ReferenceModelParams p{1.3, 0.9, 1, 1, 1};
  const Eigen::Vector4d k = reference_gains(p);
  const double w = p.omega, z = p.zeta;
  EXPECT_NEAR(k(3), 4 * z * w, 1e-12);
  EXPECT_NEAR(k(3) * k(2), (2 + 4 * z * z) * w * w, 1e-12);
  EXPECT_NEAR(k(3) * k(2) * k(1), 4 * z * w * w * w, 1e-12);
  EXPECT_NEAR(k(3) * k(2) * k(1) * k(0), std::pow(w, 4), 1e-12);
}

// Unsaturated, a small step follows the linear 4th-order response (repeated poles at -w for
// zeta = 1): x(t) = 1 - e^{-wt} (1 + wt + (wt)^2/2 + (wt)^3/6).
TEST(ReferenceModel, SmallStepIsLinearResponse) {
  const ReferenceModelParams p{1.0, 1.0, 100, 100, 100};
  ReferenceState s;
  const double dt = 0.001;
  for (int i = 1; i <= 5000; ++i) {
    reference_advance(p, s, Vector3d(0.01, 0, 0), dt);
    if (i % 1000 == 0) {
      const double wt = i * dt;
      const double x = 0.01 * (1 - std::exp(-wt) * (1 + wt + wt * wt / 2 + wt * wt * wt / 6));
      EXPECT_NEAR(s.x.x(), x, 1e-9) << "t = " << wt;
    }
  }
}

// Saturated steps in random directions: speed, acceleration and jerk never exceed their
// limits, the reference arrives, and r, r', r'' stay consistent (C^3: each is the integral of
// the next).
TEST(ReferenceModel, LimitsNeverExceededAndArrives) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-30, 30);
  for (int n = 0; n < 20; ++n) {
    const ReferenceModelParams p{n % 2 ? 1.0 : 1.5, 1.5, 4.0, 7.0, 10.0};
    ReferenceState s;
    const Vector3d goal(u(rng), u(rng), 0.2 * u(rng));
    const double dt = 0.01;
    Vector3d x_int = s.x, v_int = s.v;
    for (int i = 0; i < 6000; ++i) {
      const ReferenceState prev = s;
      reference_advance(p, s, goal, dt);
      ASSERT_LE(s.v.norm(), p.v_max * (1 + 1e-12));
      ASSERT_LE(s.a.norm(), p.a_max * (1 + 1e-12));
      ASSERT_LE(s.j.norm(), p.j_max * (1 + 1e-12));
      x_int += 0.5 * dt * (prev.v + s.v);
      v_int += 0.5 * dt * (prev.a + s.a);
    }
    EXPECT_LT((s.x - goal).norm(), 1e-3);
    EXPECT_LT((x_int - s.x).norm(), 2e-3 * (1 + goal.norm()));
    EXPECT_LT((v_int - s.v).norm(), 2e-3);
  }
}

// (3.76)-(3.78).
TEST(ZvShaper, Coefficients) {
  const auto c = zv_coefficients({1.5, 0.1});
  const double wd = 1.5 * std::sqrt(1 - 0.01);
  EXPECT_NEAR(c.t2, std::numbers::pi / wd, 1e-12);
  EXPECT_NEAR(c.A1 + c.A2, 1.0, 1e-15);
  EXPECT_NEAR(c.A2 / c.A1, std::exp(-0.1 * std::numbers::pi / std::sqrt(1 - 0.01)), 1e-12);
  const auto c0 = zv_coefficients({1.5, 0.0});
  EXPECT_DOUBLE_EQ(c0.A1, 0.5);
}

// The shaped acceleration step leaves a linear pendulum (driven by the suspension point's
// acceleration) without residual swing, while the unshaped step leaves the full swing.
TEST(ZvShaper, CancelsResidualSwingOfLinearPendulum) {
  const double g = 9.81, L = 4.2, wn = std::sqrt(g / L), dt = 0.001;
  const auto residual = [&](bool shaped) {
    ZvShaper sh;
    sh.init({wn, 0.0}, dt, Xi::Zero());
    Eigen::Vector2d x(0, 0);  // theta, theta'
    double amp = 0;
    for (int i = 0; i < 30000; ++i) {
      Xi xi = Xi::Zero();
      xi(6) = i * dt < 1.0 ? 1.0 : 0.0;  // a 1 m/s^2 acceleration pulse of 1 s
      const double a = shaped ? sh.update(xi)(6) : xi(6);
      const auto f = [&](double, const Eigen::Vector2d& y, Eigen::Vector2d& dy) {
        dy << y(1), -wn * wn * y(0) - a / L;
      };
      rk4_step(f, 0.0, x, dt);
      if (i * dt > 6.0) amp = std::max(amp, std::abs(x(0)));
    }
    return amp;
  };
  const double plain = residual(false), shaped = residual(true);
  EXPECT_GT(plain, 0.01);
  EXPECT_LT(shaped, 0.01 * plain);
}

TEST(DelayLine, FractionalDelayInterpolates) {
  DelayLine<1> d;
  d.init(0.01, 1.0, Eigen::Matrix<double, 1, 1>(0.0));
  for (int i = 1; i <= 200; ++i) d.push(Eigen::Matrix<double, 1, 1>(i * 0.01));  // x(t) = t
  EXPECT_NEAR(d.at(0.0)(0), 2.0, 1e-12);
  EXPECT_NEAR(d.at(0.333)(0), 2.0 - 0.333, 1e-12);
  EXPECT_NEAR(d.at(1.0)(0), 1.0, 1e-12);
}

// (3.80)-(3.82) on a known swing theta(t) = A sin(w t), phi(t) = B cos(w t).
TEST(DelayedFeedback, MatchesAnalyticDelayedSignal) {
  const double A = 0.1, B = 0.05, w = 1.5, dt = 0.001, L = 4.2, G = 0.325;
  DelayedFeedback fb;
  fb.init({G, 0.325, w, L}, dt);
  const double tau = 0.325 * 2 * std::numbers::pi / w;
  EXPECT_NEAR(fb.delay(), tau, 1e-12);
  Xi xi = Xi::Zero();
  double t = 0;
  for (int i = 0; i <= 10000; ++i) {
    t = i * dt;
    xi = fb.update(Eigen::Vector4d(B * std::cos(w * t), A * std::sin(w * t),
                                   -B * w * std::sin(w * t), A * w * std::cos(w * t)));
  }
  const double td = t - tau;
  const double th = A * std::sin(w * td), dth = A * w * std::cos(w * td), ddth = -w * w * th;
  const double ph = B * std::cos(w * td), dph = -B * w * std::sin(w * td), ddph = -w * w * ph;
  EXPECT_NEAR(xi(0), G * L * std::sin(th), 1e-6);
  EXPECT_NEAR(xi(1), -G * L * std::sin(ph), 1e-6);
  EXPECT_NEAR(xi(3), G * L * std::cos(th) * dth, 1e-5);
  EXPECT_NEAR(xi(4), -G * L * std::cos(ph) * dph, 1e-5);
  EXPECT_NEAR(xi(6), G * L * (std::cos(th) * ddth - std::sin(th) * dth * dth), 1e-5);
  EXPECT_NEAR(xi(7), -G * L * (std::cos(ph) * ddph - std::sin(ph) * dph * dph), 1e-5);
  EXPECT_EQ(xi(2), 0.0);
}

// (3.84)-(3.85): p_k is the fraction of the last N samples below a_t; S is the logistic.
TEST(Sigmoid, WindowFractionAndLogistic) {
  SigmoidSchedule s;
  s.init({30.0, 0.7, 0.2, 1.0}, 0.1);  // N = 10
  for (int i = 0; i < 10; ++i) s.update(0.0);
  EXPECT_DOUBLE_EQ(s.fraction(), 1.0);
  double S = 0;
  for (int i = 0; i < 3; ++i) S = s.update(1.0);
  EXPECT_DOUBLE_EQ(s.fraction(), 0.7);
  EXPECT_NEAR(S, 0.5, 1e-12);
  for (int i = 0; i < 10; ++i) S = s.update(1.0);
  EXPECT_DOUBLE_EQ(s.fraction(), 0.0);
  EXPECT_NEAR(S, 1.0 / (1.0 + std::exp(30.0 * 0.7)), 1e-15);
}
