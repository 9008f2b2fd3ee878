#include "slung/io/run.hpp"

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

#include "slung/control/controllers.hpp"

namespace slung::io {

namespace fs = std::filesystem;

std::string resolve_scenario(const std::string& arg) {
  if (fs::exists(arg)) return arg;
  const std::string dir = bundled_scenario_dir();
  if (dir.empty())
    throw scenario::ScenarioError(fmt::format(
        "{}: no such scenario file (and no bundled scenarios: no data folder share/slung in {}; "
        "set SLUNG_SCENARIOS)",
        arg, data_dir_candidates_text()));
  const fs::path bundled = fs::path(dir) / (arg + ".yaml");
  if (fs::exists(bundled)) return bundled.string();
  const fs::path named = fs::path(dir) / arg;
  if (fs::exists(named)) return named.string();
  throw scenario::ScenarioError(
      fmt::format("{}: no such scenario file (nor a bundled scenario of that name; "
                  "see 'slung list')",
                  arg));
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

namespace {

// Events the driver reads off the state between steps.
struct EventLog {
  nlohmann::json list = nlohmann::json::array();
  std::vector<unsigned char> prev_active;
  void watch(const SingleLiftSim&) {}
  void watch(const MultibodySim& sim) {
    const auto& a = sim.state().active;
    if (prev_active.empty()) prev_active.assign(a.begin(), a.end());
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i] == prev_active[i] || sim.model().mb.cables[i].kind != CableKind::kRigid) continue;
      list.push_back({{"t", sim.state().t},
                      {"kind", a[i] ? "taut" : "slack"},
                      {"what", "cable" + std::to_string(i + 1)}});
      prev_active[i] = a[i];
    }
  }
  int seen = 0;
  void watch(const RecoverySim& sim) {
    const RecoverySimState& st = sim.state();
    for (; seen < st.n_events; ++seen) {
      const RecoveryEvent& e = st.events[static_cast<std::size_t>(seen)];
      nlohmann::json j = {{"t", e.t}, {"kind", e.kind}, {"what", e.what}};
      if (std::string(e.kind) == "catch") j["edge_distance_m"] = e.value;
      if (std::string(e.kind) == "miss") j["centre_distance_m"] = e.value;
      list.push_back(j);
    }
  }
};

// summary.json objects of the recovery family: bodies, cables, runway, net, enums, outcome.
void recovery_summary(const RecoverySim& sim, nlohmann::json& j) {
  using nlohmann::json;
  const RecoverySimModel& m = sim.model();
  j["bodies"] = json::object();
  for (int k = 0; k < 2; ++k)
    j["bodies"]["uav" + std::to_string(k + 1)] = {
        {"mass_kg", m.uavs[static_cast<std::size_t>(k)].params.mass}, {"kind", "multirotor"}};
  j["bodies"]["net"] = {{"mass_kg", m.mb.bodies[static_cast<std::size_t>(m.net)].mass},
                        {"kind", "rigid_body"}};
  j["bodies"]["fw"] = {{"mass_kg", m.fw_mass}, {"kind", "fixed_wing"}};
  j["cables"] = json::object();
  for (int i = 0; i < 2; ++i)
    j["cables"]["cable" + std::to_string(i + 1)] = {
        {"from", "uav" + std::to_string(i + 1)},
        {"to", "net"},
        {"length_m", m.mb.cables[static_cast<std::size_t>(i)].length},
        {"kind", "rigid"}};
  const VirtualRunway& rw = m.runway;
  const Vec3 rc = runway_recovery_point(rw);
  j["runway"] = {{"origin", {rw.origin.x(), rw.origin.y(), rw.origin.z()}},
                 {"heading_deg", rw.heading * 180.0 / 3.141592653589793},
                 {"recovery_point", {rc.x(), rc.y(), rc.z()}},
                 {"r_c_m", rw.r_c},
                 {"length_m", rw.length},
                 {"fence", {{"width_m", rw.fence.width}, {"height_m", rw.fence.height}}}};
  j["net"] = {{"width_m", m.net_width}, {"height_m", m.net_height}};
  json modes = json::array();
  for (int k = 0; k <= static_cast<int>(RecoveryMode::kAbort); ++k)
    modes.push_back(recovery_mode_name(static_cast<RecoveryMode>(k)));
  json gains = json::array();
  for (int k = 0; k < 3; ++k) gains.push_back(gain_profile_name(static_cast<GainProfile>(k)));
  j["enums"] = {{"sup.mode", modes}, {"sup.gain", gains}};
  const RecoveryOutcome& o = sim.state().out;
  j["abort"] = {{"reason", abort_reason_name(o.abort)},
                {"vehicle", o.abort_vehicle >= 0 ? json("uav" + std::to_string(o.abort_vehicle + 1))
                                                 : json(nullptr)},
                {"time_s", o.abort_time >= 0 ? json(o.abort_time) : json(nullptr)},
                {"fault", o.fault_what},
                {"fault_time_s", o.fault_time >= 0 ? json(o.fault_time) : json(nullptr)}};
}

