// Seeded Monte-Carlo sweeps of one scenario: N runs with seeds first_seed .. first_seed + N - 1
// (the seed changes gusts/turbulence, the fixed-wing's GPS error, sensor noise), in parallel on
// J std::thread workers; results are stored by seed index, so the output does not depend on J.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace slung::io {

struct SweepOptions {
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int jobs = 0;            // 0: std::thread::hardware_concurrency()
  std::string out_dir;     // DIR/sweep.json (empty: nothing written)
  bool keep_runs = false;  // also write every run's folder DIR/seed_NNNN
  bool progress = false;   // progress on stderr when it is a terminal
};

struct SweepRun {
  std::uint64_t seed = 0;
  bool ok = false;
  std::string error;
  bool caught = false;
  bool success = false;                      // caught and not aborted
  double crossing_centre_distance_m = -1.0;  // first crossing's distance from the net centre
  double uav1_peak_tension_n = 0.0, uav2_peak_tension_n = 0.0;
  double catch_edge_distance_m = 0.0;
  std::string abort_reason = "none";
  double wall_time_s = 0.0;
};

struct SweepResult {
  std::string scenario;
  std::vector<SweepRun> runs;
  int successes = 0;
  double success_rate = 0.0;
  double wilson_low = 0.0, wilson_high = 0.0;  // 95 % Wilson score interval
  double wall_time_s = 0.0;
  int jobs = 1;
};

// Wilson score interval for k successes in n trials (z = 1.96: 95 %).
std::pair<double, double> wilson_interval(int k, int n, double z = 1.96);

// Runs the sweep (throws ScenarioError on bad input, before any run starts).
SweepResult run_sweep(const std::string& file, const std::vector<std::string>& overrides,
                      const SweepOptions& opt);

// sweep.json text.
std::string sweep_json(const SweepResult& r);

}  // namespace slung::io
