// The single-lift Kane model (3.29)-(3.36): structure, agreement with an independent Newtonian
// free-body model, pendulum periods, energy and integrator order.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "slung/control/controllers.hpp"
#include "slung/dynamics/kane_single_lift.hpp"
#include "slung/world/single_lift_sim.hpp"

using namespace slung;
using Eigen::Vector3d;

namespace {

KaneParams params(double eps = 0.0, double d = 0.0) {
  KaneParams k;
  k.m_c = 2.5;
  k.m_L = 0.25;
  k.L = 4.2;
  k.d = d;
  k.epsilon = eps;
  return k;
}

// Load position by its definition, independent of kane_terms.
Vector3d load_offset(double L, double ph, double th) {
  return L * Vector3d(std::sin(th), -std::sin(ph) * std::cos(th), std::cos(ph) * std::cos(th));
}

// An open-loop single-lift world: ideal force input, no wind or drag.
SingleLiftModel passive_model(double dt, double duration, const Vector3d& F) {
  SingleLiftModel m;
  m.plant = params();
  m.uav.mass = m.plant.m_c;
  m.uav.drag = {};
  m.load_drag = {};
  m.autopilot.mode = AutopilotMode::kIdealForce;
  m.controller = constant_force(F);
  m.rates = {dt, duration, dt, dt, dt};
  return m;
}

double zero_crossing_period(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> up;
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] < 0 && x[i] >= 0)
      up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]));
  EXPECT_GE(up.size(), 3u);
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

}  // namespace

// dM/dt - 2C is skew-symmetric (with and without the epsilon of (3.35)-(3.36)), and columns
// 1-3 of C are zero.
TEST(Kane, MdotMinus2CIsSkewSymmetric) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (double eps : {0.0, 0.05}) {
    const KaneParams k = params(eps);
    for (int n = 0; n < 50; ++n) {
      const double ph = u(rng), th = u(rng), dph = u(rng), dth = u(rng), h = 1e-6;
      KaneTerms t, tp, tm;
      kane_terms(k, ph, th, dph, dth, t);
      kane_terms(k, ph + h * dph, th + h * dth, dph, dth, tp);
      kane_terms(k, ph - h * dph, th - h * dth, dph, dth, tm);
      const Mat5 Mdot = (tp.M - tm.M) / (2 * h);
      const Mat5 N = Mdot - 2 * t.C;
      EXPECT_LT((N + N.transpose()).norm(), 1e-7) << "eps " << eps;
      EXPECT_EQ(t.C.leftCols<3>().norm(), 0.0);
    }
  }
}

// M reproduces the kinetic energy 1/2 m_c |v|^2 + 1/2 m_L |v + dp_L/dt|^2, with dp_L/dt from
// a finite difference of the load position itself; J^T J = L^2 diag(cos^2 th, 1).
TEST(Kane, MassMatrixMatchesKineticEnergy) {
  const KaneParams k = params();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int n = 0; n < 50; ++n) {
    const double ph = u(rng), th = u(rng), dph = u(rng), dth = u(rng), h = 1e-6;
    const Vector3d v(u(rng), u(rng), u(rng));
    KaneTerms t;
    kane_terms(k, ph, th, dph, dth, t);
    Vec5 nu;
    nu << v, dph, dth;
    const Vector3d dpl = (load_offset(k.L, ph + h * dph, th + h * dth) -
                          load_offset(k.L, ph - h * dph, th - h * dth)) /
                         (2 * h);
    const double T = 0.5 * k.m_c * v.squaredNorm() + 0.5 * k.m_L * (v + dpl).squaredNorm();
    EXPECT_NEAR(0.5 * nu.dot(t.M * nu), T, 1e-8);
    const Eigen::Matrix2d JtJ = t.J.transpose() * t.J;
    EXPECT_NEAR(JtJ(0, 0), k.L * k.L * std::cos(th) * std::cos(th), 1e-12);
    EXPECT_NEAR(JtJ(1, 1), k.L * k.L, 1e-12);
    EXPECT_NEAR(JtJ(0, 1), 0.0, 1e-12);
    EXPECT_LT((t.r_L - load_offset(k.L, ph, th)).norm(), 1e-14);
  }
}

// The block (Schur) solve of kane_accel equals a dense LDLT solve of (3.29).
TEST(Kane, BlockSolveMatchesDenseSolve) {
  const KaneParams k = params(0.02, 0.3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int n = 0; n < 50; ++n) {
    KaneTerms t;
    const double ph = u(rng), th = u(rng), dph = u(rng), dth = u(rng);
    kane_terms(k, ph, th, dph, dth, t);
    Vec5 nu, tau;
    nu << u(rng), u(rng), u(rng), dph, dth;
    tau << 5 * u(rng), 5 * u(rng), -27 + u(rng), 0.1 * u(rng), 0.1 * u(rng);
    Vec5 rhs = tau - t.C * nu - t.G;
    rhs.tail<2>() -= k.d * nu.tail<2>();
    const Vec5 dense = t.M.ldlt().solve(rhs);
    EXPECT_LT((kane_accel(k, t, nu, tau) - dense).norm(), 1e-10 * (1 + dense.norm()));
  }
}

