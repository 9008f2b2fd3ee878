// Sharded sweeps (slung sweep --shard I/K, slung merge): the shards partition the seeds, the
// per-run JSON reads back exactly, three shards of a ch8_recovery sweep merge into the unsharded
// sweep, and merge refuses shards that do not belong together, naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "slung/io/run.hpp"
#include "slung/io/sweep.hpp"

using namespace slung;
namespace fs = std::filesystem;

namespace {

std::string scen(const std::string& name) {
  return io::bundled_scenario_dir() + "/" + name + ".yaml";
}

std::string tmp_dir(const std::string& name) {
  const fs::path p = fs::path(SLUNG_TEST_TMP) / "sweep_shard" / name;
  fs::remove_all(p);
  return p.string();
}

// Same double, bit for bit (NaN equal to NaN).
bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_run(const io::SweepRun& a, const io::SweepRun& b, bool with_wall_time) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.ok, b.ok) << a.seed;
  EXPECT_EQ(a.error, b.error) << a.seed;
  EXPECT_EQ(a.caught, b.caught) << a.seed;
  EXPECT_EQ(a.success, b.success) << a.seed;
  EXPECT_TRUE(same(a.crossing_centre_distance_m, b.crossing_centre_distance_m))
      << a.seed << ": " << a.crossing_centre_distance_m << " vs " << b.crossing_centre_distance_m;
  EXPECT_TRUE(same(a.uav1_peak_tension_n, b.uav1_peak_tension_n)) << a.seed;
  EXPECT_TRUE(same(a.uav2_peak_tension_n, b.uav2_peak_tension_n)) << a.seed;
  EXPECT_TRUE(same(a.catch_edge_distance_m, b.catch_edge_distance_m)) << a.seed;
  EXPECT_EQ(a.abort_reason, b.abort_reason) << a.seed;
  EXPECT_EQ(a.defect, b.defect) << a.seed;
  EXPECT_EQ(a.failure, b.failure) << a.seed;
  EXPECT_TRUE(same(a.ref_along_step_max_m, b.ref_along_step_max_m)) << a.seed;
  EXPECT_TRUE(same(a.mission_along_speed_max_mps, b.mission_along_speed_max_mps)) << a.seed;
  EXPECT_TRUE(same(a.start_lead_s, b.start_lead_s)) << a.seed;
  EXPECT_TRUE(same(a.catch_net_along_m, b.catch_net_along_m)) << a.seed;
  EXPECT_TRUE(same(a.catch_relative_speed_mps, b.catch_relative_speed_mps)) << a.seed;
  if (with_wall_time) {
    EXPECT_TRUE(same(a.wall_time_s, b.wall_time_s)) << a.seed;
  }
}

// The MergeError message of merge_sweeps(dirs) ("" when it merged).
std::string merge_error(const std::vector<std::string>& dirs) {
  try {
    io::merge_sweeps(dirs);
  } catch (const io::MergeError& e) {
    return e.what();
  }
  return "";
}

// A shard of a made-up sweep (no simulation): seeds of shard i/k of n from first_seed 1.
io::SweepResult fake_shard(int i, int k, int n, const std::string& scenario = "fake") {
  io::SweepResult r;
  r.scenario = scenario;
  r.overrides = {"wind.gust.enabled=true"};
  r.shard_index = i;
  r.shard_count = k;
  r.seeds_total = n;
  r.first_seed = 1;
  const auto [b, e] = io::shard_range(n, i, k);
  for (int s = b; s < e; ++s) {
    io::SweepRun x;
    x.seed = 1 + static_cast<std::uint64_t>(s);
    x.ok = true;
    x.caught = s % 2 == 0;
    x.success = x.caught;
    x.crossing_centre_distance_m = 0.1 * s;
    x.catch_edge_distance_m = x.caught ? 1.5 : 0.0;
    x.wall_time_s = 0.25;
    r.runs.push_back(x);
  }
  r.wall_time_s = 1.0;
  r.jobs = i;
  io::tally(r);
  return r;
}

}  // namespace

