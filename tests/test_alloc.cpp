// No heap allocation inside the step loop: every operator new is counted, and Eigen's own
// malloc guard (EIGEN_RUNTIME_NO_MALLOC) is armed while stepping.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "count_allocations.hpp"
#include "slung/control/controllers.hpp"
#include "slung/control/net_recovery_controller.hpp"
#include "slung/guidance/formation_path.hpp"
#include "slung/math/graph.hpp"
#include "slung/platform/links.hpp"
#include "slung/platform/navigation.hpp"
#include "slung/platform/sensors.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/recovery_sim.hpp"
#include "slung/world/single_lift_sim.hpp"

using namespace slung;

namespace {

SingleLiftModel full_model(AutopilotMode mode, IntegratorKind integ) {
  SingleLiftModel m;
  m.plant.d = 0.02;
  m.autopilot.mode = mode;
  m.integrator = integ;
  m.wind.mean = Eigen::Vector3d(1.5, 3.0, 0.0);
  m.wind.gusts.push_back({2.0, 1.0, Eigen::Vector3d(0, 2, 0)});
  m.wind.dryden.enabled = true;
  m.wind.dryden.sigma = Eigen::Vector3d(0.5, 0.5, 0.2);
  m.rates.duration = 10.0;
  auto spec = std::make_shared<BacksteppingSpec>();
  Ch3ControllerParams& c = spec->params;
  c.backstepping.model = m.plant;
  c.backstepping.model.d = 0.05;
  c.backstepping.model.epsilon = 0.01;
  c.trajectory.waypoints = {{Eigen::Vector3d(5, 0, -10), 0.0}};
  c.shaper_enabled = c.feedback_enabled = c.sigmoid_enabled = true;
  m.controller = spec;
  return m;
}

// Steps a simulation to the end, logging as scheduled, with every allocation counted.
template <class Sim>
void expect_no_allocation(Sim& sim) {
  std::vector<double> row(sim.columns().size());
  const long before = slung_test::allocations();
  Eigen::internal::set_is_malloc_allowed(false);
  while (!sim.done()) {
    if (sim.log_due()) sim.log_row(row.data());
    ASSERT_FALSE(sim.step().has_value());
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(slung_test::allocations() - before, 0);
}

}  // namespace

TEST(NoAllocation, ClosedLoopAttitudeRk4) {
  SingleLiftSim sim(full_model(AutopilotMode::kAttitude, IntegratorKind::kRk4), 3);
  expect_no_allocation(sim);
}
TEST(NoAllocation, ClosedLoopIdealRk45) {
  SingleLiftSim sim(full_model(AutopilotMode::kIdealForce, IntegratorKind::kRk45), 3);
  expect_no_allocation(sim);
}
TEST(NoAllocation, CounterSeesAllocations) {
  const long before = slung_test::allocations();
  // volatile: the pointer escapes, so the compiler may not elide the allocation pair.
  std::vector<double>* volatile v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(slung_test::allocations() - before, 2);
}

namespace {

// Three multirotors and a load; one cable starts slack so the snap (impulse) path runs too.
MultibodySimModel three_lift(bool rigid_load) {
  MultibodySimModel w;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0944 * k;
    MbUav u;
    u.body = k;
    u.autopilot.mode = k == 0 ? AutopilotMode::kAttitude : AutopilotMode::kIdealForce;
    w.uavs.push_back(u);
    w.mb.bodies.push_back({"uav", BodyKind::kRigid, u.params.mass, u.params.inertia});
    MbInitialBody in;
    in.p = Eigen::Vector3d(1.5 * std::cos(a), 1.5 * std::sin(a), -10);
    w.initial.push_back(in);
    CableSpec c;
    c.body_a = k;
    c.body_b = 3;
    c.r_a = Eigen::Vector3d(0, 0, 0.1);
    c.length = k == 2 ? 2.2 : 2.0;
    c.kind = k == 1 ? CableKind::kElastic : CableKind::kRigid;
    c.stiffness = 2000;
    c.damping = 20;
    w.mb.cables.push_back(c);
  }
  w.initially_slack = {false, false, true};
  w.mb.bodies.push_back({"load", rigid_load ? BodyKind::kRigid : BodyKind::kPoint, 0.5,
                         Eigen::Vector3d(0.02, 0.02, 0.02)});
  MbInitialBody load;
  load.p = Eigen::Vector3d(0, 0, -10 + 0.1 + std::sqrt(4.0 - 2.25));
  w.initial.push_back(load);
  w.load = 3;
  w.controller = std::make_shared<CancelConstraintSpec>();
  w.wind.mean = Eigen::Vector3d(1, 2, 0);
  w.rates.duration = 3.0;
  return w;
}

void expect_no_allocation_mb(const MultibodySimModel& m) {
  MultibodySim sim(m, 3);
  expect_no_allocation(sim);
  EXPECT_GT(sim.state().snaps, 0);  // the slack cable snapped taut inside the guarded loop
}

}  // namespace

TEST(NoAllocation, MultibodyPointLoad) {
  expect_no_allocation_mb(three_lift(false));
}
TEST(NoAllocation, MultibodyRigidLoad) {
  expect_no_allocation_mb(three_lift(true));
}

// Chapter 6 coordinated path following (path generator with automatic differentiation, the
// neighbours' messages) inside the guarded loop.
TEST(NoAllocation, MultibodyPathFollowing) {
  MultibodySimModel w;
  auto spec = std::make_shared<PathFollowingSpec>();
  PathFollowingParams& p = spec->params;
  p.path.speed = {0.5, 3.0, 0.0, 5.0, 10.0, 20.0};
  for (int k = 0; k < 3; ++k) {
    p.path.mu.push_back(1.0);
    p.path.l.push_back(2.0944 * k);
    p.path.length.push_back(2.0);
  }
  p.graph = line_graph(3);
  p.gamma0 = {0.3, 0.0, -0.3};
  for (int k = 0; k < 3; ++k) {
    MbUav u;
    u.body = k;
    u.params.mass = 4.0;
    w.uavs.push_back(u);
    w.mb.bodies.push_back({"uav", BodyKind::kRigid, u.params.mass, u.params.inertia});
    MbInitialBody in;
    in.p = formation_path(p.path, k, 0.0).p;
    w.initial.push_back(in);
    CableSpec c;
    c.body_a = k;
    c.body_b = 3;
    c.length = 2.0;
    w.mb.cables.push_back(c);
  }
  w.mb.bodies.push_back({"load", BodyKind::kPoint, 1.0, Eigen::Vector3d(0.02, 0.02, 0.02)});
  MbInitialBody load;
  load.p = formation_path(p.path, -1, 0.0).p;
  w.initial.push_back(load);
  w.initially_slack = {false, false, false};
  w.load = 3;
  w.controller = spec;
  w.rates.duration = 3.0;
  w.rates.dt = 0.01;
  w.rates.control_period = 0.01;
  w.rates.sensor_period = 0.01;
  // On-board sensors, fused navigation and a TDMA radio with an outage, too.
  w.sensors.assign(3, VehicleSensorParams{});
  for (VehicleSensorParams& s : w.sensors) s.perfect = false;
  LinkParams proto;
  proto.outages.push_back({1.0, 1.3});
  w.links = NetworkParams::full_mesh(3, proto, 0.01);
  MultibodySim sim(w, 3);
  expect_no_allocation(sim);
  const auto& pf = dynamic_cast<const PathFollowingController&>(sim.agent(0).controller());
  EXPECT_GT(pf.state().gamma, 1.0);  // it moved along the path
  EXPECT_GT(sim.agent(0).sensors().gnss_samples(), 20);
  EXPECT_GT(sim.state().net.stats(0).dropped_outage, 0);
}

namespace {

PlatformTruth moving(double t) {
  PlatformTruth x;
  x.p = Eigen::Vector3d(3 * std::sin(t), 2 * std::cos(t), -10);
  x.v = Eigen::Vector3d(3 * std::cos(t), -2 * std::sin(t), 0);
  x.a = Eigen::Vector3d(-3 * std::sin(t), -2 * std::cos(t), 0);
  x.R = rotation_zyx(0.1 * std::sin(t), 0.1 * std::cos(t), 0.3 * t);
  x.wire_n = Eigen::Vector3d(0.1 * std::sin(t), 0.0, 1.0).normalized();
  x.tension = 10.0;
  return x;
}

}  // namespace

