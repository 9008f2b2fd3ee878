// Golden runs: "a refactor moves no number". Every bundled scenario is run once, through the
// RunSession that `slung run` drives, and must keep
//   - every log column recorded in tests/golden/log_columns.tsv, bit for bit (the FNV-1a hash
//     of its values, scripts/golden_logs.py); new columns are allowed;
//   - its headline results recorded in tests/golden/metrics.json (scripts/golden_metrics.py):
//     summary.json's status, physics steps, every metric, and the events (kind, what, time).
//     New metrics are allowed; a recorded one that is gone or moved fails, naming the scenario,
//     the metric, the recorded and the new value.
// The runs are deterministic (same scenario and seed: bit-identical output), so the metrics'
// tolerance is tight: relative and absolute bounds from the file (1e-9 and 1e-12), event times
// to 1e-9 s. When an issue asks for a change in behaviour, regenerate both files with
// `bash scripts/golden.sh` and show its diff of the metrics in the closing note.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "slung/io/run.hpp"
#include "slung/io/session.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Golden {
  long rows = 0;
  std::uint64_t hash = 0;
};

// FNV-1a 64 over the little-endian bytes of each double (scripts/golden_logs.py).
std::uint64_t fnv(const std::vector<double>& col) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (double v : col) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (unsigned char c : b) h = (h ^ c) * 0x100000001B3ULL;
  }
  return h;
}

// What a run comes to against the sanity bounds, from its log: the deepest fall of a
// multirotor, the load or the net below the lowest of them at the start, the largest
// |cmd.F| / thrust_max (and the longest stretch over half the bound), the single-lift tracking
// error |uav1.p - ref.p|, and the closest two multirotors come.
struct Margins {
  double fall_m = 0, command_ratio = 0, command_over_half_s = 0, tracking_m = 0,
         separation_m = 1e300;
};

Margins margins(const scenario::Scenario& sc, const io::Series& s) {
  const std::vector<double> thrust = scenario::thrust_max(sc);
  const auto& t = s["t"];
  const std::size_t n = t.size(), nu = thrust.size();
  const auto col = [&](const std::string& c) { return &s[c]; };
  std::vector<const std::vector<double>*> z;
  for (std::size_t k = 0; k < nu; ++k) z.push_back(col("uav" + std::to_string(k + 1) + ".p.z"));
  for (const char* b : {"load.p.z", "net.p.z"})
    if (s.has(b)) z.push_back(col(b));
  Margins m;
  double z0 = -1e300;
  for (const auto* c : z) z0 = std::max(z0, (*c)[0]);
  const auto vec = [&](const std::string& base, std::size_t i) {
    return std::array<double, 3>{s[base + ".x"][i], s[base + ".y"][i], s[base + ".z"][i]};
  };
  const auto dist = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  std::vector<double> over_since(nu, -1);
  const bool single = sc.family != "recovery" && sc.family != "multibody";
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto* c : z) m.fall_m = std::max(m.fall_m, (*c)[i] - z0);
    for (std::size_t k = 0; k < nu; ++k) {
      const std::string u = "uav" + std::to_string(k + 1);
      const double r = dist(vec(u + ".cmd.F", i), {0, 0, 0}) / thrust[k];
      m.command_ratio = std::max(m.command_ratio, r);
      if (r > sc.sanity.max_command_ratio / 2) {
        if (over_since[k] < 0) over_since[k] = t[i];
        m.command_over_half_s = std::max(m.command_over_half_s, t[i] - over_since[k]);
      } else {
        over_since[k] = -1;
      }
      for (std::size_t j = k + 1; j < nu; ++j)
        m.separation_m = std::min(
            m.separation_m, dist(vec(u + ".p", i), vec("uav" + std::to_string(j + 1) + ".p", i)));
    }
    if (single && s.has("ref.p.x"))
      m.tracking_m = std::max(m.tracking_m, dist(vec("uav1.p", i), vec("ref.p", i)));
  }
  return m;
}

std::map<std::string, std::map<std::string, Golden>> read_log_columns() {
  std::ifstream in(SLUNG_GOLDEN_LOGS);
  std::map<std::string, std::map<std::string, Golden>> golden;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string scenario, column, hash;
    Golden g;
    ss >> scenario >> column >> g.rows >> hash;
    g.hash = std::stoull(hash, nullptr, 16);
    golden[scenario][column] = g;
  }
  return golden;
}

json read_metrics() {
  std::ifstream in(SLUNG_GOLDEN_METRICS);
  return in ? json::parse(in) : json::object();
}

// The bundled scenarios (the build tree's copies, as `slung list` shows them).
std::vector<std::string> bundled() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(io::bundled_scenario_dir()))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool close(double recorded, double now, double rel, double abs) {
  if (std::isnan(recorded) || std::isnan(now)) return std::isnan(recorded) && std::isnan(now);
  return std::abs(now - recorded) <= abs + rel * std::abs(recorded);
}

double number(const json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

class GoldenRuns : public ::testing::TestWithParam<std::string> {};

}  // namespace

// Both golden files cover exactly the bundled scenarios: a new scenario needs its golden entries.
TEST(GoldenFiles, CoverEveryBundledScenario) {
  const auto logs = read_log_columns();
  const json metrics = read_metrics();
  ASSERT_TRUE(metrics.contains("scenarios")) << SLUNG_GOLDEN_METRICS;
  std::set<std::string> in_logs, in_metrics;
  for (const auto& [name, cols] : logs) in_logs.insert(name);
  for (const auto& [name, rec] : metrics.at("scenarios").items()) in_metrics.insert(name);
  const std::vector<std::string> b = bundled();
  const std::set<std::string> all(b.begin(), b.end());
  EXPECT_GE(all.size(), 26u);
  EXPECT_EQ(in_logs, all) << SLUNG_GOLDEN_LOGS;
  EXPECT_EQ(in_metrics, all) << SLUNG_GOLDEN_METRICS;
}