TEST(SweepShard, SlicesPartitionTheSeedsContiguously) {
  for (int n = 0; n <= 20; ++n)
    for (int k = 1; k <= 7; ++k) {
      std::multiset<int> all;
      int expected_begin = 0;
      for (int i = 1; i <= k; ++i) {
        const auto [b, e] = io::shard_range(n, i, k);
        EXPECT_EQ(b, expected_begin) << "n " << n << " shard " << i << "/" << k;
        EXPECT_LE(b, e);
        // Balanced: every shard holds floor(n/k) or ceil(n/k) seeds.
        EXPECT_GE(e - b, n / k);
        EXPECT_LE(e - b, (n + k - 1) / k);
        EXPECT_EQ(b, (i - 1) * n / k);
        EXPECT_EQ(e, i * n / k);
        for (int s = b; s < e; ++s) all.insert(s);
        expected_begin = e;
      }
      EXPECT_EQ(expected_begin, n) << "n " << n << " k " << k;
      ASSERT_EQ(all.size(), static_cast<std::size_t>(n));  // disjoint: no index twice
      int want = 0;
      for (int s : all) EXPECT_EQ(s, want++);  // union: every index
    }
  EXPECT_THROW(io::shard_range(10, 0, 3), std::invalid_argument);
  EXPECT_THROW(io::shard_range(10, 4, 3), std::invalid_argument);
  EXPECT_THROW(io::shard_range(10, 1, 0), std::invalid_argument);
}

TEST(SweepShard, ParsesIOverK) {
  EXPECT_EQ(io::parse_shard("1/3"), std::make_pair(1, 3));
  EXPECT_EQ(io::parse_shard("3/3"), std::make_pair(3, 3));
  EXPECT_EQ(io::parse_shard("1/1"), std::make_pair(1, 1));
  EXPECT_EQ(io::parse_shard("12/200"), std::make_pair(12, 200));
  for (const char* bad : {"4/3", "0/3", "0/0", "1/0", "-1/3", "1/-3", "3", "/3", "1/", "a/b",
                          "1/3/5", " 1/3", "1 /3", "1/3x", "+1/3", "", "99999999999/1"})
    EXPECT_THROW(io::parse_shard(bad), std::invalid_argument) << "'" << bad << "'";
  try {
    io::parse_shard("4/3");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--shard 4/3: the shard I must be from 1 to 3 (got 4)");
  }
}

TEST(SweepShard, PerRunJsonRoundTripIsExact) {
  std::vector<io::SweepRun> runs(5);
  runs[0].seed = 1;  // caught
  runs[0].ok = runs[0].caught = runs[0].success = true;
  runs[0].crossing_centre_distance_m = 0.1 + 0.2;
  runs[0].catch_edge_distance_m = 1.0 / 3.0;
  runs[0].uav1_peak_tension_n = 123.456789012345678;
  runs[0].uav2_peak_tension_n = 1e-300;
  runs[0].wall_time_s = 0.123456789;
  runs[0].start_lead_s = 8.88125;
  runs[0].catch_net_along_m = 37.2333;
  runs[0].catch_relative_speed_mps = 1.0 / 7.0;
  runs[1].seed = 2;  // missed: no crossing, no catch (the sentinels -1 and 0)
  runs[1].ok = true;
  runs[1].abort_reason = "fence";
  runs[1].wall_time_s = 5e-324;
  runs[2].seed = std::numeric_limits<std::uint64_t>::max();  // failed with a message
  runs[2].error = "non-finite state at t = 3.2 s: \"quoted\"\nsecond line";
  runs[2].uav1_peak_tension_n = std::numeric_limits<double>::quiet_NaN();  // written as null
  runs[2].uav2_peak_tension_n = -0.0;
  runs[3].seed = 4;  // caught but aborted (not a success), crossing at the centre
  runs[3].ok = runs[3].caught = true;
  runs[3].crossing_centre_distance_m = 0.0;
  runs[3].catch_edge_distance_m = 0.0;
  runs[3].abort_reason = "weight";
  runs[3].failure = "failsafe";
  runs[3].defect = "reference_jump";  // and its reference stepped (issue 14.1)
  runs[3].ref_along_step_max_m = 4.8125;
  runs[3].mission_along_speed_max_mps = 16.0625;
  runs[4].seed = 0;  // the defaults
  for (const io::SweepRun& x : runs) {
    const nlohmann::json j = io::sweep_run_json(x);
    // Through the text too, as merge reads it.
    const io::SweepRun y = io::sweep_run_from_json(nlohmann::json::parse(j.dump(2)));
    expect_same_run(x, y, true);
    EXPECT_EQ(io::sweep_run_json(y).dump(), j.dump());
  }
  // The keys of a per_run entry, as before.
  const nlohmann::json j = io::sweep_run_json(runs[1]);
  EXPECT_TRUE(j.at("miss_distance_m").is_null());
  EXPECT_TRUE(j.at("catch_edge_distance_m").is_null());
  EXPECT_EQ(j.at("caught"), 0);
  EXPECT_FALSE(j.contains("error"));
  EXPECT_EQ(io::sweep_run_json(runs[2]).at("error"), runs[2].error);
  EXPECT_EQ(j.at("defect"), "none");
  // A journal written before the defect fields existed reads with no defect.
  nlohmann::json old = io::sweep_run_json(runs[0]);
  for (const char* k : {"defect", "ref_along_step_max_m", "mission_along_speed_max_mps"})
    old.erase(k);
  const io::SweepRun o = io::sweep_run_from_json(old);
  EXPECT_EQ(o.defect, "none");
  EXPECT_TRUE(o.success);
  EXPECT_EQ(o.ref_along_step_max_m, 0.0);
  // One written before the failure field (issue 14.6) derives it from what it has.
  for (const auto& [x, want] : {std::pair{&runs[0], "none"}, std::pair{&runs[1], "failsafe"},
                                std::pair{&runs[2], "error"}, std::pair{&runs[3], "failsafe"}}) {
    nlohmann::json e = io::sweep_run_json(*x);
    e.erase("failure");
    EXPECT_EQ(io::sweep_run_from_json(e).failure, want) << x->seed;
  }
  // A whole sweep.json reads back to the same text.
  io::SweepResult r = fake_shard(2, 3, 10);
  r.runs.push_back(runs[2]);
  io::tally(r);
  EXPECT_EQ(io::sweep_json(io::sweep_from_json(nlohmann::json::parse(io::sweep_json(r)))),
            io::sweep_json(r));
}

