// Chapter 6: communication graphs (6.47)-(6.49), the Bernstein speed profile (6.57)-(6.60), the
// path generator (6.51)-(6.56) and the path-following / coordination laws (6.19)-(6.50).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>

#include "slung/control/path_following.hpp"

using namespace slung;

namespace {

constexpr double kPi = 3.14159265358979323846;

FormationPathParams circle_formation(bool tilt = true) {
  FormationPathParams p;
  p.path.kind = LoadPathKind::kCircle;
  p.path.origin = Vec3(0, 0, -10);
  p.path.radius = 10.0;
  p.path.turn = 1.0;
  const double C = 2 * kPi * 10.0;
  p.speed = {0.5, 3.0, 0.0, C / 3, 2 * C / 3, C};
  p.mu = {60 * kPi / 180, 60 * kPi / 180, 60 * kPi / 180};
  p.l = {0.0, 120 * kPi / 180, -120 * kPi / 180};
  p.length = {2.0, 2.0, 2.0};
  p.tilt = tilt;
  return p;
}

}  // namespace

// (6.49): the three-vehicle complete graph; L = D - A = M M^T; the line graph; adjacency lists.
TEST(Graph, AdjacencyDegreeLaplacian) {
  const FormationGraph g = complete_graph(3);
  const Eigen::Matrix3d A = adjacency_matrix(g), D = degree_matrix(g);
  EXPECT_EQ(A, (Eigen::Matrix3d() << 0, 1, 1, 1, 0, 1, 1, 1, 0).finished());
  EXPECT_EQ(D, (Eigen::Matrix3d() << 2, 0, 0, 0, 2, 0, 0, 0, 2).finished());
  EXPECT_EQ(laplacian(g), D - A);
  const FormationGraph l = line_graph(3);
  EXPECT_EQ(laplacian(l), (Eigen::Matrix3d() << 1, -1, 0, -1, 2, -1, 0, -1, 1).finished());
  EXPECT_EQ(laplacian(l), degree_matrix(l) - adjacency_matrix(l));
  // Connected graphs: one zero eigenvalue (the agreement direction), the rest positive.
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(laplacian(l)).eigenvalues();
  EXPECT_NEAR(ev(0), 0.0, 1e-12);
  EXPECT_NEAR(ev(1), 1.0, 1e-12);
  EXPECT_NEAR(ev(2), 3.0, 1e-12);

  FormationGraph a;
  EXPECT_EQ(graph_from_adjacency({{1, 2}, {0, 2}, {0, 1}}, a), "");
  EXPECT_EQ(laplacian(a), laplacian(g));
  EXPECT_EQ(graph_from_adjacency({{1}, {0, 2}, {1}}, a), "");
  EXPECT_EQ(laplacian(a), laplacian(l));
  EXPECT_EQ(neighbours(a), (std::vector<std::vector<int>>{{1}, {0, 2}, {1}}));
  EXPECT_NE(graph_from_adjacency({{1}, {}, {}}, a).find("bidirectional"), std::string::npos);
  EXPECT_NE(graph_from_adjacency({{0}, {}, {}}, a).find("itself"), std::string::npos);
  EXPECT_NE(graph_from_adjacency({{3}, {}, {}}, a).find("there are 3"), std::string::npos);
  ASSERT_EQ(graph_from_adjacency({{1}, {0}, {}}, a), "");
  EXPECT_FALSE(is_connected(a));
}

