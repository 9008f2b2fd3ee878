// Speed of the physics step. Items processed = physics steps. Never run by the test suite.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#ifdef SLUNG_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include <memory>

#include "slung/control/controllers.hpp"
#include "slung/io/data_dir.hpp"
#include "slung/scenario/scenario.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/recovery_sim.hpp"
#include "slung/world/single_lift_sim.hpp"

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
    auto spec = std::make_shared<slung::BacksteppingSpec>();
    slung::Ch3ControllerParams& c = spec->params;
    c.backstepping.model = m.plant;
    c.backstepping.model.d = 0.05;
    c.backstepping.model.epsilon = 0.01;
    c.trajectory.waypoints = {{Eigen::Vector3d(20, 0, -10), 0.0},
                              {Eigen::Vector3d(0, 0, -10), 0.0}};
    c.shaper_enabled = c.feedback_enabled = c.sigmoid_enabled = true;
    m.controller = spec;
  } else {
    m.controller = slung::constant_force(Eigen::Vector3d(0, 0, -2.75 * 9.81));
  }
  return m;
}

// N multirotors on a circle around one load (point mass or rigid body with attachment
// offsets), rigid cables. Each multirotor applies the constant force that holds the static
// equilibrium (its weight, its share of the load, and the cable's horizontal pull), and the
// load starts swinging at 0.5 m/s; RK4 at 1 kHz. The MuJoCo model below is the same system.
struct Ring {
  int n;
  double radius, len, r_load, h, m_uav = 2.5, m_load;
};

Ring ring_geometry(int n, bool rigid_load) {
  Ring g{n, 1.0 + 0.25 * n, 0, rigid_load ? 0.2 : 0.0, 0, 2.5, 0.5 * n};
  g.len = 1.25 * g.radius;
  g.h = std::sqrt(g.len * g.len - (g.radius - g.r_load) * (g.radius - g.r_load));
  return g;
}

slung::MultibodySimModel ring_model(int n, bool rigid_load) {
  using Eigen::Vector3d;
  const Ring g = ring_geometry(n, rigid_load);
  slung::MultibodySimModel w;
  auto open_loop = std::make_shared<slung::OpenLoopSpec>();  // each uav pulls outward, constant
  const double pull = g.m_load * 9.81 * (g.radius - g.r_load) / (n * g.h);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    slung::MbUav u;
    u.body = k;
    u.params.mass = g.m_uav;
    u.params.drag = {};
    u.autopilot.mode = slung::AutopilotMode::kIdealForce;
    open_loop->vehicles.push_back(
        {Vector3d(pull * std::cos(a), pull * std::sin(a), -(g.m_uav + g.m_load / n) * 9.81),
         Vector3d::Zero(), 0.0});
    w.uavs.push_back(u);
    w.mb.bodies.push_back({"uav", slung::BodyKind::kRigid, u.params.mass, u.params.inertia});
    slung::MbInitialBody in;
    in.p = Vector3d(g.radius * std::cos(a), g.radius * std::sin(a), -10);
    w.initial.push_back(in);
  }
  w.load = n;
  w.load_drag = {};
  w.mb.bodies.push_back({"load", rigid_load ? slung::BodyKind::kRigid : slung::BodyKind::kPoint,
                         g.m_load, Vector3d(0.05, 0.05, 0.08)});
  slung::MbInitialBody load;
  load.p = Vector3d(0, 0, -10 + g.h);
  load.v = Vector3d(0.5, 0, 0);
  w.initial.push_back(load);
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    slung::CableSpec c;
    c.body_a = k;
    c.body_b = n;
    c.r_b = Vector3d(g.r_load * std::cos(a), g.r_load * std::sin(a), 0);
    c.length = g.len;
    w.mb.cables.push_back(c);
  }
  w.controller = open_loop;
  w.rates.duration = 1e9;
  return w;
}

// Largest stretch of a rigid cable beyond its length (m) at the current state.
double overstretch(const slung::MultibodySim& sim) {
  double e = 0;
  for (std::size_t i = 0; i < sim.model().mb.cables.size(); ++i)
    e = std::max(e, sim.plant().workspace().cable[i].length - sim.model().mb.cables[i].length);
  return e;
}
double overstretch(const slung::SingleLiftSim&) {
  return 0.0;
}

