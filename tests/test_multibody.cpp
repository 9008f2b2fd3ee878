// The Udwadia-Kalaba multibody engine (Chapter 4): agreement with the Kane model and with an
// independent Lagrange-multiplier (KKT) solve, drift, energy, slack and snap, degenerate input.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

#include "slung/control/controllers.hpp"
#include "slung/dynamics/multibody.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/single_lift_sim.hpp"

using namespace slung;
using Eigen::Vector3d;

namespace {

// One multirotor (index 0) and a point load (index 1) on one rigid cable from its CG.
MultibodySimModel single_lift_mb(double dt, double duration, const Vector3d& F) {
  MultibodySimModel w;
  w.mb.bodies = {{"uav1", BodyKind::kRigid, 2.5, Vector3d(0.035, 0.035, 0.06)},
                 {"load", BodyKind::kPoint, 0.25, Vector3d::Zero()}};
  CableSpec c;
  c.body_a = 0;
  c.body_b = 1;
  c.length = 4.2;
  w.mb.cables = {c};
  MbUav u;
  u.body = 0;
  u.params.mass = 2.5;
  u.params.drag = {};
  u.autopilot.mode = AutopilotMode::kIdealForce;
  w.uavs = {u};
  auto ol = std::make_shared<OpenLoopSpec>();
  ol->vehicles = {OpenLoopVehicle{F, Vector3d::Zero(), 0.0}};
  w.controller = ol;
  w.load = 1;
  w.load_drag = {};
  w.rates = {dt, duration, dt, dt, dt};
  w.initial.resize(2);
  return w;
}

// Random multibody system: nb bodies (first rigid, others random kinds), cables taut at their
// current length between random bodies, velocities made consistent with the constraints.
struct RandomSystem {
  MultibodyModel m;
  MbVector x;
  MbLoads loads;
};

RandomSystem random_system(std::mt19937& rng, int nb, int nc) {
  std::uniform_real_distribution<double> u(-1, 1);
  RandomSystem s;
  for (int b = 0; b < nb; ++b) {
    BodySpec spec;
    spec.kind = (b == 0 || u(rng) > 0) ? BodyKind::kRigid : BodyKind::kPoint;
    spec.mass = 1.0 + 2.0 * std::abs(u(rng));
    spec.inertia = Vector3d(0.02 + 0.05 * std::abs(u(rng)), 0.02 + 0.05 * std::abs(u(rng)),
                            0.03 + 0.05 * std::abs(u(rng)));
    s.m.bodies.push_back(spec);
  }
  s.m.stabilization.enabled = false;
  s.m.finalize();
  s.x.setZero(s.m.nx);
  for (int b = 0; b < nb; ++b)
    mb_set_body(s.m, s.x, b, Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng)),
                Vector3d(u(rng), u(rng), u(rng)),
                Quat(Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized())),
                Vector3d(u(rng), u(rng), u(rng)));
  for (int i = 0; i < nc; ++i) {
    CableSpec c;
    c.body_a = i % nb;
    c.body_b = (i % nb + 1 + static_cast<int>(std::abs(u(rng)) * (nb - 1))) % nb;
    if (c.body_b == c.body_a) c.body_b = (c.body_a + 1) % nb;
    c.r_a = 0.2 * Vector3d(u(rng), u(rng), u(rng));
    c.r_b = 0.2 * Vector3d(u(rng), u(rng), u(rng));
    s.m.cables.push_back(c);
  }
  MbWorkspace ws;
  ws.init(s.m);
  mb_kinematics(s.m, ws, s.x);
  for (int i = 0; i < nc; ++i) s.m.cables[i].length = ws.cable[i].length;
  s.loads.force.assign(nb, Vector3d::Zero());
  s.loads.torque.assign(nb, Vector3d::Zero());
  for (int b = 0; b < nb; ++b) {
    s.loads.force[b] = 10 * Vector3d(u(rng), u(rng), u(rng));
    s.loads.torque[b] = Vector3d(u(rng), u(rng), u(rng));
  }
  return s;
}