TEST_P(GoldenRuns, KeepItsLogColumnsAndMetrics) {
  const std::string name = GetParam();
  const auto logs = read_log_columns();
  const json golden = read_metrics();
  ASSERT_TRUE(logs.count(name)) << name << " has no recorded log columns";
  ASSERT_TRUE(golden.at("scenarios").contains(name)) << name << " has no recorded metrics";
  const json& rec = golden.at("scenarios").at(name);
  const double rel = golden.at("tolerance").at("relative").get<double>();
  const double abs = golden.at("tolerance").at("absolute").get<double>();
  const double t_tol = golden.at("tolerance").at("event_time_s").get<double>();

  const scenario::Scenario sc = scenario::load_scenario(io::resolve_scenario(name), {});
  io::RunSession run(sc);
  io::RunOptions opt;
  opt.write_files = false;
  const io::RunResult res = run.finish(opt);
  const io::Series& series = run.series();

  // The log, column by column.
  std::map<std::string, Golden> now;
  for (std::size_t i = 0; i < series.names.size(); ++i)
    now[series.names[i]] = {static_cast<long>(series.cols[i].size()), fnv(series.cols[i])};
  int moved = 0;
  for (const auto& [col, g] : logs.at(name)) {
    const auto it = now.find(col);
    if (it == now.end()) {
      ADD_FAILURE() << name << ": log column " << col << " is gone";
    } else if (it->second.rows != g.rows || it->second.hash != g.hash) {
      if (++moved <= 5)
        ADD_FAILURE() << name << ": log column " << col << " moved (" << it->second.rows
                      << " rows, recorded " << g.rows << ")";
    }
  }
  EXPECT_EQ(moved, 0) << name << ": " << moved << " log columns moved";

  // The headline results.
  const json sum = json::parse(res.summary);
  EXPECT_EQ(sum.at("status"), rec.at("status")) << name << ": status";
  EXPECT_EQ(sum.at("physics_steps"), rec.at("physics_steps")) << name << ": physics_steps";
  int metric_moves = 0;
  for (const auto& [k, v] : rec.at("metrics").items()) {
    if (!sum.at("metrics").contains(k)) {
      ADD_FAILURE() << name << ": metric " << k << " is gone";
      continue;
    }
    const double was = number(v), is = number(sum.at("metrics").at(k));
    if (!close(was, is, rel, abs)) {
      ++metric_moves;
      ADD_FAILURE() << name << ": metric " << k << " moved: recorded " << v << ", now "
                    << sum.at("metrics").at(k);
    }
  }
  const json& ev = sum.at("events");
  const json& ev0 = rec.at("events");
  EXPECT_EQ(ev.size(), ev0.size()) << name << ": number of events";
  for (std::size_t i = 0; i < std::min(ev.size(), ev0.size()); ++i) {
    EXPECT_EQ(ev[i].at("kind"), ev0[i].at("kind")) << name << ": event " << i;
    EXPECT_EQ(ev[i].value("what", ""), ev0[i].value("what", "")) << name << ": event " << i;
    EXPECT_NEAR(ev[i].at("t").get<double>(), ev0[i].at("t").get<double>(), t_tol)
        << name << ": event " << i << " (" << ev0[i].at("kind") << ")";
  }
  // The run-time sanity bounds (scenario/sanity.hpp) leave every bundled scenario a wide
  // margin, measured here from the log: at least 2x on each.
  const Margins mg = margins(sc, series);
  const scenario::SanityParams& sp = sc.sanity;
  EXPECT_LE(mg.fall_m, sp.max_fall_m / 2) << name << ": fall below the lowest start height";
  // (The command bound is held for hold_s: the raw-RTK case peaks at 15x, for 0.06 s over 10x.)
  EXPECT_LE(mg.command_over_half_s, sp.hold_s / 2)
      << name << ": time with |cmd.F| over half the bound x thrust_max";
  EXPECT_LE(mg.tracking_m, sp.max_tracking_error_m / 2) << name << ": |uav1.p - ref.p|";
  EXPECT_GE(mg.separation_m, 2 * sp.min_separation_m) << name << ": multirotor separation";
  std::printf(
      "[measured] sanity margins %s: fall %.2f m (bound %g), command %.2f x thrust_max, over half "
      "the bound for "
      "%.2f s (bound %g x for %g s), tracking %.2f m (bound %g), separation %s m (bound %g)\n",
      name.c_str(), mg.fall_m, sp.max_fall_m, mg.command_ratio, mg.command_over_half_s,
      sp.max_command_ratio, sp.hold_s, mg.tracking_m, sp.max_tracking_error_m,
      mg.separation_m < 1e300 ? std::to_string(mg.separation_m).substr(0, 5).c_str() : "-",
      sp.min_separation_m);
  std::printf(
      "[measured] golden %s: %zu log columns, %zu metrics, %zu events; %d columns and %d "
      "metrics moved\n",
      name.c_str(), logs.at(name).size(), rec.at("metrics").size(), ev0.size(), moved,
      metric_moves);
}

INSTANTIATE_TEST_SUITE_P(BundledScenario, GoldenRuns, ::testing::ValuesIn(bundled()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });
