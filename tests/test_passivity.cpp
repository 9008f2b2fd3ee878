// Chapter 7 passivity-based formation control: graph machinery, and the Lyapunov functions
// (B.6) (Theorem 7.1, Design 1) and (7.56) (Theorem 7.4, Design 2) along simulated
// closed-loop trajectories of the ideal-force model, for random gains and initial states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "slung/control/passivity.hpp"
#include "slung/sim/integrators.hpp"

using namespace slung;
using Eigen::Vector3d;

// (7.4)-(7.5): the example of Section 7.2 (three UAVs and the load, six edges).
TEST(Graph, IncidenceKroneckerAndLaplacian) {
  FormationGraph g{4, {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};
  Eigen::MatrixXd expected(4, 6);
  expected << 1, 0, -1, 1, 0, 0, -1, 1, 0, 0, 1, 0, 0, -1, 1, 0, 0, 1, 0, 0, 0, -1, -1, -1;
  const Eigen::MatrixXd M = incidence_matrix(g);
  EXPECT_EQ(M, expected);
  const Eigen::MatrixXd D = kron_i3(M);
  ASSERT_EQ(D.rows(), 12);
  ASSERT_EQ(D.cols(), 18);
  // r = D^T eta gives eta_head - eta_tail per edge.
  Eigen::VectorXd eta(12);
  eta << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12;
  const Eigen::VectorXd r = D.transpose() * eta;
  EXPECT_EQ(r.segment<3>(0), Vector3d(-3, -3, -3));   // eta1 - eta2
  EXPECT_EQ(r.segment<3>(15), Vector3d(-3, -3, -3));  // eta3 - eta4
  // Laplacian: degree on the diagonal, -1 per edge, rows sum to zero.
  const Eigen::MatrixXd L = laplacian(g);
  EXPECT_EQ(L.diagonal(), Eigen::Vector4d(3, 3, 3, 3));
  EXPECT_DOUBLE_EQ(L(0, 1), -1.0);
  EXPECT_LT((L * Eigen::Vector4d::Ones()).norm(), 1e-15);
  // (7.16): the cyclic orientation for three vehicles.
  EXPECT_EQ(incidence_matrix(complete_graph(3)),
            (Eigen::Matrix3d() << 1, 0, -1, -1, 1, 0, 0, -1, 1).finished());
}

TEST(Graph, Connectivity) {
  EXPECT_TRUE(is_connected(ring_graph(6)));
  EXPECT_EQ(ring_graph(6).edges.size(), 6u);
  EXPECT_TRUE(is_connected(complete_graph(5)));
  EXPECT_EQ(complete_graph(5).edges.size(), 10u);
  EXPECT_TRUE(is_connected(FormationGraph{3, {{0, 1}, {1, 2}}}));  // line 1-2-3
  EXPECT_FALSE(is_connected(FormationGraph{4, {{0, 1}, {2, 3}}}));
  EXPECT_FALSE(is_connected(FormationGraph{3, {{0, 1}}}));
}

TEST(Mission, AccelerationLimitedVelocity) {
  MissionParams p;
  p.accel_max = 0.5;
  p.segments = {{0.0, Vector3d(1, 0, 0)}, {5.0, Vector3d(0, 0, 0)}};
  MissionState s;
  double t = 0;
  for (int i = 0; i < 1000; ++i, t += 0.01) {
    mission_advance(p, s, t, 0.01);
    ASSERT_LE(s.v_dot.norm(), 0.5 + 1e-12);
    if (t > 2.1 && t < 5.0) {
      EXPECT_NEAR(s.v.x(), 1.0, 1e-12);
    }
  }
  EXPECT_NEAR(s.v.norm(), 0.0, 1e-12);
}

namespace {

// Closed loop of N point-mass multirotors (7.6) under the library's control law, optionally
// with a point load on spring cables (7.8)/(7.19), integrated by RK4 with the controller
// evaluated continuously (no hold), so that V' can be checked without sampling effects.
struct Loop {
  PassivityParams p;
  std::vector<double> m;
  double mL = 0, gamma = 0, L = 0;  // load and cable springs (Design 1)
  std::vector<Vector3d> theta;      // constant unknown disturbances (Design 2)
  std::vector<Vector3d> z_d;
  int n = 0;
  bool with_load = false;
  // x = [p_i, v_i, s_i (delta or theta_hat)]_i, then [p_L, v_L].
  using X = Eigen::VectorXd;

  Vector3d v_mission(double t) const {
    return Vector3d(0.5 * std::sin(0.3 * t), 0.3 * std::cos(0.2 * t), 0);
  }
  Vector3d a_mission(double t) const {
    return Vector3d(0.15 * std::cos(0.3 * t), -0.06 * std::sin(0.2 * t), 0);
  }
  MissionState mission(double t) const {
    MissionState ms;
    if (p.design == 2) ms.v = v_mission(t), ms.v_dot = a_mission(t);
    return ms;
  }
  // h(r) of (7.8) on edge uav i -> load with sigma = gamma (|r| - L) strictly increasing and
  // onto, as Theorem 7.1 assumes (it also pushes when compressed; the simulator's elastic
  // cables do not).
  Vector3d cable(const X& x, int i) const {
    const Vector3d r = x.segment<3>(9 * i) - x.segment<3>(9 * n);
    const double d = r.norm();
    return Vector3d(gamma * (d - L) * r / d);
  }
  void links(const X& x, std::vector<Vector3d>& z, std::vector<Vector3d>& zd) const {
    z.clear();
    zd.clear();
    for (const auto& [h, t] : p.graph.edges) {
      z.push_back(x.segment<3>(9 * h) - x.segment<3>(9 * t));
      zd.push_back(x.segment<3>(9 * h + 3) - x.segment<3>(9 * t + 3));
    }
  }
  void f(double t, const X& x, X& dx) const {
    std::vector<Vector3d> z, zdot;
    links(x, z, zdot);
    const MissionState ms = mission(t);
    Vector3d load_force = Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      PassivityVehicleState s;
      s.delta = s.theta_hat = x.segment<3>(9 * i + 6);
      PassivityInput in;
      in.v = x.segment<3>(9 * i + 3);
      in.mass = m[i];
      in.z = &z;
      in.z_dot = &zdot;
      const Vector3d tau = passivity_update(p, i, s, in, z_d, ms, 0.0);
      Vector3d ext = theta.empty() ? Vector3d::Zero() : theta[i];
      if (with_load) {
        ext -= cable(x, i);  // the cable pulls the UAV toward the load
        load_force += cable(x, i);
      }
      dx.segment<3>(9 * i) = in.v;
      // (7.6)/(7.20): m v' = m g + tau + disturbances (NED, g along +z).
      dx.segment<3>(9 * i + 3) = (m[i] * Vector3d(0, 0, p.g) + tau + ext) / m[i];
      dx.segment<3>(9 * i + 6) =
          p.design == 1 ? Vector3d(p.k_delta * s.xi) : Vector3d(p.Lambda.cwiseProduct(s.xi));
    }
    if (with_load) {
      dx.segment<3>(9 * n) = x.segment<3>(9 * n + 3);
      dx.segment<3>(9 * n + 3) = Vector3d(0, 0, p.g) + load_force / mL;  // (7.7)
    }
  }
};

Loop random_loop(std::mt19937& rng, int design, bool cubic) {
  std::uniform_real_distribution<double> u(0, 1);
  Loop lp;
  lp.n = 3 + static_cast<int>(u(rng) * 2.99);
  lp.p.design = design;
  lp.p.graph = u(rng) > 0.5 ? complete_graph(lp.n) : ring_graph(lp.n);
  for (int i = 0; i < lp.n; ++i) {
    const double a = 2 * 3.14159265 * i / lp.n;
    lp.p.x_d.push_back(Vector3d(2.5 * std::cos(a), 2.5 * std::sin(a), 0));
    lp.m.push_back(1.5 + u(rng));
  }
  lp.p.kappa = Vector3d(2 + 8 * u(rng), 2 + 8 * u(rng), 2 + 8 * u(rng));
  if (cubic) lp.p.spring = SpringKind::kCubic, lp.p.kappa3 = 3 * u(rng);
  lp.p.k_v = 0.5 + 2 * u(rng);
  lp.p.k_delta = 0.5 + 2 * u(rng);
  lp.p.k = 1 + 5 * u(rng);
  lp.p.Gamma = Vector3d::Constant(0.05 + 0.3 * u(rng));
  lp.p.Lambda = Vector3d(0.5 + 3 * u(rng), 0.5 + 3 * u(rng), 0.5 + 3 * u(rng));
  lp.z_d = desired_links(lp.p);
  return lp;
}

}  // namespace