// Every sensor (with an RTK loss), the fused navigation filter (roll-back and replay of delayed
// GNSS) and a TDMA network with loss and an outage, stepped 20,000 ticks after init.
TEST(NoAllocation, PlatformSensorsNetworkNavigation) {
  const double dt = 0.01;
  GnssParams gp;
  gp.intervals = {{50.0, 80.0, GnssFix::kLost}};
  GnssReceiver gnss;
  gnss.init(gp, dt, 1);
  Telemetry tel;
  tel.init(TelemetryParams{}, dt, 2);
  Imu imu;
  imu.init(ImuParams{}, dt, 3);
  GimbalEncoders gim;
  gim.init(GimbalParams{}, dt, 4);
  LoadCell cell;
  cell.init(LoadCellParams{}, dt, 5);
  BatteryParams bp;
  BatteryState bat;
  battery_init(bp, bat);
  Navigation nav;
  nav.init(NavParams{}, moving(0).p, moving(0).v);
  LinkParams lp;
  lp.latency = 0.02;
  lp.loss = 0.1;
  lp.outages = {{30.0, 40.0}};
  NetworkParams np = NetworkParams::full_mesh(4, lp, 0.005);
  np.queue_capacity = 8;
  Network net;
  net.init(np, 6);
  Inbox inbox;
  inbox.init(16);
  long delivered = 0, fixes = 0;

  const long before = slung_test::allocations();
  Eigen::internal::set_is_malloc_allowed(false);
  for (long k = 0; k < 20000; ++k) {
    const double t = static_cast<double>(k) * dt;
    const PlatformTruth x = moving(t);
    ImuSample is;
    if (imu.step(t, x, is)) nav.imu(is.t_meas, is.f_b, x.R);
    GnssSample gs;
    if (gnss.step(t, x, gs)) {
      nav.gnss(gs);
      ++fixes;
    }
    TelemetrySample ts;
    tel.step(t, x, ts);
    GimbalSample gm;
    gim.step(t, x, gm);
    LoadCellSample ls;
    cell.step(t, x, ls);
    battery_step(bp, bat, 30.0, dt);
    const NavEstimate e = nav.estimate(t);
    Message m;
    m.from = static_cast<int>(k % 4);
    m.to = kBroadcast;
    m.count = 6;
    for (int i = 0; i < 3; ++i) {
      m.data[static_cast<std::size_t>(i)] = e.p(i);
      m.data[static_cast<std::size_t>(3 + i)] = e.v(i);
    }
    net.send(m, t);
    for (int node = 0; node < 4; ++node) {
      inbox.clear();
      delivered += net.deliver(t, node, inbox);
    }
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(slung_test::allocations() - before, 0);
  EXPECT_GT(delivered, 10000);
  EXPECT_EQ(fixes, 1998);
  EXPECT_GT(nav.updates(), 1990);
}

// The net-recovery world: both multirotors, net, fixed-wing, network, GNSS, failsafes; a catch
// and an abort happen inside the counted loop.
TEST(NoAllocation, RecoverySimCatchAndAbort) {
  for (const bool with_fault : {false, true}) {
    RecoverySimModel m;
    MbUav u;
    u.params.mass = 2.2;
    m.uavs = {u, u};
    m.uavs[1].body = 1;
    RectanglePatternSpec ps;
    ps.length = 500;
    ps.width = 150;
    m.pattern = rectangular_pattern(ps);
    const LegEnds leg = landing_leg(m.pattern);
    m.runway = runway_along_leg(leg.start, leg.end, 0.7, 40.0, 200.0, {20.0, 10.0});
    m.fw_initial.p = runway_recovery_point(m.runway) - Vec3(150, 0, 0);
    m.fw_initial.airspeed = 12.0;
    m.fw_nav_gnss.default_fix = GnssFix::kLost;
    m.fw_nav_gnss.latency = 0.0;
    m.mb.bodies = {{"uav1", BodyKind::kRigid, 2.2, u.params.inertia},
                   {"uav2", BodyKind::kRigid, 2.2, u.params.inertia},
                   {"net", BodyKind::kRigid, 0.6, Vec3(1.7, 0.45, 1.25)},
                   {"fw", BodyKind::kPoint, 1.5, Vec3(0.01, 0.01, 0.01)}};
    MbInitialBody net0;
    net0.p = m.runway.origin;
    for (int k = 0; k < 2; ++k) {
      const Vec3 corner(0.0, k == 0 ? -2.5 : 2.5, -1.5);
      MbInitialBody b;
      b.p = net0.p + corner + Vec3(0, 0, -3.0);
      m.initial.push_back(b);
      CableSpec c;
      c.body_a = k;
      c.body_b = 2;
      c.r_b = corner;
      c.length = 3.0;
      m.mb.cables.push_back(c);
    }
    m.initial.push_back(net0);
    auto team = std::make_shared<NetRecoverySpec>();
    team->params.passivity.graph = complete_graph(2);
    team->params.passivity.x_d = {m.initial[0].p, m.initial[1].p};
    m.network = NetworkParams::full_mesh(3, LinkParams{}, 0.0);
    m.wind.mean = Vec3(-3.5, 0, 0);
    m.wind.dryden.enabled = true;
    m.wind.dryden.sigma = Vec3(0.3, 0.3, 0.1);
    m.rates = {0.002, 25.0, 0.02, 0.01, 0.02};
    net_recovery_plan(team->params, m.runway, m.gate, m.initial[0].p, m.initial[1].p,
                      m.initial[2].p, 0.6, m.rates.dt, m.rates.control_period);
    m.controller = team;
    if (with_fault) m.faults.push_back({RecoveryFaultKind::kPilot, 14.0, 0});
    RecoverySim sim(m, 3);
    expect_no_allocation(sim);
    EXPECT_EQ(sim.state().caught, !with_fault);
    EXPECT_EQ(sim.state().released, with_fault);
  }
}