// (6.57)-(6.60): the four phases, C2 at every joint, derivatives against finite differences,
// and the Figure 6.4 example (1 m/s -> 4 m/s at gamma = 3, down from 7 to a stop at 10).
TEST(SpeedProfile, C2AtJointsAndDerivativesMatchFiniteDifferences) {
  const SpeedProfileParams p{1.0, 4.0, 0.0, 3.0, 7.0, 10.0};
  EXPECT_EQ(speed_profile_error(p), std::string());
  EXPECT_DOUBLE_EQ(speed_profile(p, 0.0).v, 1.0);
  EXPECT_DOUBLE_EQ(speed_profile(p, 3.0).v, 4.0);
  EXPECT_DOUBLE_EQ(speed_profile(p, 5.0).v, 4.0);
  EXPECT_NEAR(speed_profile(p, 10.0).v, 0.0, 1e-15);
  EXPECT_EQ(speed_profile(p, 1.0).phase, SpeedPhase::kAccelerate);
  EXPECT_EQ(speed_profile(p, 5.0).phase, SpeedPhase::kConstant);
  EXPECT_EQ(speed_profile(p, 8.0).phase, SpeedPhase::kDecelerate);
  EXPECT_EQ(speed_profile(p, 11.0).phase, SpeedPhase::kStop);
  // C2: value, slope and curvature agree from both sides of every joint.
  const double eps = 1e-9;
  for (const double j : {0.0, 3.0, 7.0, 10.0}) {
    const SpeedSample a = speed_profile(p, j - eps), b = speed_profile(p, j + eps);
    EXPECT_NEAR(a.v, b.v, 1e-7) << "joint " << j;
    EXPECT_NEAR(a.v_g, b.v_g, 1e-7) << "joint " << j;
    EXPECT_NEAR(a.v_gg, b.v_gg, 1e-6) << "joint " << j;
  }
  // Monotone acceleration and deceleration.
  for (double g = 0; g < 3.0; g += 0.01) EXPECT_GE(speed_profile(p, g).v_g, 0.0);
  for (double g = 7.0; g < 10.0; g += 0.01) EXPECT_LE(speed_profile(p, g).v_g, 0.0);
  // (6.59), (6.60) against central differences.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.05, 9.95);
  double worst1 = 0, worst2 = 0;
  for (int k = 0; k < 200; ++k) {
    const double g = U(rng), h = 1e-5;
    if (std::abs(g - 3.0) < 2 * h || std::abs(g - 7.0) < 2 * h) continue;
    const SpeedSample s = speed_profile(p, g);
    const double fd1 = (speed_profile(p, g + h).v - speed_profile(p, g - h).v) / (2 * h);
    const double fd2 = (speed_profile(p, g + h).v_g - speed_profile(p, g - h).v_g) / (2 * h);
    worst1 = std::max(worst1, std::abs(fd1 - s.v_g));
    worst2 = std::max(worst2, std::abs(fd2 - s.v_gg));
  }
  std::printf("[measured] speed profile |v' - FD| = %.3g, |v'' - FD| = %.3g\n", worst1, worst2);
  EXPECT_LT(worst1, 1e-8);
  EXPECT_LT(worst2, 1e-7);
  // Invalid orderings are reported.
  EXPECT_NE(speed_profile_error({1, 4, 0, 3, 2, 10}), std::string());
  EXPECT_NE(speed_profile_error({1, 4, 0, 3, 7, 7}), std::string());
}

// (6.51)-(6.56): the vehicle paths' gamma-derivatives (automatic differentiation) against
// finite differences, for the tilted circle, the untilted circle and a line; wire lengths kept.
TEST(FormationPath, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.1, 62.0);
  FormationPathParams line = circle_formation();
  line.path.kind = LoadPathKind::kLine;
  line.path.heading = 0.3;
  double worst1 = 0, worst2 = 0, worst_psi = 0;
  for (const FormationPathParams& p : {circle_formation(true), circle_formation(false), line}) {
    for (int k = 0; k < 60; ++k) {
      const double g = U(rng), h = 1e-4;
      const SpeedProfileParams& s = p.speed;
      if (std::abs(g - s.accel_end) < 3 * h || std::abs(g - s.decel_start) < 3 * h) continue;
      for (int i = 0; i < 3; ++i) {
        const FormationPathPoint a = formation_path(p, i, g);
        const FormationPathPoint m = formation_path(p, i, g - h), q = formation_path(p, i, g + h);
        worst1 = std::max(worst1, ((q.p - m.p) / (2 * h) - a.p_g).norm());
        worst2 = std::max(worst2, ((q.p_g - m.p_g) / (2 * h) - a.p_gg).norm());
        worst_psi = std::max(worst_psi,
                             std::abs(std::remainder(q.psi - m.psi, 2 * kPi) / (2 * h) - a.psi_g));
        // (6.56) keeps each vehicle a wire length from the load path.
        const FormationPathPoint L = formation_path(p, -1, g);
        EXPECT_NEAR((a.p - L.p).norm(), 2.0, 1e-12);
      }
    }
  }
  std::printf("[measured] path generator |p' - FD| = %.3g, |p'' - FD| = %.3g, |psi' - FD| = %.3g\n",
              worst1, worst2, worst_psi);
  EXPECT_LT(worst1, 1e-7);
  EXPECT_LT(worst2, 1e-6);
  EXPECT_LT(worst_psi, 1e-7);
}

