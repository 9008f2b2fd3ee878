#include "io/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace slung::io {

namespace fs = std::filesystem;

std::string bundled_scenario_dir() {
  if (const char* e = std::getenv("SLUNG_SCENARIOS")) return e;
  return SLUNG_SCENARIO_DIR;
}

namespace {

// A file written under a temporary name and renamed into place by commit().
class AtomicFile {
 public:
  explicit AtomicFile(const fs::path& final_path)
      : final_(final_path), tmp_(final_path.string() + ".tmp") {
    f_ = std::fopen(tmp_.c_str(), "w");
    if (!f_) throw std::runtime_error("cannot write " + tmp_.string());
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
  }
  ~AtomicFile() {
    if (f_) {
      std::fclose(f_);
      fs::remove(tmp_);
    }
  }
  std::FILE* get() { return f_; }
  void commit() {
    if (std::fclose(f_) != 0) throw std::runtime_error("cannot write " + tmp_.string());
    f_ = nullptr;
    fs::rename(tmp_, final_);
  }

 private:
  fs::path final_, tmp_;
  std::FILE* f_ = nullptr;
};

void write_text(const fs::path& p, const std::string& text) {
  AtomicFile f(p);
  std::fputs(text.c_str(), f.get());
  f.commit();
}

class Progress {
 public:
  explicit Progress(bool on) : on_(on && isatty(STDERR_FILENO)) {}
  void update(long done, long total) {
    if (!on_) return;
    const int pct = static_cast<int>(100 * done / std::max(total, 1L));
    if (pct == last_) return;
    last_ = pct;
    const int w = 40, fill = pct * w / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(fill, '#').c_str(),
                 std::string(w - fill, ' ').c_str(), pct);
    if (pct == 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  void finish() {
    if (on_ && last_ != 100) std::fputc('\n', stderr);
  }

 private:
  bool on_;
  int last_ = -1;
};

}  // namespace

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(opt.out_dir);
  fs::create_directories(out);
  RunResult res;

  SingleLiftSim sim(s.single_lift, s.seed);
  const std::vector<std::string> names = SingleLiftSim::columns();
  Series series;
  series.names = names;
  series.cols.assign(names.size(), {});
  std::vector<double> row(names.size());
  fmt::memory_buffer line;

  AtomicFile log(out / "log.csv");
  {
    std::string head;
    for (const std::string& n : names) head += (head.empty() ? "" : ",") + n;
    head += "\n";
    std::fputs(head.c_str(), log.get());
  }
  const auto emit = [&] {
    sim.log_row(row.data());
    for (double v : row)
      if (!std::isfinite(v)) return false;
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line.push_back(',');
      fmt::format_to(std::back_inserter(line), "{}", row[i]);
      series.cols[i].push_back(row[i]);
    }
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), log.get());
    return true;
  };

  Progress bar(opt.progress);
  const long total = sim.total_steps();
  while (true) {
    if (sim.log_due() && !emit()) {
      res.error = fmt::format("a logged value became non-finite at t = {} s", sim.state().t);
      break;
    }
    if (sim.done()) break;
    if (auto err = sim.step()) {
      res.error = *err;
      break;
    }
    if ((sim.state().tick & 1023) == 0) bar.update(sim.state().tick, total);
  }
  bar.update(sim.state().tick, total);
  bar.finish();
  res.ok = res.error.empty();
  res.physics_steps = sim.state().tick;
  log.commit();

  if (res.ok) {
    const ReferenceModelParams& r = s.single_lift.ch3.reference;
    res.metrics = single_lift_metrics(series, {r.v_max, r.a_max, r.j_max});
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // summary.json.
  using nlohmann::json;
  const SingleLiftModel& m = s.single_lift;
  json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["family"] = s.family;
  j["seed"] = s.seed;
  j["status"] = res.ok ? "ok" : "failed";
  if (!res.ok) j["error"] = res.error;
  j["duration_s"] = sim.state().t;
  j["physics_steps"] = res.physics_steps;
  j["wall_time_s"] = res.wall_time_s;
  j["integrator"] = m.integrator == IntegratorKind::kRk4 ? "rk4" : "rk45";
  if (m.integrator == IntegratorKind::kRk45)
    j["rk45"] = {{"accepted", sim.state().rk45_stats.accepted},
                 {"rejected", sim.state().rk45_stats.rejected},
                 {"forced", sim.state().rk45_stats.forced}};
  j["enums"] = json::object();
  j["bodies"] = {{"uav1", {{"mass_kg", m.plant.m_c}, {"kind", "multirotor"}}},
                 {"load", {{"mass_kg", m.plant.m_L}, {"kind", "point_mass"}}}};
  j["cables"] = {
      {"cable1", {{"from", "uav1"}, {"to", "load"}, {"length_m", m.plant.L}, {"kind", "rigid"}}}};
  j["events"] = json::array();
  j["metrics"] = json::object();
  for (const auto& [k, v] : res.metrics) j["metrics"][k] = v;
  write_text(out / "summary.json", j.dump(2) + "\n");
  write_text(out / "scenario.yaml", scenario::resolved_yaml(s));
  return res;
}

}  // namespace slung::io