// (B.6) is non-increasing along Design 1 trajectories with the load on spring cables, for
// random gains and initial states (Theorem 7.1); the equilibrium is the trajectory's limit.
TEST(PassivityLyapunov, Design1StorageNonIncreasing) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    Loop lp = random_loop(rng, 1, trial % 2 == 1);
    lp.with_load = true;
    lp.mL = 1.0 + std::abs(u(rng)) * 2;
    lp.gamma = 60 + 60 * std::abs(u(rng));
    lp.L = 2.0;
    const int n = lp.n;
    Loop::X x = Loop::X::Zero(9 * n + 6);
    for (int i = 0; i < n; ++i) {
      x.segment<3>(9 * i) = lp.p.x_d[i] + 0.5 * Vector3d(u(rng), u(rng), u(rng));
      x.segment<3>(9 * i + 3) = 0.3 * Vector3d(u(rng), u(rng), u(rng));
    }
    x.segment<3>(9 * n) = Vector3d(0, 0, 2.3);
    RkBuffers<Loop::X> buf;
    buf.resize(x.size());
    const auto f = [&](double t, const Loop::X& y, Loop::X& dy) { lp.f(t, y, dy); };
    // The trajectory and its limit.
    const double dt = 2e-3;
    std::vector<Loop::X> traj;
    for (int k = 0; k < 150000; ++k) {
      if (k % 50 == 0) traj.push_back(x);
      rk4_step(f, k * dt, x, dt, buf);
    }
    const Loop::X eq = x;
    std::vector<Vector3d> zq, zqd;
    lp.links(eq, zq, zqd);
    const auto V = [&](const Loop::X& y) {
      double v = 0;
      for (int i = 0; i < n; ++i) {
        v += 0.5 * lp.m[i] * (y.segment<3>(9 * i + 3) - eq.segment<3>(9 * i + 3)).squaredNorm();
        v +=
            0.5 / lp.p.k_delta * (y.segment<3>(9 * i + 6) - eq.segment<3>(9 * i + 6)).squaredNorm();
      }
      v += 0.5 * lp.mL * (y.segment<3>(9 * n + 3) - eq.segment<3>(9 * n + 3)).squaredNorm();
      // (B.3) for the formation springs: Phi(e) - Phi(e_bar) - h(e_bar) (e - e_bar).
      std::vector<Vector3d> z, zd;
      lp.links(y, z, zd);
      for (std::size_t k = 0; k < z.size(); ++k) {
        const Vector3d e = z[k] - lp.z_d[k], eb = zq[k] - lp.z_d[k];
        for (int a = 0; a < 3; ++a) {
          const auto Phi = [&](double s) {
            return 0.5 * lp.p.kappa(a) * s * s + 0.25 * lp.p.kappa3 * s * s * s * s;
          };
          v += Phi(e(a)) - Phi(eb(a)) - formation_spring(lp.p, eb)(a) * (e(a) - eb(a));
        }
      }
      // (B.4) for the cables, sigma = gamma (|r| - L).
      for (int i = 0; i < n; ++i) {
        const Vector3d r = y.segment<3>(9 * i) - y.segment<3>(9 * n);
        const Vector3d rb = eq.segment<3>(9 * i) - eq.segment<3>(9 * n);
        const double a = r.norm(), b = rb.norm();
        v += 0.5 * lp.gamma * ((a - lp.L) * (a - lp.L) - (b - lp.L) * (b - lp.L)) -
             lp.gamma * (b - lp.L) * rb.dot(r - rb) / b;
      }
      return v;
    };
    const double V0 = V(traj.front());
    double worst_rise = 0;
    for (std::size_t k = 1; k < traj.size(); ++k)
      worst_rise = std::max(worst_rise, V(traj[k]) - V(traj[k - 1]));
    std::printf("[measured] Design 1 trial %d (N=%d): V0 = %.4g, largest rise %.3g, V_end = %.3g\n",
                trial, n, V0, worst_rise, V(traj.back()));
    EXPECT_LT(worst_rise, 1e-7 * V0) << "trial " << trial;
    EXPECT_LT(V(traj.back()), 1e-3 * V0);
  }
}