TEST(SweepShard, TallyCountsSuccessesAndWilson) {
  io::SweepResult r;
  r.runs.resize(10);
  for (int i = 0; i < 8; ++i) r.runs[static_cast<std::size_t>(i)].success = true;
  r.successes = 99;
  io::tally(r);
  EXPECT_EQ(r.successes, 8);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.8);
  EXPECT_NEAR(r.wilson_low, 0.4902, 1e-3);
  EXPECT_NEAR(r.wilson_high, 0.9433, 1e-3);
  r.runs.clear();
  io::tally(r);
  EXPECT_EQ(r.successes, 0);
  EXPECT_EQ(r.success_rate, 0.0);
}

TEST(SweepShard, ThreeShardsOfCh8MergeIntoTheUnshardedSweep) {
  const std::string file = scen("ch8_recovery");
  io::SweepOptions o;
  o.seeds = 6;
  o.first_seed = 3;
  o.jobs = 2;
  const std::string whole_dir = tmp_dir("whole");
  o.out_dir = whole_dir;
  const io::SweepResult whole = io::run_sweep(file, {}, o);
  ASSERT_EQ(whole.runs.size(), 6u);
  EXPECT_EQ(whole.shard_index, 1);
  EXPECT_EQ(whole.shard_count, 1);
  std::vector<std::string> dirs;
  double wall = 0.0;
  int max_jobs = 0;
  for (int i = 1; i <= 3; ++i) {
    o.shard_index = i;
    o.shard_count = 3;
    o.jobs = i;  // the result does not depend on the workers
    o.out_dir = tmp_dir("shard_" + std::to_string(i));
    const io::SweepResult s = io::run_sweep(file, {}, o);
    ASSERT_EQ(s.runs.size(), 2u);
    EXPECT_EQ(s.runs.front().seed, 3 + 2 * static_cast<std::uint64_t>(i - 1));
    wall += s.wall_time_s;
    max_jobs = std::max(max_jobs, s.jobs);
    dirs.push_back(o.out_dir);
  }
  // Given in any order.
  const io::SweepResult merged = io::merge_sweeps({dirs[2], dirs[0], dirs[1]});
  ASSERT_EQ(merged.runs.size(), whole.runs.size());
  for (std::size_t k = 0; k < whole.runs.size(); ++k) {
    EXPECT_TRUE(whole.runs[k].ok) << whole.runs[k].error;
    expect_same_run(merged.runs[k], whole.runs[k], false);
  }
  EXPECT_EQ(merged.scenario, whole.scenario);
  EXPECT_EQ(merged.successes, whole.successes);
  EXPECT_EQ(merged.success_rate, whole.success_rate);
  EXPECT_EQ(merged.wilson_low, whole.wilson_low);
  EXPECT_EQ(merged.wilson_high, whole.wilson_high);
  EXPECT_EQ(merged.shard_index, 1);
  EXPECT_EQ(merged.shard_count, 1);
  EXPECT_EQ(merged.seeds_total, 6);
  EXPECT_EQ(merged.first_seed, 3u);
  EXPECT_EQ(merged.jobs, max_jobs);
  EXPECT_NEAR(merged.wall_time_s, wall, 1e-9);
  // The files: merged sweep.json == the unsharded one once the timings are taken out.
  const auto read = [](const std::string& dir) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(fs::path(dir) / "sweep.json"));
    for (const char* k : {"wall_time_s", "jobs"}) j.erase(k);
    for (nlohmann::json& e : j["per_run"]) e.erase("wall_time_s");
    return j;
  };
  const std::string out = tmp_dir("merged");
  io::write_sweep_json(merged, out);
  EXPECT_EQ(read(out), read(whole_dir));
  EXPECT_FALSE(fs::exists(fs::path(out) / "sweep.json.tmp"));
}