nlohmann::json rk45_json(const Rk45Stats& st) {
  return {{"accepted", st.accepted}, {"rejected", st.rejected}, {"forced", st.forced}};
}

// The common loop: log at log ticks, step, stop at the end or at the first failure.
template <class Sim>
void run_loop(Sim& sim, const std::vector<std::string>& names, std::FILE* log, Series& series,
              EventLog& events, const RunOptions& opt, RunResult& res) {
  std::vector<double> row(names.size());
  fmt::memory_buffer line;
  std::string head;
  for (const std::string& n : names) head += (head.empty() ? "" : ",") + n;
  head += "\n";
  if (log) std::fputs(head.c_str(), log);
  series.names = names;
  series.cols.assign(names.size(), {});
  const auto emit = [&] {
    sim.log_row(row.data());
    for (double v : row)
      if (!std::isfinite(v)) return false;
    for (std::size_t i = 0; i < row.size(); ++i) series.cols[i].push_back(row[i]);
    if (!log) return true;
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line.push_back(',');
      fmt::format_to(std::back_inserter(line), "{}", row[i]);
    }
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), log);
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
    events.watch(sim);
    if ((sim.state().tick & 1023) == 0) bar.update(sim.state().tick, total);
  }
  bar.update(sim.state().tick, total);
  bar.finish();
  res.physics_steps = sim.state().tick;
}

}  // namespace

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(opt.out_dir);
  if (opt.write_files) fs::create_directories(out);
  RunResult res;
  using nlohmann::json;
  json j;
  Series series;
  EventLog events;
  std::unique_ptr<AtomicFile> log_file;
  if (opt.write_files) log_file = std::make_unique<AtomicFile>(out / "log.csv");
  std::FILE* log = log_file ? log_file->get() : nullptr;
  const auto commit_log = [&] {
    if (log_file) log_file->commit();
  };
  double t_end = 0;
  std::string integrator;
  if (s.family == "recovery") {
    const RecoverySimModel& m = s.recovery;
    RecoverySim sim(m, s.seed);
    run_loop(sim, sim.columns(), log, series, events, opt, res);
    t_end = sim.state().t;
    integrator = m.integrator == IntegratorKind::kRk4 ? "rk4" : "rk45";
    recovery_summary(sim, j);
    j["pseudo_inverse_solves"] = sim.plant().workspace().fallback_solves;
    commit_log();
    res.ok = res.error.empty();
    const RecoveryOutcome& o = sim.state().out;
    res.abort_reason = abort_reason_name(o.abort);
    if (res.ok) res.metrics = recovery_metrics(series, sim);
  } else if (s.family == "multibody") {
    const MultibodySimModel& m = s.multibody;
    MultibodySim sim(m, s.seed);
    run_loop(sim, sim.columns(), log, series, events, opt, res);
    t_end = sim.state().t;
    integrator = m.integrator == IntegratorKind::kRk4 ? "rk4" : "rk45";
    j["bodies"] = json::object();
    for (std::size_t k = 0; k < m.uavs.size(); ++k)
      j["bodies"]["uav" + std::to_string(k + 1)] = {{"mass_kg", m.uavs[k].params.mass},
                                                    {"kind", "multirotor"}};
    const BodySpec& lb = sim.model().mb.bodies[m.load];
    j["bodies"]["load"] = {{"mass_kg", lb.mass},
                           {"kind", lb.kind == BodyKind::kRigid ? "rigid_body" : "point_mass"}};
    j["cables"] = json::object();
    for (std::size_t i = 0; i < m.mb.cables.size(); ++i) {
      const CableSpec& c = m.mb.cables[i];
      j["cables"]["cable" + std::to_string(i + 1)] = {
          {"from", sim.model().mb.bodies[c.body_a].name},
          {"to", sim.model().mb.bodies[c.body_b].name},
          {"length_m", c.length},
          {"kind", c.kind == CableKind::kRigid ? "rigid" : "elastic"}};
    }
    j["pseudo_inverse_solves"] = sim.plant().workspace().fallback_solves;
    // Radio statistics per directed link (uavA->uavB).
    const Network& net = sim.state().net;
    j["links"] = json::object();
    for (std::size_t i = 0; i < net.params().links.size(); ++i) {
      const LinkParams& lp = net.params().links[i];
      const LinkStats& st = net.stats(static_cast<int>(i));
      j["links"]["uav" + std::to_string(lp.from + 1) + "->uav" + std::to_string(lp.to + 1)] = {
          {"sent", st.sent},
          {"delivered", st.delivered},
          {"dropped", st.dropped()},
          {"dropped_loss", st.dropped_loss},
          {"dropped_outage", st.dropped_outage},
          {"dropped_overflow", st.dropped_overflow},
          {"mean_latency_s", st.mean_latency()}};
    }
    if (m.integrator == IntegratorKind::kRk45) j["rk45"] = rk45_json(sim.state().rk45_stats);
    commit_log();
    res.ok = res.error.empty();
    if (res.ok) res.metrics = multibody_metrics(series, m);
  } else {
    const SingleLiftModel& m = s.single_lift;
    SingleLiftSim sim(m, s.seed);
    run_loop(sim, sim.columns(), log, series, events, opt, res);
    t_end = sim.state().t;
    integrator = m.integrator == IntegratorKind::kRk4 ? "rk4" : "rk45";
    j["bodies"] = {{"uav1", {{"mass_kg", m.plant.m_c}, {"kind", "multirotor"}}},
                   {"load", {{"mass_kg", m.plant.m_L}, {"kind", "point_mass"}}}};
    j["cables"] = {
        {"cable1", {{"from", "uav1"}, {"to", "load"}, {"length_m", m.plant.L}, {"kind", "rigid"}}}};
    if (m.integrator == IntegratorKind::kRk45) j["rk45"] = rk45_json(sim.state().rk45_stats);
    commit_log();
    res.ok = res.error.empty();
    if (res.ok) {
      // The reference model's limits (the backstepping controller's, else the defaults).
      const auto* bs = dynamic_cast<const BacksteppingSpec*>(m.controller.get());
      const ReferenceModelParams r = bs ? bs->params.reference : ReferenceModelParams{};
      res.metrics = single_lift_metrics(series, {r.v_max, r.a_max, r.j_max});
    }
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // summary.json.
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["family"] = s.family;
  j["seed"] = s.seed;
  j["status"] = res.ok ? "ok" : "failed";
  if (!res.ok) j["error"] = res.error;
  j["duration_s"] = t_end;
  j["physics_steps"] = res.physics_steps;
  j["wall_time_s"] = res.wall_time_s;
  j["integrator"] = integrator;
  if (!j.contains("enums")) j["enums"] = json::object();
  j["events"] = events.list;
  j["metrics"] = json::object();
  for (const auto& [k, v] : res.metrics) j["metrics"][k] = v;
  if (opt.write_files) {
    write_text(out / "summary.json", j.dump(2) + "\n");
    write_text(out / "scenario.yaml", scenario::resolved_yaml(s));
  }
  return res;
}

}  // namespace slung::io