// Dense constraint Jacobian of (4.47) (unnormalized, g = |L|^2 - d^2) and b of (4.48).
void dense_constraints(const RandomSystem& s, Eigen::MatrixXd& A, Eigen::VectorXd& b) {
  const MultibodyModel& m = s.m;
  A.setZero(static_cast<Eigen::Index>(m.cables.size()), m.nv);
  b.setZero(static_cast<Eigen::Index>(m.cables.size()));
  for (std::size_t i = 0; i < m.cables.size(); ++i) {
    const CableSpec& c = m.cables[i];
    Vector3d L = Vector3d::Zero(), Ld = Vector3d::Zero(), ups = Vector3d::Zero();
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? c.body_a : c.body_b;
      const Vector3d r = side == 0 ? c.r_a : c.r_b;
      const double sg = side == 0 ? 1.0 : -1.0;
      const bool rigid = m.bodies[body].kind == BodyKind::kRigid;
      const Eigen::Matrix3d R = mb_attitude(m, s.x, body).toRotationMatrix();
      const Vector3d w = mb_body_rate(m, s.x, body);
      const Vector3d rr = rigid ? r : Vector3d::Zero();
      L += sg * (mb_position(m, s.x, body) + R * rr);
      Ld += sg * (mb_velocity(m, s.x, body) + R * skew(w) * rr);
      ups += sg * R * skew(w) * skew(w) * rr;
    }
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? c.body_a : c.body_b;
      const Vector3d r = side == 0 ? c.r_a : c.r_b;
      const double sg = side == 0 ? 1.0 : -1.0;
      const int o = m.v_off[body];
      A.block(static_cast<Eigen::Index>(i), o, 1, 3) += sg * 2 * L.transpose();
      if (m.bodies[body].kind == BodyKind::kRigid) {
        const Eigen::Matrix3d R = mb_attitude(m, s.x, body).toRotationMatrix();
        A.block(static_cast<Eigen::Index>(i), o + 3, 1, 3) += -sg * 2 * L.transpose() * R * skew(r);
      }
    }
    b(static_cast<Eigen::Index>(i)) = -2 * Ld.squaredNorm() - 2 * L.dot(ups);
  }
}

}  // namespace

// One multirotor + point load through this engine against the Kane model (3.29): same initial
// state and forces, positions agree within 1e-6 m over 10 s at 1 ms.
TEST(Multibody, AgreesWithKaneModel) {
  const Vector3d F(0.8, -0.4, -2.75 * 9.81 + 0.5);
  SingleLiftModel k;
  k.plant.d = 0.0;
  k.uav.drag = {};
  k.load_drag = {};
  k.autopilot.mode = AutopilotMode::kIdealForce;
  k.controller = constant_force(F);
  k.rates = {1e-3, 10.0, 1e-3, 1e-3, 1e-3};
  k.initial.phi_L = 0.3;
  k.initial.theta_L = -0.4;
  k.initial.dphi_L = 0.2;
  k.initial.dtheta_L = -0.1;
  k.initial.v = Vector3d(0.5, 0.2, 0.0);
  SingleLiftSim kane(k, 1);
  const SingleLiftOutputs o = kane.plant().outputs();
  MultibodySimModel w = single_lift_mb(1e-3, 10.0, F);
  w.initial[0].p = o.p;
  w.initial[0].v = o.v;
  w.initial[1].p = o.p_L;
  w.initial[1].v = o.v_L;
  MultibodySim mb(w, 1);
  double worst = 0;
  while (!kane.done()) {
    ASSERT_FALSE(kane.step().has_value());
    ASSERT_FALSE(mb.step().has_value());
    const SingleLiftOutputs ko = kane.plant().outputs();
    const MultibodyModel& m = mb.model().mb;
    worst = std::max({worst, (mb_position(m, mb.state().x, 0) - ko.p).norm(),
                      (mb_position(m, mb.state().x, 1) - ko.p_L).norm()});
  }
  std::printf("[measured] Kane vs Udwadia-Kalaba, 10 s at 1 ms: max position difference %.3e m\n",
              worst);
  EXPECT_LT(worst, 1e-6);
}

