// Speed of the physics step. Items processed = physics steps. Never run by the test suite.
#include <benchmark/benchmark.h>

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

void run_steps(benchmark::State& st, const slung::SingleLiftModel& m) {
  slung::SingleLiftSim sim(m, 1);
  for (int i = 0; i < 1000; ++i) (void)sim.step();  // warm up
  const slung::SingleLiftState saved = sim.state();
  long steps = 0;
  for (auto _ : st) {
    for (int i = 0; i < 1000; ++i) benchmark::DoNotOptimize(sim.step());
    steps += 1000;
    st.PauseTiming();
    sim.mutable_state() = saved;
    st.ResumeTiming();
  }
  st.SetItemsProcessed(steps);
}

// Kane plant + attitude autopilot + wind drag, constant force command, RK4 at 1 kHz.
void single_lift_open(benchmark::State& st) {
  run_steps(st, ch3_model(false));
}
// The same with the full Ch. 3 controller (reference model, shaper, delayed feedback,
// sigmoid, backstepping) at 100 Hz.
void single_lift_closed(benchmark::State& st) {
  run_steps(st, ch3_model(true));
}

BENCHMARK(single_lift_open);
BENCHMARK(single_lift_closed);

}  // namespace

BENCHMARK_MAIN();
