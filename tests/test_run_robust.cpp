// The run driver against bad luck: the on-disk column store, the run-folder lock and its
// clean-up, the streamed log.csv (the same numbers as a run held in memory), an interrupted run,
// and each run-time sanity bound (scenario/sanity.hpp) tripping where the physics says it must.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "slung/io/column_store.hpp"
#include "slung/io/interrupt.hpp"
#include "slung/io/run.hpp"
#include "slung/io/run_folder.hpp"
#include "slung/io/session.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(SLUNG_TEST_TMP) / "run_robust" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

scenario::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return scenario::load_scenario(io::resolve_scenario(name), sets);
}

}  // namespace

TEST(ColumnStore, GivesBackEveryColumnAcrossBlocks) {
  const fs::path d = scratch("store");
  // 300 columns: blocks of max(64, 2^17 / 300) = 436 rows; 1000 rows = two blocks and a tail.
  const std::size_t cols = 300, rows = 1000;
  io::ColumnStore st(d, cols);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  std::vector<std::vector<double>> want(cols);
  std::vector<double> row(cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) want[c].push_back(row[c] = u(rng));
    st.add_row(row.data());
  }
  // Before flush(), the unwritten rows come from memory; after, from the file.
  EXPECT_EQ(st.column(17), want[17]);
  st.flush();
  for (std::size_t c : {0u, 1u, 150u, 299u}) EXPECT_EQ(st.column(c), want[c]) << "column " << c;
  EXPECT_EQ(st.rows(), rows);
  EXPECT_THROW(st.add_row(row.data()), std::logic_error);
  // The file has no name: nothing in the folder.
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(RunFolderLock, IsExclusiveAndCleansUpOnlyItsOwnFiles) {
  const fs::path d = scratch("lock");
  {
    io::RunFolderLock a(d);
    // A second holder (flock: per open file, so also within one process) is refused, by pid.
    try {
      io::RunFolderLock b(d);
      ADD_FAILURE() << "a second lock on one folder was granted";
    } catch (const io::OutputPathError& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another slung (pid " +
                                           std::to_string(::getpid()) + ")"),
                std::string::npos)
          << e.what();
    }
    for (const char* f : {"log.csv", "summary.json", "log.csv.tmp", "summary.json.tmp.123.4",
                          "notes.txt", "my.tmp", "log.csv.old"})
      std::ofstream(d / f) << "x";
    EXPECT_EQ(a.clear(io::run_outputs()), 4);
    EXPECT_TRUE(fs::exists(d / "notes.txt"));
    EXPECT_TRUE(fs::exists(d / "my.tmp"));
    EXPECT_TRUE(fs::exists(d / "log.csv.old"));
    EXPECT_FALSE(fs::exists(d / "log.csv"));
  }
  // Released: the next one gets it, and no lock file is left.
  EXPECT_FALSE(fs::exists(d / ".slung.lock"));
  EXPECT_NO_THROW(io::RunFolderLock c(d));
  // A file where the folder should be.
  std::ofstream(d / "file") << "x";
  EXPECT_THROW(io::RunFolderLock e(d / "file"), io::OutputPathError);
}