// The tilt (6.54)-(6.55), exact form: the {l} z axis lies along the effective gravity g e3 - a,
// so the symmetric formation holds the accelerating load with equal tensions; for a level
// turn phi equals (6.54) exactly, and theta is -atan(v v'/g) to first order.
TEST(FormationPath, TiltAlignsFormationWithEffectiveGravity) {
  const FormationPathParams p = circle_formation(true);
  for (const double g : {5.0, 20.0, 30.0, 45.0, 55.0}) {
    const FormationPathPoint L = formation_path(p, -1, g);
    Vec3 w = -L.a_load;
    w.z() += 9.81;
    EXPECT_LT((L.R_l.col(2) - w.normalized()).norm(), 1e-12) << g;
    // Equal tensions T along the three wires hold m (a - g e3): the sum of the wire directions
    // is parallel to the effective gravity.
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < 3; ++i) sum += (formation_path(p, i, g).p - L.p).normalized();
    EXPECT_LT(sum.normalized().cross(w.normalized()).norm(), 1e-12) << g;
    const SpeedSample s = L.speed;
    EXPECT_NEAR(L.phi_l, std::atan(s.v * s.v / 10.0 / 9.81), 1e-12);
    EXPECT_NEAR(L.theta_l, -std::atan(s.v * s.v_g / 9.81), 1e-4);
  }
}

namespace {

// Ideal multirotor (6.16)-(6.18) + a yaw integrator, with a known load force cancelled.
struct Ideal {
  Vec3 p, v;
  double psi, g, gd;
};

Ideal deriv(const PathFollowingParams& P, const Ideal& x, const Vec3& f_load, double m,
            PathFollowingLaw* out = nullptr) {
  PathFollowingInput in;
  in.mass = m;
  in.p = x.p;
  in.v = x.v;
  in.psi = x.psi;
  in.f_load = f_load;
  const PathFollowingLaw law = path_following_law(P, 0, x.g, x.gd, in);
  if (out) *out = law;
  Ideal d;
  d.p = x.v;
  d.v = (law.F + f_load - P.D.cwiseProduct(x.v) + m * 9.81 * Vec3::UnitZ()) / m;
  d.psi = law.r;
  d.g = x.gd;
  d.gd = law.gamma_ddot;
  return d;
}

Ideal axpy(const Ideal& x, double h, const Ideal& d) {
  return {x.p + h * d.p, x.v + h * d.v, x.psi + h * d.psi, x.g + h * d.g, x.gd + h * d.gd};
}

}  // namespace

// (6.45): along the ideal closed loop, dV3/dt (by differences) equals
// -z1'Kp z1 - k_psi z_psi^2 - z2'(Kd + D) z2 - k_eta eta^2 at random states, which checks the
// split (6.36)-(6.38) and the sign of h3 in (6.44) (printed +h3; (6.45) needs -h3).
TEST(PathFollowingLaw, LyapunovDerivativeMatchesTheory) {
  PathFollowingParams P;
  P.path = circle_formation(true);
  P.coordinate = false;
  P.D = Vec3(0.3, 0.3, 0.1);
  const double m = 4.0;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(1.0, 60.0);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    Ideal x;
    x.g = U(rng);
    x.p = formation_path(P.path, 0, x.g).p + 0.5 * Vec3(N(rng), N(rng), N(rng));
    x.v = Vec3(N(rng), N(rng), N(rng));
    x.psi = formation_path(P.path, 0, x.g).psi + 0.3 * N(rng);
    x.gd = 2.0 + 0.5 * N(rng);
    const Vec3 f_load(N(rng), N(rng), 5.0 + N(rng));
    PathFollowingLaw law;
    const Ideal d = deriv(P, x, f_load, m, &law);
    const double h = 1e-6;
    PathFollowingLaw lp, lm;
    deriv(P, axpy(x, h, d), f_load, m, &lp);
    deriv(P, axpy(x, -h, d), f_load, m, &lm);
    const double dV = (lp.V3 - lm.V3) / (2 * h);
    const double theory = -law.z1.dot(P.Kp.cwiseProduct(law.z1)) - P.k_psi * law.z_psi * law.z_psi -
                          law.z2.dot((P.Kd + P.D).cwiseProduct(law.z2)) -
                          P.k_eta * law.eta * law.eta;
    worst = std::max(worst, std::abs(dV - theory) / (1.0 + std::abs(theory)));
    EXPECT_LT(theory, 0.0);
  }
  std::printf("[measured] Ch6 dV3/dt vs (6.45): worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-5);
}