// (7.56) is non-increasing along Design 2 trajectories with constant unknown disturbances and a
// time-varying mission velocity (Theorem 7.4); link errors and velocity errors converge.
TEST(PassivityLyapunov, Design2LyapunovNonIncreasing) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    Loop lp = random_loop(rng, 2, false);
    const int n = lp.n;
    for (int i = 0; i < n; ++i) lp.theta.push_back(Vector3d(3 * u(rng), 3 * u(rng), 10 * u(rng)));
    Loop::X x = Loop::X::Zero(9 * n);
    for (int i = 0; i < n; ++i) {
      x.segment<3>(9 * i) = lp.p.x_d[i] + Vector3d(u(rng), u(rng), u(rng));
      x.segment<3>(9 * i + 3) = 0.5 * Vector3d(u(rng), u(rng), u(rng));
    }
    RkBuffers<Loop::X> buf;
    buf.resize(x.size());
    const auto f = [&](double t, const Loop::X& y, Loop::X& dy) { lp.f(t, y, dy); };
    const auto V = [&](double t, const Loop::X& y) {
      std::vector<Vector3d> z, zd;
      lp.links(y, z, zd);
      double v = 0;
      for (std::size_t k = 0; k < z.size(); ++k) {
        const Vector3d e = z[k] - lp.z_d[k];
        v += 0.5 * e.dot(lp.p.kappa.cwiseProduct(e));  // (7.38)
      }
      for (int i = 0; i < n; ++i) {
        Vector3d ui, udot;
        formation_input(lp.p, i, z, zd, lp.z_d, ui, udot);
        const Vector3d xi = y.segment<3>(9 * i + 3) - lp.v_mission(t) - lp.p.Gamma.cwiseProduct(ui);
        const Vector3d th = y.segment<3>(9 * i + 6) - lp.theta[i];
        v += 0.5 * lp.m[i] * xi.squaredNorm() +
             0.5 * th.dot(th.cwiseQuotient(lp.p.Lambda));  // (7.44), (7.56)
      }
      return v;
    };
    const double dt = 2e-3;
    const double V0 = V(0, x);
    double prev = V0, worst_rise = 0;
    for (int k = 0; k < 100000; ++k) {
      rk4_step(f, k * dt, x, dt, buf);
      const double v = V((k + 1) * dt, x);
      worst_rise = std::max(worst_rise, v - prev);
      prev = v;
    }
    std::vector<Vector3d> z, zd;
    lp.links(x, z, zd);
    double link_err = 0;
    for (std::size_t k = 0; k < z.size(); ++k)
      link_err = std::max(link_err, (z[k] - lp.z_d[k]).norm());
    std::printf(
        "[measured] Design 2 trial %d (N=%d): V0 = %.4g, largest rise %.3g, final link error %.2e "
        "m\n",
        trial, n, V0, worst_rise, link_err);
    EXPECT_LT(worst_rise, 1e-8 * V0) << "trial " << trial;
    EXPECT_LT(link_err, 1e-2);
    EXPECT_LT(prev, 1e-2 * V0);
  }
}

// The library's own update of the adaptive states, not just its force: one call with dt > 0 must
// advance delta by (7.10), delta+ = delta + dt k_delta (v - v^d), and theta_hat by (7.51) with
// Y = I, theta_hat+ = theta_hat + dt Lambda xi, xi = v - v(t) - Gamma u (7.30), the force using
// the states from before the step. The expected values are computed here from the thesis' laws.
TEST(PassivityUpdate, OneStepAdvancesTheAdaptiveStatesByTheirLaws) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto rand3 = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int design = 1; design <= 2; ++design)
    for (int trial = 0; trial < 8; ++trial) {
      Loop lp = random_loop(rng, design, trial % 2 == 1);
      const int n = lp.n;
      std::vector<Vector3d> z, zd;
      for (std::size_t k = 0; k < lp.z_d.size(); ++k) {
        z.push_back(lp.z_d[k] + rand3());
        zd.push_back(rand3());
      }
      MissionState ms;
      ms.v = rand3();
      ms.v_dot = rand3();
      const double dt = 0.01 + 0.05 * std::abs(u(rng));
      for (int i = 0; i < n; ++i) {
        PassivityVehicleState s;
        s.delta = s.theta_hat = rand3();
        PassivityInput in;
        in.v = rand3();
        in.mass = lp.m[i];
        in.z = &z;
        in.z_dot = &zd;
        PassivityVehicleState s0 = s;
        const Vector3d tau0 = passivity_update(lp.p, i, s0, in, lp.z_d, ms, 0.0);
        const Vector3d tau = passivity_update(lp.p, i, s, in, lp.z_d, ms, dt);
        EXPECT_EQ(tau, tau0) << "the force uses the states before the step";
        Vector3d ui, udot;
        formation_input(lp.p, i, z, zd, lp.z_d, ui, udot);
        if (design == 1) {
          const Vector3d want = s0.delta + dt * lp.p.k_delta * (in.v - ms.v);  // (7.10)
          EXPECT_LT((s.delta - want).norm(), 1e-12) << "design 1 trial " << trial;
        } else {
          const Vector3d xi = in.v - ms.v - lp.p.Gamma.cwiseProduct(ui);           // (7.30)
          const Vector3d want = s0.theta_hat + dt * lp.p.Lambda.cwiseProduct(xi);  // (7.51)
          EXPECT_LT((s.theta_hat - want).norm(), 1e-12) << "design 2 trial " << trial;
          EXPECT_LT((s.xi - xi).norm(), 1e-12);
        }
      }
    }
}

