#include "slung/io/sweep.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "slung/io/run.hpp"
#include "slung/scenario/scenario.hpp"

namespace slung::io {

namespace fs = std::filesystem;

std::pair<double, double> wilson_interval(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

SweepResult run_sweep(const std::string& file, const std::vector<std::string>& overrides,
                      const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  // Parse once up front so bad input fails before any thread starts.
  const scenario::Scenario first =
      scenario::load_scenario(file, overrides, static_cast<long long>(opt.first_seed));
  SweepResult res;
  res.scenario = first.name;
  const int n = std::max(0, opt.seeds);
  res.runs.resize(static_cast<std::size_t>(n));
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min(jobs, std::max(n, 1)));
  res.jobs = jobs;
  if (!opt.out_dir.empty()) fs::create_directories(opt.out_dir);
  std::atomic<int> next{0}, done{0};
  std::mutex io_mutex;
  const bool tty = opt.progress && isatty(STDERR_FILENO);
  const auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      SweepRun& run = res.runs[static_cast<std::size_t>(i)];
      run.seed = opt.first_seed + static_cast<std::uint64_t>(i);
      try {
        const scenario::Scenario sc =
            scenario::load_scenario(file, overrides, static_cast<long long>(run.seed));
        RunOptions ro;
        ro.write_files = opt.keep_runs && !opt.out_dir.empty();
        char name[32];
        std::snprintf(name, sizeof name, "seed_%04llu", static_cast<unsigned long long>(run.seed));
        ro.out_dir = (fs::path(opt.out_dir.empty() ? "." : opt.out_dir) / name).string();
        const RunResult rr = run_scenario(sc, ro);
        run.ok = rr.ok;
        run.error = rr.error;
        run.wall_time_s = rr.wall_time_s;
        run.abort_reason = rr.abort_reason;
        const auto get = [&](const char* k, double def) {
          const auto it = rr.metrics.find(k);
          return it == rr.metrics.end() ? def : it->second;
        };
        run.caught = get("caught_count", 0) > 0;
        run.success = rr.ok && run.caught && run.abort_reason == "none";
        run.crossing_centre_distance_m = get("crossing_centre_distance_m", -1.0);
        run.uav1_peak_tension_n = get("uav1_peak_tension_n", 0.0);
        run.uav2_peak_tension_n = get("uav2_peak_tension_n", 0.0);
        run.catch_edge_distance_m = get("catch_edge_distance_m", 0.0);
      } catch (const std::exception& e) {
        run.ok = false;
        run.error = e.what();
      }
      const int d = ++done;
      if (tty) {
        std::lock_guard<std::mutex> lock(io_mutex);
        std::fprintf(stderr, "\rsweep: %d/%d runs", d, n);
        if (d == n) std::fputc('\n', stderr);
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  for (const SweepRun& r : res.runs) res.successes += r.success ? 1 : 0;
  res.success_rate = n > 0 ? static_cast<double>(res.successes) / n : 0.0;
  std::tie(res.wilson_low, res.wilson_high) = wilson_interval(res.successes, n);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!opt.out_dir.empty()) {
    const fs::path p = fs::path(opt.out_dir) / "sweep.json";
    const fs::path tmp = p.string() + ".tmp";
    {
      std::ofstream f(tmp);
      f << sweep_json(res);
      if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, p);
  }
  return res;
}

std::string sweep_json(const SweepResult& r) {
  using nlohmann::json;
  json j;
  j["scenario"] = r.scenario;
  j["runs"] = r.runs.size();
  j["successes"] = r.successes;
  j["success_rate"] = r.success_rate;
  j["success_rate_ci95"] = {r.wilson_low, r.wilson_high};
  j["interval"] = "Wilson score, 95 %";
  j["success"] = "caught and no abort";
  j["jobs"] = r.jobs;
  j["wall_time_s"] = r.wall_time_s;
  json runs = json::array();
  for (const SweepRun& x : r.runs) {
    json e = {
        {"seed", x.seed},
        {"ok", x.ok},
        {"caught", x.caught ? 1 : 0},
        {"success", x.success ? 1 : 0},
        {"miss_distance_m",
         x.crossing_centre_distance_m >= 0 ? json(x.crossing_centre_distance_m) : json(nullptr)},
        {"catch_edge_distance_m", x.caught ? json(x.catch_edge_distance_m) : json(nullptr)},
        {"uav1_peak_tension_n", x.uav1_peak_tension_n},
        {"uav2_peak_tension_n", x.uav2_peak_tension_n},
        {"abort_reason", x.abort_reason},
        {"wall_time_s", x.wall_time_s}};
    if (!x.ok) e["error"] = x.error;
    runs.push_back(e);
  }
  j["per_run"] = runs;
  return j.dump(2) + "\n";
}

}  // namespace slung::io