// Theorem 6.1 on the ideal model: from an offset start, the path error and the speed error go
// to zero around the whole circle (acceleration, cruise and stop), RK4 at 1 ms.
TEST(PathFollowingLaw, SingleVehicleConvergesAroundTheCircle) {
  PathFollowingParams P;
  P.path = circle_formation(true);
  P.coordinate = false;
  const double m = 4.0, dt = 1e-3;
  Ideal x{formation_path(P.path, 0, 0.0).p + Vec3(1.0, -0.5, 0.3), Vec3::Zero(), 1.0, 0.0, 0.0};
  const Vec3 f_load(0.5, -0.2, 3.3);
  double late = 0, v3_0 = 0, v3_end = 0;
  for (int k = 0; k < 50000; ++k) {
    PathFollowingLaw law;
    const Ideal k1 = deriv(P, x, f_load, m, &law);
    if (k == 0) v3_0 = law.V3;
    const Ideal k2 = deriv(P, axpy(x, dt / 2, k1), f_load, m);
    const Ideal k3 = deriv(P, axpy(x, dt / 2, k2), f_load, m);
    const Ideal k4 = deriv(P, axpy(x, dt, k3), f_load, m);
    x.p += dt / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    x.v += dt / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    x.psi += dt / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi);
    x.g += dt / 6 * (k1.g + 2 * k2.g + 2 * k3.g + k4.g);
    x.gd += dt / 6 * (k1.gd + 2 * k2.gd + 2 * k3.gd + k4.gd);
    if (k * dt > 15.0) late = std::max(late, law.z1.norm() + std::abs(law.eta));
    v3_end = law.V3;
  }
  std::printf("[measured] Ch6 single vehicle: V3 %.3g -> %.3g, max |z1| + |eta| after 15 s %.3g\n",
              v3_0, v3_end, late);
  EXPECT_LT(late, 1e-3);
  EXPECT_GT(x.g, 55.0);  // most of the way round before the stop
}

// (6.50): three ideal vehicles (no load) on the line graph, started with different path
// parameters, agree; without coordination they keep their offsets.
TEST(PathFollowingLaw, CoordinationSynchronisesPathParameters) {
  for (const bool coord : {true, false}) {
    PathFollowingParams P;
    P.path = circle_formation(true);
    P.coordinate = coord;
    P.graph = line_graph(3);
    const auto nb = neighbours(P.graph);
    const double m = 4.0, dt = 0.01;
    std::vector<PathFollowingState> s(3);
    std::vector<Vec3> p(3), v(3, Vec3::Zero());
    const double g0[3] = {1.0, 0.0, -1.0};
    for (int i = 0; i < 3; ++i) {
      s[i].gamma = g0[i];
      p[i] = formation_path(P.path, i, g0[i]).p;
    }
    double spread = 0;
    for (int k = 0; k < 1000; ++k) {
      double G[3], Gd[3];
      for (int i = 0; i < 3; ++i) G[i] = s[i].gamma, Gd[i] = s[i].gamma_dot;
      for (int i = 0; i < 3; ++i) {
        double ng[2], ngd[2];
        for (std::size_t j = 0; j < nb[i].size(); ++j) ng[j] = G[nb[i][j]], ngd[j] = Gd[nb[i][j]];
        PathFollowingInput in;
        in.mass = m;
        in.p = p[i];
        in.v = v[i];
        in.psi = s[i].started ? s[i].psi_cmd : formation_path(P.path, i, g0[i]).psi;
        in.nb_gamma = ng;
        in.nb_gamma_dot = ngd;
        in.n_nb = static_cast<int>(nb[i].size());
        const Vec3 F = path_following_update(P, i, s[i], in, dt);
        v[i] += dt * (F / m + 9.81 * Vec3::UnitZ());
        p[i] += dt * v[i];
      }
      spread = std::max({s[0].gamma, s[1].gamma, s[2].gamma}) -
               std::min({s[0].gamma, s[1].gamma, s[2].gamma});
    }
    std::printf("[measured] Ch6 ideal line graph, coordination %s: gamma spread at 10 s %.3g m\n",
                coord ? "on" : "off", spread);
    if (coord)
      EXPECT_LT(spread, 1e-3);
    else
      EXPECT_GT(spread, 1.0);
  }
}