// The engine's accelerations against an independent KKT solve of (4.26) with the constraint rows
// of (4.47)-(4.48), on random configurations: agree to 1e-9; tensions agree too.
TEST(Multibody, AgreesWithLagrangeMultiplierSolve) {
  std::mt19937 rng(17);
  double worst = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int nb = 2 + trial % 5, nc = 1 + trial % 4;
    RandomSystem s = random_system(rng, nb, std::min(nc, 2 * nb - 1));
    const MultibodyModel& m = s.m;
    Eigen::MatrixXd A;
    Eigen::VectorXd bvec;
    dense_constraints(s, A, bvec);
    // Velocities consistent with the constraints (g' = 0): project out A nu.
    Eigen::VectorXd nu(m.nv), minv(m.nv);
    Eigen::VectorXd Q(m.nv);
    for (int b = 0; b < nb; ++b) {
      const int o = m.v_off[b];
      nu.segment<3>(o) = mb_velocity(m, s.x, b);
      minv.segment<3>(o).setConstant(1 / m.bodies[b].mass);
      Q.segment<3>(o) = s.loads.force[b] + m.bodies[b].mass * Vector3d(0, 0, m.g);
      if (m.bodies[b].kind == BodyKind::kRigid) {
        const Vector3d w = mb_body_rate(m, s.x, b);
        nu.segment<3>(o + 3) = w;
        minv.segment<3>(o + 3) = m.bodies[b].inertia.cwiseInverse();
        Q.segment<3>(o + 3) = s.loads.torque[b] - w.cross(m.bodies[b].inertia.cwiseProduct(w));
      }
    }
    const Eigen::MatrixXd MiAt = minv.asDiagonal() * A.transpose();
    nu -= MiAt * (A * MiAt).completeOrthogonalDecomposition().solve(A * nu);
    for (int b = 0; b < nb; ++b) {
      const int o = m.v_off[b], xo = m.x_off[b];
      s.x.segment<3>(xo + 3) = nu.segment<3>(o);
      if (m.bodies[b].kind == BodyKind::kRigid) s.x.segment<3>(xo + 10) = nu.segment<3>(o + 3);
    }
    dense_constraints(s, A, bvec);
    // Generalized forces at the projected velocities (gyroscopic term -w x I w).
    for (int b = 0; b < nb; ++b)
      if (m.bodies[b].kind == BodyKind::kRigid) {
        const Vector3d w = mb_body_rate(m, s.x, b);
        Q.segment<3>(m.v_off[b] + 3) =
            s.loads.torque[b] - w.cross(m.bodies[b].inertia.cwiseProduct(w));
      }
    // KKT: [M -A^T; A 0] [q''; lambda] = [Q; b].
    const Eigen::Index n = m.nv, p = A.rows();
    Eigen::MatrixXd KKT = Eigen::MatrixXd::Zero(n + p, n + p);
    KKT.topLeftCorner(n, n) = minv.cwiseInverse().asDiagonal();
    KKT.topRightCorner(n, p) = -A.transpose();
    KKT.bottomLeftCorner(p, n) = A;
    Eigen::VectorXd rhs(n + p);
    rhs << Q, bvec;
    const Eigen::VectorXd sol = KKT.fullPivLu().solve(rhs);
    // The engine.
    MbWorkspace ws;
    ws.init(m);
    ActiveSet active(m.cables.size(), 1);
    MbVector dx(m.nx);
    mb_derivative(m, ws, s.x, s.loads, dx, active, false);
    const double err = (ws.acc - sol.head(n)).norm() / (1 + sol.head(n).norm());
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-9) << "trial " << trial;
    for (Eigen::Index i = 0; i < p; ++i) {
      // Force on end a = 2 L lambda = -T u, so T = -2 |L| lambda (here |L| = d).
      const double T = -2 * m.cables[i].length * sol(n + i);
      if (T > 0) {
        EXPECT_NEAR(ws.cable[i].tension, T, 1e-8 * (1 + std::abs(T))) << "trial " << trial;
      }
    }
  }
  std::printf("[measured] UK vs KKT accelerations: max relative difference %.3e\n", worst);
}

