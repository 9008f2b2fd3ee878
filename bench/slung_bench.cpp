// Speed of the physics step. Items processed = physics steps. Never run by the test suite.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "slung/sim/multibody_sim.hpp"
#include "slung/sim/single_lift_sim.hpp"

namespace {

slung::SingleLiftModel ch3_model(bool closed_loop) {
  slung::SingleLiftModel m;
  m.plant.m_c = m.uav.mass = 2.5;
  m.plant.m_L = 0.25;
  m.plant.L = 4.2;
  m.plant.d = 0.02;
  m.wind.mean = Eigen::Vector3d(1.5, 3.0, 0.0);
  m.rates.duration = 1e9;
  m.initial.theta_L = 0.2;
  if (closed_loop) {
    m.controller = slung::ControllerKind::kCh3;
    m.ch3.backstepping.model = m.plant;
    m.ch3.backstepping.model.d = 0.05;
    m.ch3.backstepping.model.epsilon = 0.01;
    m.ch3.trajectory.waypoints = {{Eigen::Vector3d(20, 0, -10), 0.0},
                                  {Eigen::Vector3d(0, 0, -10), 0.0}};
    m.ch3.shaper_enabled = m.ch3.feedback_enabled = m.ch3.sigmoid_enabled = true;
  } else {
    m.controller = slung::ControllerKind::kNone;
    m.open_loop_force = Eigen::Vector3d(0, 0, -2.75 * 9.81);
  }
  return m;
}

// N multirotors on a circle around one load (point mass or rigid body with attachment
// offsets), rigid cables, each multirotor cancelling its measured cable force; RK4 at 1 kHz.
slung::MultibodySimModel ring_model(int n, bool rigid_load) {
  using Eigen::Vector3d;
  slung::MultibodySimModel w;
  const double radius = 1.0 + 0.25 * n, len = 1.25 * radius;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    slung::MbUav u;
    u.body = k;
    u.autopilot.mode = slung::AutopilotMode::kIdealForce;
    u.angular_damping = 0.1;
    w.uavs.push_back(u);
    w.mb.bodies.push_back({"uav", slung::BodyKind::kRigid, u.params.mass, u.params.inertia});
    slung::MbInitialBody in;
    in.p = Vector3d(radius * std::cos(a), radius * std::sin(a), -10);
    w.initial.push_back(in);
  }
  w.load = n;
  w.mb.bodies.push_back({"load", rigid_load ? slung::BodyKind::kRigid : slung::BodyKind::kPoint,
                         0.5 * n, Vector3d(0.05, 0.05, 0.08)});
  const double r_load = rigid_load ? 0.2 : 0.0;
  const double h = std::sqrt(len * len - (radius - r_load) * (radius - r_load));
  slung::MbInitialBody load;
  load.p = Vector3d(0, 0, -10 + h);
  w.initial.push_back(load);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    slung::CableSpec c;
    c.body_a = k;
    c.body_b = n;
    c.r_b = Vector3d(r_load * std::cos(a), r_load * std::sin(a), 0);
    c.length = len;
    w.mb.cables.push_back(c);
  }
  w.controller = slung::MbControllerKind::kCancelConstraint;
  w.rates.duration = 1e9;
  return w;
}

template <class Sim>
void run_steps(benchmark::State& st, Sim& sim) {
  for (int i = 0; i < 200; ++i) (void)sim.step();  // warm up
  const auto saved = sim.state();
  long steps = 0;
  for (auto _ : st) {
    for (int i = 0; i < 500; ++i) benchmark::DoNotOptimize(sim.step());
    steps += 500;
    st.PauseTiming();
    sim.mutable_state() = saved;
    st.ResumeTiming();
  }
  st.SetItemsProcessed(steps);
}

// Kane plant + attitude autopilot + wind drag, constant force command, RK4 at 1 kHz.
void single_lift_open(benchmark::State& st) {
  slung::SingleLiftSim sim(ch3_model(false), 1);
  run_steps(st, sim);
}
// The same with the full Ch. 3 controller (reference model, shaper, delayed feedback,
// sigmoid, backstepping) at 100 Hz.
void single_lift_closed(benchmark::State& st) {
  slung::SingleLiftSim sim(ch3_model(true), 1);
  run_steps(st, sim);
}
void multibody_point(benchmark::State& st) {
  slung::MultibodySim sim(ring_model(static_cast<int>(st.range(0)), false), 1);
  run_steps(st, sim);
}
void multibody_rigid(benchmark::State& st) {
  slung::MultibodySim sim(ring_model(static_cast<int>(st.range(0)), true), 1);
  run_steps(st, sim);
}

BENCHMARK(single_lift_open);
BENCHMARK(single_lift_closed);
BENCHMARK(multibody_point)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);
BENCHMARK(multibody_rigid)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);

}  // namespace

BENCHMARK_MAIN();