template <class Sim>
void run_steps(benchmark::State& st, Sim& sim) {
  for (int i = 0; i < 200; ++i) (void)sim.step();  // warm up
  const auto saved = sim.state();
  long steps = 0;
  double stretch = 0;
  for (auto _ : st) {
    for (int i = 0; i < 500; ++i) benchmark::DoNotOptimize(sim.step());
    steps += 500;
    stretch = std::max(stretch, overstretch(sim));
    st.PauseTiming();
    sim.mutable_state() = saved;
    st.ResumeTiming();
  }
  st.SetItemsProcessed(steps);
  st.counters["overstretch_m"] = stretch;
}

// The same 500 steps every batch from a fresh simulation after the warm-up (the controller's
// state lives in the agent, outside the plant state that run_steps restores).
template <class Sim, class Model>
void run_fresh(benchmark::State& st, const Model& m) {
  long steps = 0;
  for (auto _ : st) {
    st.PauseTiming();
    auto sim = std::make_unique<Sim>(m, 1);
    for (int i = 0; i < 200; ++i) (void)sim->step();  // warm up
    st.ResumeTiming();
    for (int i = 0; i < 500; ++i) benchmark::DoNotOptimize(sim->step());
    steps += 500;
  }
  st.SetItemsProcessed(steps);
  st.counters["overstretch_m"] = 0.0;
}

// Kane plant + attitude autopilot + wind drag, constant force command, RK4 at 1 kHz.
void single_lift_open(benchmark::State& st) {
  slung::SingleLiftSim sim(ch3_model(false), 1);
  run_steps(st, sim);
}
// The same with the full Ch. 3 controller (reference model, shaper, delayed feedback,
// sigmoid, backstepping) at 100 Hz.
void single_lift_closed(benchmark::State& st) {
  run_fresh<slung::SingleLiftSim>(st, ch3_model(true));
}
void multibody_point(benchmark::State& st) {
  slung::MultibodySim sim(ring_model(static_cast<int>(st.range(0)), false), 1);
  run_steps(st, sim);
}
void multibody_rigid(benchmark::State& st) {
  slung::MultibodySim sim(ring_model(static_cast<int>(st.range(0)), true), 1);
  run_steps(st, sim);
}

// A bundled scenario stepped from its start (a fresh world whenever it ends, outside the
// timing). Items processed = physics steps.
template <class Sim, class Model>
void run_scenario(benchmark::State& st, const Model& m, std::uint64_t seed) {
  auto sim = std::make_unique<Sim>(m, seed);
  long steps = 0;
  for (auto _ : st) {
    for (int i = 0; i < 500; ++i) {
      if (sim->done()) {
        st.PauseTiming();
        sim = std::make_unique<Sim>(m, seed);
        st.ResumeTiming();
      }
      benchmark::DoNotOptimize(sim->step());
    }
    steps += 500;
  }
  st.SetItemsProcessed(steps);
}
slung::scenario::Scenario bundled(const char* name) {
  return slung::scenario::load_scenario(slung::io::bundled_scenario_dir() + "/" + name + ".yaml",
                                        {});
}
// Ch. 6: three multirotors, coordinated path following (AD path generator), RK4 at 100 Hz.
void ch6_circle(benchmark::State& st) {
  const auto sc = bundled("ch6_circle");
  run_scenario<slung::MultibodySim>(st, sc.multibody, sc.seed);
}
// Ch. 7 Design 2 with every vehicle on its own RTK/IMU agent (fused navigation), 1 kHz.
void ch7_design2_rtk_fused(benchmark::State& st) {
  const auto sc = bundled("ch7_design2_rtk_fused");
  run_scenario<slung::MultibodySim>(st, sc.multibody, sc.seed);
}
// Ch. 8: two multirotors, the net, the fixed-wing, supervisor and failsafes, 500 Hz.
void ch8_recovery(benchmark::State& st) {
  const auto sc = bundled("ch8_recovery");
  run_scenario<slung::RecoverySim>(st, sc.recovery, sc.seed);
}
BENCHMARK(ch6_circle);
BENCHMARK(ch7_design2_rtk_fused);
BENCHMARK(ch8_recovery);

BENCHMARK(single_lift_open);
BENCHMARK(single_lift_closed);
BENCHMARK(multibody_point)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);
BENCHMARK(multibody_rigid)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);