namespace {

// Three multirotors (force-controlled) and a rigid load with offset attachments, swinging;
// with `manoeuvre` the forces also vary (a sine of about 1 N at 0.3-0.5 Hz, different per vehicle).
MultibodySimModel three_lift(double duration, bool stabilized, bool manoeuvre = false) {
  MultibodySimModel w;
  w.mb.bodies.push_back({"load", BodyKind::kRigid, 1.0, Vector3d(0.02, 0.02, 0.03)});
  for (int k = 0; k < 3; ++k)
    w.mb.bodies.push_back({"uav", BodyKind::kRigid, 2.0, Vector3d(0.03, 0.03, 0.05)});
  w.mb.stabilization.enabled = stabilized;
  w.load = 0;
  w.load_drag = {};
  w.initial.resize(4);
  w.initial[0].p = Vector3d(0, 0, 0);
  auto ol = std::make_shared<OpenLoopSpec>();
  w.controller = ol;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * 3.14159265358979 * k / 3;
    const Vector3d r_load(0.2 * std::cos(a), 0.2 * std::sin(a), -0.05);
    const Vector3d p_uav(1.5 * std::cos(a), 1.5 * std::sin(a), -2.0);
    CableSpec c;
    c.body_a = k + 1;
    c.body_b = 0;
    c.r_a = Vector3d(0, 0, 0.1);
    c.r_b = r_load;
    c.length = (p_uav + c.r_a - r_load).norm();
    w.mb.cables.push_back(c);
    w.initial[k + 1].p = p_uav;
    w.initial[k + 1].omega = Vector3d(0.1 * k, -0.2, 0.05);
    MbUav u;
    u.body = k + 1;
    u.params.mass = 2.0;
    u.params.drag = {};
    u.autopilot.mode = AutopilotMode::kIdealForce;
    OpenLoopVehicle f;
    f.force = Vector3d(2.0 * std::cos(a) + 0.3, 2.0 * std::sin(a), -(2.0 + 1.0 / 3) * 9.81 - 0.2);
    if (manoeuvre) {
      f.amplitude = Vector3d(1.0 * std::sin(a), -1.0 * std::cos(a), 0.5);
      f.frequency = 0.3 + 0.1 * k;
    }
    ol->vehicles.push_back(f);
    w.uavs.push_back(u);
  }
  w.initial[0].v = Vector3d(0.3, -0.2, 0.0);
  w.initial[0].omega = Vector3d(0.1, 0.05, -0.1);
  w.rates = {1e-3, duration, 1e-3, 1e-3, 1e-3};
  return w;
}

double max_length_error(const MultibodySim& s) {
  double e = 0;
  for (std::size_t i = 0; i < s.model().mb.cables.size(); ++i)
    if (s.state().active[i])
      e = std::max(e,
                   std::abs(s.plant().workspace().cable[i].length - s.model().mb.cables[i].length));
  return e;
}

}  // namespace

// Rigid-cable length error with stabilization < 1e-9 m over 60 s of swinging and
// manoeuvring; the drift without stabilization is reported.
TEST(Multibody, CableLengthDrift) {
  double worst[2] = {0, 0};
  for (int stab = 0; stab < 2; ++stab) {
    MultibodySim s(three_lift(60.0, stab == 1, true), 1);
    while (!s.done()) {
      ASSERT_FALSE(s.step().has_value());
      mb_kinematics(s.model().mb, const_cast<MbWorkspace&>(s.plant().workspace()), s.state().x);
      worst[stab] = std::max(worst[stab], max_length_error(s));
      for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(s.state().active[i]) << "cable went slack";
    }
  }
  std::printf("[measured] cable length error over 60 s: %.3e m stabilized, %.3e m without\n",
              worst[1], worst[0]);
  EXPECT_LT(worst[1], 1e-9);
}

// Passive energy (kinetic + gravity - sum F.p for the constant forces) drifts < 1e-8 relative.
TEST(Multibody, PassiveEnergyDrift) {
  MultibodySim s(three_lift(60.0, true), 1);
  const auto energy = [&] {
    double e = mb_energy(s.model().mb, s.state().x);
    const auto& ol = dynamic_cast<const OpenLoopSpec&>(*s.model().controller);
    for (std::size_t k = 0; k < s.model().uavs.size(); ++k)
      e -= ol.vehicles[k].force.dot(mb_position(s.model().mb, s.state().x, s.model().uavs[k].body));
    return e;
  };
  const double E0 = energy();
  double kin_scale = 0, worst = 0;
  while (!s.done()) {
    ASSERT_FALSE(s.step().has_value());
    worst = std::max(worst, std::abs(energy() - E0));
  }
  (void)kin_scale;
  std::printf(
      "[measured] multibody passive energy drift over 60 s: %.3e relative (|E0| = %.3f J)\n",
      worst / std::abs(E0), std::abs(E0));
  EXPECT_LT(worst / std::abs(E0), 1e-8);
}