// The streamed log.csv and the column store give the numbers of a run held in memory.
TEST(StreamedRun, MatchesTheRunHeldInMemory) {
  for (const std::string name : {"ch3_step", "ch7_design2", "ch8_recovery"}) {
    const scenario::Scenario sc = load(name);
    io::RunSession mem(sc);
    io::RunOptions no_files;
    no_files.write_files = false;
    const io::RunResult a = mem.finish(no_files);
    const fs::path d = scratch("stream_" + name);
    io::RunOptions ro{(d / "run").string(), false};
    const io::RunResult b = io::run_scenario(sc, ro);
    ASSERT_TRUE(a.ok && b.ok) << name << ": " << a.error << b.error;
    EXPECT_EQ(a.metrics, b.metrics) << name;
    // log.csv: the header and one line per row held in memory.
    std::ifstream in(d / "run" / "log.csv");
    std::string line;
    std::size_t lines = 0;
    while (std::getline(in, line)) ++lines;
    EXPECT_EQ(lines, mem.series().rows() + 1) << name;
    for (const auto& e : fs::directory_iterator(d / "run"))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(InterruptedRun, EndsWithWholeRowsAndSaysWhen) {
  const scenario::Scenario sc = load("ch3_step");
  const fs::path d = scratch("interrupted");
  io::SessionOptions so;
  so.log_file = (d / "log.csv").string();
  io::RunSession run(sc, so);
  run.step(12345);
  io::request_interrupt(SIGTERM);
  run.step(1000);
  io::request_interrupt(0);
  ASSERT_TRUE(run.finished());
  const double t_stop = run.t();
  // One physics step after the signal, not the end of the scenario.
  EXPECT_NEAR(t_stop, 12346 * 0.001, 1e-9);
  io::RunOptions ro{d.string(), false};
  ro.folder_locked = true;
  const io::RunResult r = run.finish(ro);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.interrupted, SIGTERM);
  const json j = json::parse(slurp(d / "summary.json"));
  EXPECT_EQ(j.at("status"), "interrupted");
  EXPECT_EQ(j.at("signal"), "SIGTERM");
  EXPECT_DOUBLE_EQ(j.at("interrupted_at_s").get<double>(), t_stop);
  // Every line of log.csv has the header's fields; the last row is at or before the stop.
  std::ifstream in(d / "log.csv");
  std::string head, line, last;
  std::getline(in, head);
  const auto fields = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  while (std::getline(in, line)) {
    ASSERT_EQ(fields(line), fields(head));
    last = line;
  }
  const double t_last = std::stod(last.substr(0, last.find(',')));
  EXPECT_LE(t_last, t_stop);
  EXPECT_GT(t_last, t_stop - 0.01 - 1e-9);  // 100 Hz log
}

// Each bound trips, and where the physics says it must.
TEST(SanityBounds, AFreeFallEndsWhenItPassesMaxFall) {
  // No thrust: the load falls first; nothing falls 100 m faster than in a vacuum.
  const std::vector<std::string> no_thrust = {
      "controller.type=none", "controller.open_loop_force=[0,0,0]", "uav.autopilot.mode=ideal"};
  io::RunSession run(load("ch3_step", no_thrust));
  io::RunOptions ro;
  ro.write_files = false;
  const io::RunResult r = run.finish(ro);
  EXPECT_FALSE(r.ok);
  const json j = json::parse(r.summary);
  EXPECT_EQ(j.at("status"), "failed");
  EXPECT_EQ(j.at("sanity").at("bound"), "fall");
  const double t_fail = j.at("sanity").at("time_s").get<double>();
  EXPECT_GE(t_fail, std::sqrt(2 * 100.0 / 9.81));
  EXPECT_NE(r.error.find("fell"), std::string::npos) << r.error;
  // The same fall with the checks off runs on past it; from its log, the first row where the
  // uav or the load is more than 100 m below the lower of the two at the start.
  std::vector<std::string> off_sets = no_thrust;
  off_sets.push_back("sanity.enabled=false");
  off_sets.push_back("sim.duration=10");
  io::RunSession off(load("ch3_step", off_sets));
  const io::RunResult r2 = off.finish(ro);
  EXPECT_EQ(r2.error.find("physically absurd"), std::string::npos) << r2.error;
  const io::Series& s = off.series();
  const auto &t = s["t"], &zu = s["uav1.p.z"], &zl = s["load.p.z"];
  const double z0 = std::max(zu[0], zl[0]);
  double t_expect = -1;
  for (std::size_t i = 0; i < t.size() && t_expect < 0; ++i)
    if (std::max(zu[i], zl[i]) - z0 > 100.0) t_expect = t[i];
  ASSERT_GT(t_expect, 0);
  EXPECT_DOUBLE_EQ(t_fail, t_expect);
}

TEST(SanityBounds, GroundCollisionCommandAndTrackingTrip) {
  io::RunOptions ro;
  ro.write_files = false;
  const auto bound_of = [&](const std::string& name, const std::vector<std::string>& sets,
                            double* t = nullptr) {
    io::RunSession run(load(name, sets));
    const io::RunResult r = run.finish(ro);
    const json j = json::parse(r.summary);
    if (t) *t = j.contains("sanity") ? j.at("sanity").at("time_s").get<double>() : -1;
    return j.contains("sanity") ? j.at("sanity").at("bound").get<std::string>() : r.error;
  };
  double t = 0;
  // The load hangs at z = -5.8 m: a ground at -6 m is above it at the start.
  EXPECT_EQ(bound_of("ch3_step", {"sanity.ground_z_m=-6"}, &t), "ground");
  EXPECT_EQ(t, 0.0);
  // Two of Design 2's multirotors started 0.1 m apart.
  EXPECT_EQ(
      bound_of("ch7_design2", {"uavs[0].initial.p=[0,0.1,-5]", "uavs[1].initial.p=[0,0,-5]"}, &t),
      "collision");
  EXPECT_EQ(t, 0.0);
  // Raw RTK on a 3.5 m wire diverges after 40 s: the command stays over 10 x thrust_max.
  EXPECT_EQ(bound_of("ch3_step_rtk", {"load.length=3.5", "sim.duration=60"}), "command");
  // ch3_step tracks its step to within 0.135 m at worst (tracking_error_max_m): a 0.2 m bound
  // does not trip; a 0.05 m one trips at the first row that ends 1 s (hold_s) of rows over it,
  // found here from the log of the plain run.
  EXPECT_EQ(bound_of("ch3_step", {"sanity.max_tracking_error_m=0.2"}), "");
  EXPECT_EQ(bound_of("ch3_step", {"sanity.max_tracking_error_m=0.05"}, &t), "tracking");
  io::RunSession plain(load("ch3_step"));
  (void)plain.finish(ro);
  const io::Series& s = plain.series();
  double since = -1, t_expect = -1;
  for (std::size_t i = 0; i < s.rows() && t_expect < 0; ++i) {
    const double e =
        std::hypot(s["uav1.p.x"][i] - s["ref.p.x"][i], s["uav1.p.y"][i] - s["ref.p.y"][i],
                   s["uav1.p.z"][i] - s["ref.p.z"][i]);
    since = e > 0.05 ? (since < 0 ? s["t"][i] : since) : -1;
    if (since >= 0 && s["t"][i] - since >= 1.0) t_expect = s["t"][i];
  }
  ASSERT_GT(t_expect, 0);
  EXPECT_DOUBLE_EQ(t, t_expect);
}
