// The Chapter 3 backstepping controller against the Kane plant with a constant unknown force.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "slung/control/backstepping.hpp"
#include "slung/control/single_lift_controller.hpp"
#include "slung/sim/integrators.hpp"

using namespace slung;
using Eigen::Vector3d;

namespace {

struct Harness {
  KaneParams plant;
  BacksteppingParams ctrl;
  Vector3d w = Vector3d(0.8, -0.5, 0.3);  // unknown constant force on the multirotor (N)
  // x = [eta; nu] = [p, phi_L, theta_L, v, phi_L', theta_L'].
  Eigen::Matrix<double, 10, 1> x = Eigen::Matrix<double, 10, 1>::Zero();
  BacksteppingState s;
  Vector3d F = Vector3d::Zero();

  Harness() {
    plant.d = 0.05;
    ctrl.model = plant;
    ctrl.model.epsilon = 1e-3;
    x.head<3>() = Vector3d(1.0, -0.5, 0.2);  // start off the reference
    x(4) = 0.2;                              // and with the load swung out
  }
  // One control period of dt with F held, plant by RK4 at dt/10.
  void step(const Vector3d& r, const Vector3d& rd, const Vector3d& rdd, double dt) {
    BacksteppingInput in{x.head<3>(), x.segment<3>(5), x(3), x(4), x(8), x(9), r, rd, rdd};
    F = backstepping_update(ctrl, s, in, dt);
    const auto f = [&](double, const Eigen::Matrix<double, 10, 1>& y,
                       Eigen::Matrix<double, 10, 1>& dy) {
      KaneTerms t;
      kane_terms(plant, y(3), y(4), y(8), y(9), t);
      Vec5 tau = Vec5::Zero();
      tau.head<3>() = F + w;
      const Vec5 acc = kane_accel(plant, t, y.tail<5>(), tau);
      dy.head<5>() = y.tail<5>();
      dy.tail<5>() = acc;
    };
    for (int i = 0; i < 10; ++i) rk4_step(f, 0.0, x, dt / 10);
  }
};

}  // namespace

// Hover at a fixed reference: position error -> 0 and w_hat -> w (Lemma 3.1 / Theorem 3.2).
TEST(Backstepping, ConvergesAndEstimatesConstantDisturbance) {
  Harness h;
  const Vector3d r(0, 0, 0);
  double early = 0, late = 0;  // max |alpha_4:5 - rates| over [10, 20] s and [50, 60] s
  for (int i = 0; i < 6000; ++i) {
    h.step(r, Vector3d::Zero(), Vector3d::Zero(), 0.01);
    const double e = (h.s.alpha45 - h.x.tail<2>()).norm();
    if (i >= 1000 && i < 2000) early = std::max(early, e);
    if (i >= 5000) late = std::max(late, e);
  }
  EXPECT_LT(h.x.head<3>().norm(), 1e-3);
  EXPECT_LT((h.s.w_hat - h.w).norm() / h.w.norm(), 1e-3);
  // (3.60): alpha_4:5 tends to the load angle rates (the swing itself is barely damped).
  EXPECT_LT(late, 0.5 * early);
  EXPECT_LT(late, 5e-3);
}

// Tracking a moving reference (a slow circle) with the load swinging: bounded small error.
TEST(Backstepping, TracksMovingReference) {
  Harness h;
  double worst_late = 0;
  for (int i = 0; i < 8000; ++i) {
    const double t = i * 0.01, w = 0.3, R = 5.0;
    const Vector3d r(R * std::sin(w * t), R * (1 - std::cos(w * t)), 0);
    const Vector3d rd(R * w * std::cos(w * t), R * w * std::sin(w * t), 0);
    const Vector3d rdd(-R * w * w * std::sin(w * t), R * w * w * std::cos(w * t), 0);
    h.step(r, rd, rdd, 0.01);
    if (t > 60) worst_late = std::max(worst_late, (h.x.head<3>() - r).norm());
  }
  EXPECT_LT(worst_late, 0.02);
}

// Rows 4-5 of the full control law (3.48), with alpha_4:5' from (3.59), vanish: the controller
// never asks for a moment about the suspension point.
TEST(Backstepping, UnactuatedRowsOfControlLawVanish) {
  BacksteppingParams p;
  p.model.d = 0.05;
  p.model.epsilon = 0.01;
  BacksteppingState s;
  s.alpha45 = Eigen::Vector2d(0.1, -0.2);
  s.w_hat = Vector3d(0.2, 0.1, 0.0);
  const BacksteppingInput in{
      Vector3d(0.3, -0.2, 0.1), Vector3d(0.5, 0.2, -0.1), 0.2, -0.3, 0.4, 0.1, Vector3d::Zero(),
      Vector3d(1, 0, 0),        Vector3d(0.2, 0.3, 0)};
  BacksteppingState s0 = s;
  const Vector3d F = backstepping_update(p, s, in, 0.01);
  KaneTerms t;
  kane_terms(p.model, in.phi_L, in.theta_L, in.dphi_L, in.dtheta_L, t);
  const Eigen::Matrix3d K1 = p.K1.asDiagonal();
  Vec5 alpha, nu, alpha_dot;
  alpha << in.r_dot - K1 * (in.p - in.r), s0.alpha45;
  nu << in.v, in.dphi_L, in.dtheta_L;
  const Vec5 z2 = nu - alpha;
  alpha_dot << in.r_ddot - K1 * z2.head<3>() + K1 * K1 * (in.p - in.r), s.alpha45_dot;
  const Eigen::DiagonalMatrix<double, 5> D(Vec5(0, 0, 0, p.model.d, p.model.d));
  Vec5 Hz1 = Vec5::Zero(), Hw = Vec5::Zero();
  Hz1.head<3>() = in.p - in.r;
  Hw.head<3>() = s0.w_hat;
  const Vec5 tau =
      t.C * alpha + t.G + D * alpha - Hz1 + t.M * alpha_dot - p.K2.asDiagonal() * z2 - Hw;
  EXPECT_LT(tau.tail<2>().norm(), 1e-12);
  EXPECT_LT((tau.head<3>() - F).norm(), 1e-12);
}

// (3.82) tau_d = delay_factor 2 pi / omega_d, omega_d the damped pendulum frequency
// w_n sqrt(1 - zeta^2), w_n = sqrt(g / L), for the damping ratio the shaper assumes. (The bundled
// scenarios assume zeta = 0, where damped and undamped frequencies agree.)
TEST(SwingDamping, DelayedFeedbackUsesTheDampedPendulumFrequency) {
  for (double zeta : {0.0, 0.3, 0.6}) {
    Ch3ControllerParams p;
    p.backstepping.model.g = 9.81;
    p.backstepping.model.L = 4.2;
    p.shaper_zeta = zeta;
    p.feedback.delay_factor = 0.325;
    Ch3ControllerState s;
    ch3_init(p, s, Vector3d::Zero(), 0.01);
    const double wd = std::sqrt(9.81 / 4.2) * std::sqrt(1.0 - zeta * zeta);
    EXPECT_NEAR(s.feedback.delay(), 0.325 * 2.0 * 3.141592653589793 / wd, 1e-12) << zeta;
  }
}