// A load dropped from inside the cable length falls freely, snaps taut without NaN, and the
// along-cable velocity after the impulse obeys the restitution law; no tension is ever negative.
TEST(Multibody, SlackDropAndSnap) {
  for (double e : {0.0, 0.5}) {
    MultibodySimModel w = single_lift_mb(1e-3, 3.0, Vector3d(0, 0, -2.5 * 9.81));
    w.mb.cables[0].restitution = e;
    w.mb.cables[0].length = 2.0;
    w.initial[0].p = Vector3d(0, 0, -10);
    w.initial[1].p = Vector3d(0.3, 0, -9.0);  // 1.04 m away on a 2 m cable
    w.initially_slack = {true};
    MultibodySim s(w, 1);
    const MultibodyModel& m = s.model().mb;
    bool snapped = false;
    std::vector<double> row(s.columns().size());
    while (!s.done()) {
      const Vector3d v_load = mb_velocity(m, s.state().x, 1);
      const long before = s.state().snaps;
      ASSERT_FALSE(s.step().has_value());
      s.log_row(row.data());
      ASSERT_GE(s.plant().workspace().cable[0].tension, 0.0);
      if (!snapped && s.state().snaps == before) {
        // Free fall while slack.
        EXPECT_LT((mb_velocity(m, s.state().x, 1) - v_load - Vector3d(0, 0, 9.81e-3)).norm(), 1e-9);
      }
      if (!snapped && s.state().snaps > before) {
        snapped = true;
        EXPECT_TRUE(s.state().active[0]);
        // Along-cable rate right after the impulse = -e x rate before (the uav barely moves).
        const Vector3d u =
            (mb_position(m, s.state().x, 0) - mb_position(m, s.state().x, 1)).normalized();
        const double before_rate = -u.dot(v_load + Vector3d(0, 0, 9.81e-3));
        const double after_rate =
            u.dot(mb_velocity(m, s.state().x, 0) - mb_velocity(m, s.state().x, 1));
        EXPECT_NEAR(after_rate, -e * before_rate, 0.02 * std::abs(before_rate)) << "e = " << e;
        EXPECT_NEAR(s.plant().workspace().cable[0].length, 2.0, 1e-6);
      }
    }
    EXPECT_TRUE(snapped);
    EXPECT_TRUE(s.state().x.allFinite());
  }
}

// The restitution law exactly, on one impulse from a state with the cable just taut.
TEST(Multibody, ImpulseRestitutionLaw) {
  for (double e : {0.0, 0.3, 1.0}) {
    MultibodyModel m;
    m.bodies = {{"a", BodyKind::kRigid, 2.0, Vector3d(0.03, 0.04, 0.05)},
                {"b", BodyKind::kPoint, 0.5, Vector3d::Zero()}};
    CableSpec c;
    c.body_a = 0;
    c.body_b = 1;
    c.r_a = Vector3d(0.1, 0.0, 0.1);
    c.restitution = e;
    m.cables = {c};
    m.finalize();
    MbVector x(m.nx);
    mb_set_body(m, x, 0, Vector3d(0, 0, 0), Vector3d(0.1, 0, -0.5), Quat::Identity(),
                Vector3d(0.2, 0.1, 0));
    MbWorkspace ws;
    ws.init(m);
    mb_kinematics(m, ws, x);
    const Vector3d end_a = ws.cable.empty() ? Vector3d::Zero() : Vector3d(0.1, 0, 0.1);
    mb_set_body(m, x, 1, end_a + Vector3d(0.6, 0.0, 0.8), Vector3d(0.5, 0.2, 1.5));
    m.cables[0].length = 1.0;
    ws.init(m);
    mb_kinematics(m, ws, x);
    const double before = ws.cable[0].rate;
    ASSERT_GT(before, 0.0);
    ActiveSet active{0};
    ASSERT_EQ(mb_resolve_taut(m, ws, x, active), 1);
    mb_kinematics(m, ws, x);
    EXPECT_NEAR(ws.cable[0].rate, -e * before, 1e-12) << "e = " << e;
    EXPECT_NEAR(ws.cable[0].length, 1.0, 1e-12);
    EXPECT_TRUE(active[0]);
  }
}