#ifdef SLUNG_HAVE_MUJOCO
// The same ring in MuJoCo 2.2 (z up): free bodies for the multirotors and the load, spatial
// tendons with a length limit [0, d] as cables, the same constant applied forces, dt = 1 ms, RK4.
std::string ring_mjcf(const Ring& g) {
  std::string bodies, tendons;
  for (int k = 0; k < g.n; ++k) {
    const double a = 2 * std::numbers::pi * k / g.n;
    bodies += "<body name='uav" + std::to_string(k) + "' pos='" +
              std::to_string(g.radius * std::cos(a)) + " " +
              std::to_string(g.radius * std::sin(a)) +
              " 10'><freejoint/><inertial pos='0 0 0' mass='" + std::to_string(g.m_uav) +
              "' diaginertia='0.035 0.035 0.06'/><site name='s" + std::to_string(k) + "'/></body>";
    tendons += "<spatial limited='true' range='0 " + std::to_string(g.len) + "'><site site='s" +
               std::to_string(k) + "'/><site site='l" + std::to_string(k) + "'/></spatial>";
  }
  std::string load_sites;
  for (int k = 0; k < g.n; ++k) {
    const double a = 2 * std::numbers::pi * k / g.n;
    load_sites += "<site name='l" + std::to_string(k) + "' pos='" +
                  std::to_string(g.r_load * std::cos(a)) + " " +
                  std::to_string(g.r_load * std::sin(a)) + " 0'/>";
  }
  bodies += "<body name='load' pos='0 0 " + std::to_string(10 - g.h) +
            "'><freejoint/><inertial pos='0 0 0' mass='" + std::to_string(g.m_load) +
            "' diaginertia='0.05 0.05 0.08'/>" + load_sites + "</body>";
  return "<mujoco><option timestep='0.001' integrator='RK4' gravity='0 0 -9.81'/><worldbody>" +
         bodies + "</worldbody><tendon>" + tendons + "</tendon></mujoco>";
}

void mujoco_ring(benchmark::State& st, bool rigid_load) {
  const Ring g = ring_geometry(static_cast<int>(st.range(0)), rigid_load);
  const std::string path = "/tmp/slung_bench_ring_" + std::to_string(g.n) + ".xml";
  if (FILE* f = std::fopen(path.c_str(), "w")) {
    const std::string xml = ring_mjcf(g);
    std::fwrite(xml.data(), 1, xml.size(), f);
    std::fclose(f);
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  if (!m) {
    st.SkipWithError(err);
    return;
  }
  mjData* d = mj_makeData(m);
  const double pull = g.m_load * 9.81 * (g.radius - g.r_load) / (g.n * g.h);
  for (int k = 0; k < g.n; ++k) {
    const double a = 2 * std::numbers::pi * k / g.n;
    mjtNum* f = d->xfrc_applied + 6 * (k + 1);
    f[0] = pull * std::cos(a);
    f[1] = pull * std::sin(a);
    f[2] = (g.m_uav + g.m_load / g.n) * 9.81;
  }
  d->qvel[6 * g.n] = 0.5;  // the load's free joint: 0.5 m/s along x
  for (int i = 0; i < 200; ++i) mj_step(m, d);
  mjData* saved = mj_copyData(nullptr, m, d);
  long steps = 0;
  double stretch = 0;
  for (auto _ : st) {
    for (int i = 0; i < 500; ++i) mj_step(m, d);
    steps += 500;
    for (int k = 0; k < g.n; ++k) stretch = std::max(stretch, d->ten_length[k] - g.len);
    st.PauseTiming();
    mj_copyData(d, m, saved);
    st.ResumeTiming();
  }
  st.SetItemsProcessed(steps);
  st.counters["overstretch_m"] = stretch;
  mj_deleteData(saved);
  mj_deleteData(d);
  mj_deleteModel(m);
}
void mujoco_point(benchmark::State& st) {
  mujoco_ring(st, false);
}
void mujoco_rigid(benchmark::State& st) {
  mujoco_ring(st, true);
}
BENCHMARK(mujoco_point)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);
BENCHMARK(mujoco_rigid)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64);
#endif

}  // namespace

BENCHMARK_MAIN();