TEST(SweepShard, MergeRefusesShardsThatDoNotBelongTogether) {
  const auto put = [](const std::string& name, const io::SweepResult& r) {
    const std::string d = tmp_dir(name);
    io::write_sweep_json(r, d);
    return d;
  };
  const std::string a = put("a", fake_shard(1, 3, 10)), b = put("b", fake_shard(2, 3, 10)),
                    c = put("c", fake_shard(3, 3, 10)), b2 = put("b2", fake_shard(2, 3, 10));
  EXPECT_EQ(merge_error({a, b, c}), "");
  EXPECT_EQ(io::merge_sweeps({c, b, a}).runs.size(), 10u);
  EXPECT_EQ(merge_error({a, b, b2, c}), "shard 2/3 given twice (" + b + ", " + b2 + ")");
  EXPECT_EQ(merge_error({a, b}), "missing shards 3/3 (have 1/3, 2/3)");
  EXPECT_EQ(merge_error({b}), "missing shards 1/3, 3/3 (have 2/3)");
  // Overlapping seeds: a shard 3/3 that also holds seed 6 (shard 2/3's last, 4-6).
  io::SweepResult over = fake_shard(3, 3, 10);
  over.runs.insert(over.runs.begin(), fake_shard(2, 3, 10).runs.back());
  const std::string o = put("overlap", over);
  EXPECT_EQ(merge_error({a, b, o}), "seed 6 appears twice (" + b + ", " + o + ")");
  // A shard short of its slice.
  io::SweepResult shortc = fake_shard(3, 3, 10);
  shortc.runs.pop_back();
  const std::string sc = put("short", shortc);
  EXPECT_EQ(merge_error({a, b, sc}), sc + ": shard 3/3 should hold seeds 7-10, holds 3 runs");
  // Different cases.
  const std::string other = put("other", fake_shard(3, 3, 10, "ch8_other"));
  EXPECT_EQ(merge_error({a, b, other}),
            "scenario differs: \"fake\" in " + a + ", \"ch8_other\" in " + other);
  io::SweepResult ov = fake_shard(3, 3, 10);
  ov.overrides = {"wind.gust.enabled=false"};
  const std::string od = put("overrides", ov);
  EXPECT_EQ(merge_error({a, b, od}), "overrides differ: [\"wind.gust.enabled=true\"] in " + a +
                                         ", [\"wind.gust.enabled=false\"] in " + od);
  const std::string k4 = put("k4", fake_shard(3, 4, 10));
  EXPECT_EQ(merge_error({a, b, k4}), "shard count differs: 3 in " + a + ", 4 in " + k4);
  const std::string n12 = put("n12", fake_shard(3, 3, 12));
  EXPECT_EQ(merge_error({a, b, n12}), "seeds_total differs: 10 in " + a + ", 12 in " + n12);
  // No sweep.json, malformed JSON, not a sweep.json.
  const std::string none = tmp_dir("none");
  fs::create_directories(none);
  EXPECT_EQ(merge_error({a, b, none}), "no sweep.json in " + none + " (cannot read " +
                                           (fs::path(none) / "sweep.json").string() + ")");
  const std::string bad = tmp_dir("bad");
  fs::create_directories(bad);
  std::ofstream(fs::path(bad) / "sweep.json") << "{\"scenario\": \"fake\", ";
  const std::string msg = merge_error({a, b, bad});
  EXPECT_EQ(msg.rfind(bad + "/sweep.json: malformed JSON (", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  std::ofstream(fs::path(bad) / "sweep.json") << "{\"scenario\": \"fake\"}";
  EXPECT_EQ(merge_error({a, b, bad}).rfind(bad + "/sweep.json: not a sweep.json (", 0), 0u);
}

TEST(SweepShard, DefectFromTheReferenceMetrics) {
  // Issue 14.1: a jump of the reference or a breach of v_max is a defect (not a success).
  EXPECT_EQ(io::sweep_defect({}), "none");  // no coordinator reference logged
  EXPECT_EQ(io::sweep_defect({{"ref_along_jump_m", 0.0},
                              {"mission_along_speed_max_mps", 8.0},
                              {"along_v_max_mps", 8.0}}),
            "none");
  EXPECT_EQ(io::sweep_defect({{"ref_along_jump_m", 4.0}, {"along_v_max_mps", 8.0}}),
            "reference_jump");
  EXPECT_EQ(io::sweep_defect({{"ref_along_jump_m", 1e-5}}), "reference_jump");
  EXPECT_EQ(io::sweep_defect({{"mission_along_speed_max_mps", 8.01}, {"along_v_max_mps", 8.0}}),
            "speed_breach");
}

// Issue 14.6: why a run failed, first cause first, and the sweep's breakdown adds up.
TEST(SweepShard, FailureCausesFirstCauseFirst) {
  io::SweepRun run;
  run.ok = true;
  run.caught = true;
  EXPECT_EQ(io::sweep_failure(run, {}), "none");
  run.caught = false;
  EXPECT_EQ(io::sweep_failure(run, {}), "miss_distance");  // no crossing at all
  EXPECT_EQ(io::sweep_failure(run, {{"miss_beside_m", -0.3}, {"miss_over_under_m", 0.2}}),
            "miss_distance");  // over or under the net
  EXPECT_EQ(io::sweep_failure(run, {{"miss_beside_m", 0.4}}), "beside");
  EXPECT_EQ(io::sweep_failure(run, {{"miss_beside_m", -0.2}, {"weak_point_miss_count", 1}}),
            "wing_only");
  run.defect = "speed_breach";
  EXPECT_EQ(io::sweep_failure(run, {{"weak_point_miss_count", 1}}), "speed_breach");
  run.caught = true;
  EXPECT_EQ(io::sweep_failure(run, {}), "speed_breach");  // caught, but the reference breached
  run.abort_reason = "link";
  EXPECT_EQ(io::sweep_failure(run, {}), "failsafe");
  run.ok = false;
  EXPECT_EQ(io::sweep_failure(run, {}), "error");
  io::SweepResult r;
  r.runs.resize(7);
  const char* causes[] = {"none", "none", "wing_only", "failsafe", "none", "beside", "wing_only"};
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    r.runs[i].failure = causes[i];
    r.runs[i].success = r.runs[i].failure == "none";
  }
  io::tally(r);
  EXPECT_EQ(r.failures, (std::map<std::string, int>{
                            {"none", 3}, {"wing_only", 2}, {"failsafe", 1}, {"beside", 1}}));
  EXPECT_EQ(r.failures.at("none"), r.successes);
  EXPECT_EQ(nlohmann::json::parse(io::sweep_json(r)).at("failures").at("wing_only"), 2);
}

TEST(SweepShard, ADefectIsNotASuccess) {
  // Issue 14.1: the sweep's rate counts a caught run with a reference jump or a speed breach as
  // a failure, like one that aborted or did not run to the end.
  io::SweepRun run;
  run.ok = true;
  run.caught = true;
  EXPECT_TRUE(io::sweep_run_success(run));
  for (const char* d : {"reference_jump", "speed_breach"}) {
    run.defect = d;
    EXPECT_FALSE(io::sweep_run_success(run)) << d;
  }
  run.defect = "none";
  run.abort_reason = "link";
  EXPECT_FALSE(io::sweep_run_success(run));
  run.abort_reason = "none";
  run.caught = false;
  EXPECT_FALSE(io::sweep_run_success(run));
  run.caught = true;
  run.ok = false;
  EXPECT_FALSE(io::sweep_run_success(run));
}