// Two identical cables between the same points: the pseudo-inverse fallback gives the same
// motion as one cable, with the tension shared equally; a load directly below a multirotor gives
// the static tension m_L g.
TEST(Multibody, DegenerateConstraints) {
  MultibodySimModel one = single_lift_mb(1e-3, 2.0, Vector3d(0.5, 0, -2.75 * 9.81));
  one.initial[0].p = Vector3d(0, 0, -10);
  one.initial[1].p = Vector3d(1.0, 0, -10 + std::sqrt(4.2 * 4.2 - 1.0));
  MultibodySimModel two = one;
  two.mb.cables.push_back(two.mb.cables[0]);
  MultibodySim a(one, 1), b(two, 1);
  std::vector<double> ra(a.columns().size()), rb(b.columns().size());
  while (!a.done()) {
    ASSERT_FALSE(a.step().has_value());
    ASSERT_FALSE(b.step().has_value());
  }
  a.log_row(ra.data());
  b.log_row(rb.data());
  const MultibodyModel& m = a.model().mb;
  EXPECT_LT((mb_position(m, a.state().x, 1) - mb_position(m, b.state().x, 1)).norm(), 1e-9);
  EXPECT_NEAR(b.plant().workspace().cable[0].tension, b.plant().workspace().cable[1].tension, 1e-9);
  EXPECT_NEAR(b.plant().workspace().cable[0].tension + b.plant().workspace().cable[1].tension,
              a.plant().workspace().cable[0].tension, 1e-6);
  EXPECT_GT(b.plant().workspace().fallback_solves, 0);
  // Directly below, at rest, hovering force: tension = m_L g, no acceleration.
  MultibodySimModel v = single_lift_mb(1e-3, 1.0, Vector3d(0, 0, -2.75 * 9.81));
  v.initial[0].p = Vector3d(0, 0, -10);
  v.initial[1].p = Vector3d(0, 0, -5.8);
  MultibodySim s(v, 1);
  while (!s.done()) ASSERT_FALSE(s.step().has_value());
  std::vector<double> row(s.columns().size());
  s.log_row(row.data());
  EXPECT_NEAR(s.plant().workspace().cable[0].tension, 0.25 * 9.81, 1e-9);
  EXPECT_LT((mb_position(s.model().mb, s.state().x, 1) - Vector3d(0, 0, -5.8)).norm(), 1e-9);
}

// Resting contact: a rigid cable marked slack but at its length (within taut_gap) with the load
// at rest is taken back into the active set at the next step and holds the load, with no free
// fall and no snap; with the rule switched off (taut_gap = 0) the same start snaps.
TEST(Multibody, RestingContactRetakesANearlyTautCable) {
  for (const double gap : {1e-4, 0.0}) {
    // The multirotor's force holds both bodies: 2.5 kg + the 0.25 kg load.
    MultibodySimModel w = single_lift_mb(1e-2, 2.0, Vector3d(0, 0, -2.75 * 9.81));
    w.mb.taut_gap = gap;
    w.mb.cables[0].length = 2.0;
    w.initial[0].p = Vector3d(0, 0, -10);
    w.initial[1].p = Vector3d(0, 0, -10 + 2.0 - 5e-5);  // 50 um short of taut
    w.initially_slack = {true};
    MultibodySim s(w, 1);
    while (!s.done()) ASSERT_FALSE(s.step().has_value());
    const Vector3d v_load = mb_velocity(s.model().mb, s.state().x, 1);
    std::printf("[measured] resting contact, taut_gap %g: %ld snaps in 2 s, load speed %.2e m/s\n",
                gap, s.state().snaps, v_load.norm());
    if (gap > 0) {
      EXPECT_EQ(s.state().snaps, 0);
      EXPECT_TRUE(s.state().active[0]);
      EXPECT_LT(v_load.norm(), 1e-6);
    } else {
      EXPECT_GE(s.state().snaps, 1);
    }
  }
}

// (7.19) sigma = k (|L| - d) + c |L|': a cable pulls, never pushes. Slack (|L| <= d): no force;
// stretched and shortening fast enough that the damping term outweighs the spring: no force
// either, not a push.
TEST(Multibody, ElasticCableNeverPushes) {
  CableSpec c;
  c.length = 5.0;
  c.stiffness = 2000.0;
  c.damping = 40.0;
  EXPECT_EQ(elastic_tension(c, 4.9, 0.0), 0.0);
  EXPECT_EQ(elastic_tension(c, 4.9, 3.0), 0.0);
  EXPECT_NEAR(elastic_tension(c, 5.01, 0.0), 20.0, 1e-9);
  EXPECT_NEAR(elastic_tension(c, 5.01, 0.25), 30.0, 1e-9);
  // 0.01 m stretched, shortening at 1 m/s: 20 N - 40 N would push.
  EXPECT_EQ(elastic_tension(c, 5.01, -1.0), 0.0);
}