// The sampled loop as the simulator runs it (the library's passivity_update with dt: force held
// over the step, delta / theta_hat advanced by the library) converges to the continuous closed
// loop of the Lyapunov tests (the thesis' laws integrated here) at first order in the step: the
// difference after 4 s halves when the step halves. A wrong gain in the library's update leaves
// a difference that does not shrink.
TEST(PassivityUpdate, SampledLoopConvergesToTheContinuousLawAtFirstOrder) {
  for (int design = 1; design <= 2; ++design) {
    std::mt19937 rng(design == 1 ? 31 : 32);
    std::uniform_real_distribution<double> u(-1, 1);
    Loop lp = random_loop(rng, design, false);
    const int n = lp.n;
    lp.with_load = design == 1;
    lp.mL = 1.5;
    lp.gamma = 80;
    lp.L = 2.0;
    if (design == 2)
      for (int i = 0; i < n; ++i) lp.theta.push_back(Vector3d(3 * u(rng), 3 * u(rng), 5 * u(rng)));
    const int nx = 9 * n + (lp.with_load ? 6 : 0);
    Loop::X x0 = Loop::X::Zero(nx);
    for (int i = 0; i < n; ++i) {
      x0.segment<3>(9 * i) = lp.p.x_d[i] + 0.5 * Vector3d(u(rng), u(rng), u(rng));
      x0.segment<3>(9 * i + 3) = 0.3 * Vector3d(u(rng), u(rng), u(rng));
    }
    if (lp.with_load) x0.segment<3>(9 * n) = Vector3d(0, 0, 2.3);
    const double T = 4.0;
    // The continuous loop, finely integrated.
    Loop::X xc = x0;
    {
      RkBuffers<Loop::X> buf;
      buf.resize(nx);
      const auto f = [&](double t, const Loop::X& y, Loop::X& dy) { lp.f(t, y, dy); };
      const double h = 1e-4;
      for (int k = 0; k < static_cast<int>(std::lround(T / h)); ++k) rk4_step(f, k * h, xc, h, buf);
    }
    // The sampled loop with step h: the plant of Loop::f with each force held, the states the
    // library's.
    const auto sampled = [&](double h) {
      Loop::X x = x0;
      std::vector<PassivityVehicleState> s(static_cast<std::size_t>(n));
      std::vector<Vector3d> tau(static_cast<std::size_t>(n));
      RkBuffers<Loop::X> buf;
      buf.resize(nx);
      const auto plant = [&](double, const Loop::X& y, Loop::X& dy) {
        dy.setZero(nx);
        Vector3d load_force = Vector3d::Zero();
        for (int i = 0; i < n; ++i) {
          Vector3d ext = lp.theta.empty() ? Vector3d::Zero() : lp.theta[i];
          if (lp.with_load) {
            ext -= lp.cable(y, i);
            load_force += lp.cable(y, i);
          }
          dy.segment<3>(9 * i) = y.segment<3>(9 * i + 3);
          dy.segment<3>(9 * i + 3) =
              (lp.m[i] * Vector3d(0, 0, lp.p.g) + tau[static_cast<std::size_t>(i)] + ext) / lp.m[i];
        }
        if (lp.with_load) {
          dy.segment<3>(9 * n) = y.segment<3>(9 * n + 3);
          dy.segment<3>(9 * n + 3) = Vector3d(0, 0, lp.p.g) + load_force / lp.mL;
        }
      };
      std::vector<Vector3d> z, zd;
      const int steps = static_cast<int>(std::lround(T / h));
      for (int k = 0; k < steps; ++k) {
        const double t = k * h;
        lp.links(x, z, zd);
        for (int i = 0; i < n; ++i) {
          const auto iu = static_cast<std::size_t>(i);
          PassivityInput in;
          in.v = x.segment<3>(9 * i + 3);
          in.mass = lp.m[i];
          in.z = &z;
          in.z_dot = &zd;
          tau[iu] = passivity_update(lp.p, i, s[iu], in, lp.z_d, lp.mission(t), h);
        }
        rk4_step(plant, t, x, h, buf);
        for (int i = 0; i < n; ++i) {
          const auto iu = static_cast<std::size_t>(i);
          x.segment<3>(9 * i + 6) = design == 1 ? s[iu].delta : s[iu].theta_hat;
        }
      }
      return (x - xc).cwiseAbs().maxCoeff();
    };
    const double e1 = sampled(4e-3), e2 = sampled(2e-3), e3 = sampled(1e-3);
    std::printf(
        "[measured] Design %d sampled loop against the continuous one after %.0f s: %.3e, %.3e, "
        "%.3e at steps 4, 2, 1 ms (ratios %.2f, %.2f)\n",
        design, T, e1, e2, e3, e2 / e1, e3 / e2);
    // First order: each halving of the step halves the difference (0.5, with room for the
    // higher-order terms).
    EXPECT_GT(e2 / e1, 0.35) << "design " << design;
    EXPECT_LT(e2 / e1, 0.65) << "design " << design;
    EXPECT_GT(e3 / e2, 0.35) << "design " << design;
    EXPECT_LT(e3 / e2, 0.65) << "design " << design;
  }
}