// Independent Newtonian free-body check: the load obeys m_L a_L = m_L g + f_drag + f_damp + T u
// with T u along the wire, and the multirotor m_c a = m_c g + F + f - f_damp - T u.
TEST(Kane, AgreesWithNewtonianFreeBodies) {
  const KaneParams k = params(0.0, 0.4);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d g(0, 0, k.g);
  for (int n = 0; n < 50; ++n) {
    const double ph = u(rng), th = u(rng), dph = u(rng), dth = u(rng), h = 1e-5;
    const Vector3d v(u(rng), u(rng), u(rng)), F(3 * u(rng), 3 * u(rng), -27 + u(rng));
    const Vector3d f_uav(u(rng), u(rng), u(rng)), f_load(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
    KaneTerms t;
    kane_terms(k, ph, th, dph, dth, t);
    Vec5 tau = load_generalized_force(t, f_load);
    tau.head<3>() += F + f_uav;
    Vec5 nu;
    nu << v, dph, dth;
    const Vec5 acc = kane_accel(k, t, nu, tau);
    // Load acceleration by a second finite difference of the load's own position along the motion.
    const auto pl = [&](double s) {
      const double php = ph + dph * s + 0.5 * acc(3) * s * s;
      const double thp = th + dth * s + 0.5 * acc(4) * s * s;
      return Vector3d(v * s + 0.5 * acc.head<3>() * s * s + load_offset(k.L, php, thp));
    };
    const Vector3d a_L = (pl(h) - 2 * pl(0) + pl(-h)) / (h * h);
    const Vector3d f_d = pivot_damping_force(k, t, dph, dth);
    const Vector3d wire = k.m_L * a_L - k.m_L * g - f_load - f_d;  // = T u
    const Vector3d u_wire = -t.r_L.normalized();
    EXPECT_LT((wire - wire.dot(u_wire) * u_wire).norm(), 2e-4 * (1 + wire.norm()));
    EXPECT_LT((k.m_c * acc.head<3>() - (k.m_c * g + F + f_uav - f_d - wire)).norm(),
              2e-4 * (1 + wire.norm()));
    // The damping pair reproduces -d q' on the angle rows.
    EXPECT_LT((t.J.transpose() * f_d + k.d * Eigen::Vector2d(dph, dth)).norm(), 1e-10);
  }
}

// Multirotor held fixed: small swings have period 2 pi sqrt(L / g) within 0.5 %.
TEST(Kane, FixedBasePendulumPeriod) {
  const KaneParams k = params();
  using X = Eigen::Vector4d;
  X x(0.0, 0.01, 0.0, 0.0);  // theta_L = 0.01 rad
  const auto f = [&](double, const X& y, X& dy) {
    KaneTerms t;
    kane_terms(k, y(0), y(1), y(2), y(3), t);
    // Rows 4-5 of (3.29) with v' = 0.
    const Eigen::Vector2d rhs = -t.C.bottomRightCorner<2, 2>() * y.tail<2>() - t.G.tail<2>();
    dy.head<2>() = y.tail<2>();
    dy.tail<2>() = t.M.bottomRightCorner<2, 2>().ldlt().solve(rhs);
  };
  std::vector<double> ts, th;
  const double dt = 1e-3;
  for (int i = 0; i < 30000; ++i) {
    ts.push_back(i * dt);
    th.push_back(x(1));
    rk4_step(f, i * dt, x, dt);
  }
  const double T = zero_crossing_period(ts, th);
  const double T0 = 2 * std::numbers::pi * std::sqrt(k.L / k.g);
  std::printf("[measured] fixed-base period %.6f s vs 2 pi sqrt(L/g) = %.6f s (%+.4f %%)\n", T, T0,
              100 * (T / T0 - 1));
  EXPECT_NEAR(T / T0, 1.0, 0.005);
}

// Multirotor free horizontally with only weight compensation: omega^2 = (g/L)(1 + m_L/m_c).
TEST(Kane, FreeBasePendulumPeriod) {
  SingleLiftModel m = passive_model(1e-3, 30.0, Vector3d(0, 0, -2.75 * 9.81));
  m.initial.theta_L = 0.01;
  SingleLiftSim sim(m, 1);
  std::vector<double> ts, th;
  while (!sim.done()) {
    ts.push_back(sim.state().t);
    th.push_back(sim.state().x(7));
    ASSERT_FALSE(sim.step().has_value());
  }
  const double w = std::sqrt(9.81 / 4.2 * (1 + 0.25 / 2.5));
  const double T = zero_crossing_period(ts, th), T0 = 2 * std::numbers::pi / w;
  std::printf(
      "[measured] free-base period %.6f s vs 2 pi / sqrt((g/L)(1 + mL/mc)) = %.6f s (%+.4f %%)\n",
      T, T0, 100 * (T / T0 - 1));
  EXPECT_NEAR(T / T0, 1.0, 0.005);
}

// Passive energy (kinetic + gravity - F.p for a constant F, no damping, no wind) drifts less
// than 1e-8 relative over 60 s with RK4 at 1 ms.
TEST(Kane, PassiveEnergyDrift) {
  const Vector3d F(0.4, -0.2, -2.75 * 9.81);
  SingleLiftModel m = passive_model(1e-3, 60.0, F);
  m.initial.phi_L = 0.3;
  m.initial.theta_L = -0.5;
  m.initial.dphi_L = 0.2;
  m.initial.v = Vector3d(1.0, 0.5, 0.0);
  SingleLiftSim sim(m, 1);
  const auto energy = [&] {
    const auto& x = sim.state().x;
    Vec5 nu;
    nu << x.segment<3>(3), x(8), x(9);
    return kane_energy(m.plant, x.head<3>(), nu, x(6), x(7), F);
  };
  const double E0 = energy();
  double worst = 0;
  while (!sim.done()) {
    ASSERT_FALSE(sim.step().has_value());
    worst = std::max(worst, std::abs(energy() - E0));
  }
  // Relative to the mechanical energy scale of the swing and motion.
  const double scale = std::abs(E0);
  std::printf("[measured] passive energy drift over 60 s (RK4, 1 ms): %.3e relative\n",
              worst / scale);
  EXPECT_LT(worst / scale, 1e-8) << "E0 = " << E0;
}

// Observed order of RK4 on the full plant: 3.8 - 4.2.
TEST(Kane, Rk4ConvergenceOrder) {
  const auto final_state = [](double dt) {
    SingleLiftModel m = passive_model(dt, 4.0, Vector3d(1.0, 0.5, -2.75 * 9.81));
    m.initial.phi_L = 0.6;
    m.initial.theta_L = -0.4;
    SingleLiftSim sim(m, 1);
    while (!sim.done()) EXPECT_FALSE(sim.step().has_value());
    return SingleLiftX(sim.state().x);
  };
  const SingleLiftX ref = final_state(0.05 / 64);
  const double e1 = (final_state(0.05) - ref).head<10>().norm();
  const double e2 = (final_state(0.025) - ref).head<10>().norm();
  const double e3 = (final_state(0.0125) - ref).head<10>().norm();
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("[measured] RK4 observed order %.3f (dt 0.05 -> 0.025), %.3f (0.025 -> 0.0125)\n", o1,
              o2);
  EXPECT_GE(o1, 3.8);
  EXPECT_LE(o1, 4.2);
  EXPECT_GE(o2, 3.8);
  EXPECT_LE(o2, 4.2);
}

// The adaptive Dormand-Prince integrator meets its tolerance and takes fewer, larger steps
// than a fixed 1 ms RK4 for the same accuracy.
TEST(Kane, Rk45ErrorControl) {
  const auto run = [](IntegratorKind kind, double dt, double rtol) {
    SingleLiftModel m = passive_model(dt, 4.0, Vector3d(1.0, 0.5, -2.75 * 9.81));
    m.initial.phi_L = 0.6;
    m.integrator = kind;
    m.rk45.rtol = rtol;
    m.rk45.atol = rtol * 1e-2;
    SingleLiftSim sim(m, 1);
    while (!sim.done()) EXPECT_FALSE(sim.step().has_value());
    return std::make_pair(SingleLiftX(sim.state().x), sim.state().rk45_stats);
  };
  const SingleLiftX ref = run(IntegratorKind::kRk4, 1e-4, 0).first;
  for (double rtol : {1e-6, 1e-9}) {
    const auto [x, st] = run(IntegratorKind::kRk45, 0.1, rtol);
    const double err = (x - ref).head<10>().norm() / ref.head<10>().norm();
    EXPECT_LT(err, 200 * rtol) << "rtol " << rtol;
    EXPECT_GE(st.accepted, 40);  // at least one step per 0.1 s interval
    EXPECT_EQ(st.forced, 0);
  }
  const auto loose = run(IntegratorKind::kRk45, 0.1, 1e-6).second;
  const auto tight = run(IntegratorKind::kRk45, 0.1, 1e-9).second;
  EXPECT_LT(loose.accepted, tight.accepted);
}
