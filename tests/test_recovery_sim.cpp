// The Chapter 8 net-recovery world end to end: the bundled ch8_* scenarios through the simulator
// and the run driver (catch, fence, weight failsafe, gust miss then catch, each fault's abort
// reason, latency and separation), determinism, the sweep API and scenario errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "slung/control/net_recovery_controller.hpp"
#include "slung/io/run.hpp"
#include "slung/io/sweep.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;

namespace {

std::string scen(const std::string& name) {
  return io::bundled_scenario_dir() + "/" + name + ".yaml";
}

struct Ran {
  scenario::Scenario sc;
  io::RunResult res;
  double metric(const std::string& k) const {
    const auto it = res.metrics.find(k);
    return it == res.metrics.end() ? -1e9 : it->second;
  }
};

Ran run(const std::string& name, long long seed = -1) {
  Ran r{scenario::load_scenario(scen(name), {}, seed), {}};
  io::RunOptions opt;
  opt.write_files = false;
  r.res = io::run_scenario(r.sc, opt);
  EXPECT_TRUE(r.res.ok) << r.res.error;
  return r;
}

// Steps the world to the end; returns it for its events and outcome.
std::unique_ptr<RecoverySim> simulate(const std::string& name, long long seed = -1) {
  const auto sc = scenario::load_scenario(scen(name), {}, seed);
  auto sim = std::make_unique<RecoverySim>(sc.recovery, sc.seed);
  while (!sim->done()) EXPECT_FALSE(sim->step().has_value());
  return sim;
}

}  // namespace

TEST(RecoverySim, NominalCatchesInsideTheFenceWithoutTheWeightFailsafe) {
  const Ran r = run("ch8_recovery");
  EXPECT_EQ(r.metric("caught_count"), 1);
  EXPECT_EQ(r.metric("miss_count"), 0);
  EXPECT_EQ(r.metric("abort_count"), 0);
  EXPECT_EQ(r.metric("fence_violation_s"), 0.0);
  EXPECT_EQ(r.metric("weight_failsafe_count"), 0);
  EXPECT_GT(r.metric("catch_edge_distance_m"), 0.0);
  // The net's give and the tensions at impact are physically plausible.
  EXPECT_GT(r.metric("catch_give_m"), 0.4);
  EXPECT_LT(r.metric("catch_give_m"), 1.2);
  for (const char* k : {"uav1_peak_tension_kg", "uav2_peak_tension_kg"}) {
    EXPECT_GT(r.metric(k), 0.5) << k;
    EXPECT_LT(r.metric(k), 4.0) << k;
  }
  std::printf(
      "[measured] ch8_recovery: edge %.2f m, centre %.2f m, give %.2f m, peak %.2f / %.2f "
      "kgf, load-cell max %.2f kgf, net at %.1f m (r_c %.0f), rel. speed %.2f m/s\n",
      r.metric("catch_edge_distance_m"), r.metric("catch_centre_distance_m"),
      r.metric("catch_give_m"), r.metric("uav1_peak_tension_kg"), r.metric("uav2_peak_tension_kg"),
      r.metric("load_cell_max_kg"), r.metric("catch_net_along_m"), r.sc.recovery.runway.r_c,
      r.metric("catch_relative_speed_mps"));
}

// The weight failsafe stays armed through the catch (Section 8.4.6). The nominal catch hits
// 1.56 m off the middle: if the fixed-wing stayed there (no sliding in the sagging net) the near
// multirotor would hold over 1.5 kg for longer than 0.5 s and abort a good catch.
TEST(RecoverySim, WeightFailsafeArmedThroughTheCatch) {
  auto sc = scenario::load_scenario(scen("ch8_recovery"), {"catch.slide_tau=0"});
  io::RunOptions opt;
  opt.write_files = false;
  const auto res = io::run_scenario(sc, opt);
  ASSERT_TRUE(res.ok) << res.error;
  std::printf("[measured] ch8_recovery without sliding: weight failsafe %g, abort '%s'\n",
              res.metrics.at("weight_failsafe_count"), res.abort_reason.c_str());
  EXPECT_EQ(res.metrics.at("caught_count"), 1);
  EXPECT_EQ(res.metrics.at("weight_failsafe_count"), 1);
  EXPECT_EQ(res.abort_reason, "overweight");
}

TEST(RecoverySim, TheFixedWingHangsInTheNetAfterTheCatch) {
  // The catch spring acts on the net and the fixed-wing only, equal and opposite (the
  // multirotors feel it through the cables: check-run --newton in cli_test.sh).
  const auto sc = scenario::load_scenario(scen("ch8_recovery"), {});
  RecoverySim sim(sc.recovery, sc.seed);
  while (!sim.done() && !sim.state().caught) ASSERT_FALSE(sim.step().has_value());
  ASSERT_TRUE(sim.state().caught);
  while (!sim.done()) ASSERT_FALSE(sim.step().has_value());
  const MultibodyModel& m = sim.model().mb;
  const Vec3 d = mb_position(m, sim.state().x, sim.model().fw) -
                 mb_position(m, sim.state().x, sim.model().net);
  EXPECT_LT(d.norm(), 3.0);
  // At rest the spring carries the fixed-wing's weight.
  EXPECT_NEAR(sim.plant().catch_force(sim.state().x).z(), -sim.model().fw_mass * m.g, 3.0);
}

TEST(Ch8Runs, GustMissThenCatchOnTheNextPass) {
  const auto sim = simulate("ch8_gust_miss");
  const RecoverySimState& st = sim->state();
  double t_miss = -1, t_catch = -1;
  for (int i = 0; i < st.n_events; ++i) {
    const std::string kind = st.events[static_cast<std::size_t>(i)].kind;
    if (kind == "miss" && t_miss < 0) t_miss = st.events[static_cast<std::size_t>(i)].t;
    if (kind == "catch" && t_catch < 0) t_catch = st.events[static_cast<std::size_t>(i)].t;
    EXPECT_NE(kind, "abort");
  }
  ASSERT_GT(t_miss, 0.0);
  ASSERT_GT(t_catch, t_miss + 30.0);  // a lap later
  EXPECT_EQ(st.out.misses, 1);
  EXPECT_EQ(st.out.catches, 1);
  std::printf(
      "[measured] ch8_gust_miss: miss at %.1f s (%.2f m from the centre), catch at %.1f s "
      "(edge %.2f m)\n",
      t_miss, st.out.last_miss_centre, t_catch, st.out.catch_hit.edge_distance);
}

// Section 8.4.6's failsafes, each fault scenario aborting for its own reason. The thesis'
// thresholds are written here as numbers (not read from the configuration, so a changed default
// fails): the pilot's switch and the battery bound act at once, the weight check after 1.5 kg
// held for 0.5 s, the link after 0.5 s of silence on any one link, RTK after 1 s without a fix.
// The latency from the fault to the abort is at least the threshold and at most the threshold
// plus the sensing delay of the condition and one control period. A link's silence starts at its
// last message before the fault, up to one of its sender's periods earlier: the fixed-wing's RTK
// broadcast (ch8_fault_link cuts it too), the other multirotor's state (ch8_fault_link_pair,
// only the uav1-uav2 link: the fixed-wing is still heard, and before per-link timers this fault
// went undetected).
TEST(Ch8Runs, EachFaultAbortsWithItsReasonInTimeAndTheMultirotorsSeparate) {
  constexpr double kWeightLimitKg = 1.5, kWeightTime = 0.5, kLinkTimeout = 0.5, kRtkTimeout = 1.0;
  struct Case {
    const char* name;
    AbortReason reason;
    double threshold;  // s
    bool fw_link_cut;  // the fixed-wing's link is cut too
  };
  for (const Case c : {Case{"ch8_fault_pilot", AbortReason::kPilot, 0.0, false},
                       Case{"ch8_fault_battery", AbortReason::kBattery, 0.0, false},
                       Case{"ch8_fault_overweight", AbortReason::kOverweight, kWeightTime, false},
                       Case{"ch8_fault_link", AbortReason::kLink, kLinkTimeout, true},
                       Case{"ch8_fault_link_pair", AbortReason::kLink, kLinkTimeout, false},
                       Case{"ch8_fault_rtk", AbortReason::kRtk, kRtkTimeout, false}}) {
    const Ran r = run(c.name);
    const RecoverySimModel& m = r.sc.recovery;
    const FailsafeParams& fsp = dynamic_cast<const NetRecoverySpec&>(*m.controller).params.failsafe;
    // The scenarios fly the thesis' thresholds.
    EXPECT_EQ(fsp.weight_limit, kWeightLimitKg) << c.name;
    EXPECT_EQ(fsp.weight_time, kWeightTime) << c.name;
    EXPECT_EQ(fsp.link_timeout, kLinkTimeout) << c.name;
    EXPECT_EQ(fsp.rtk_timeout, kRtkTimeout) << c.name;
    EXPECT_EQ(r.res.abort_reason, abort_reason_name(c.reason)) << c.name;
    // Sensing delay of the condition + one control period.
    const double dtc = m.rates.control_period;
    double delay = dtc;
    if (c.reason == AbortReason::kOverweight) delay += m.rates.sensor_period;
    if (c.reason == AbortReason::kLink) delay += m.network.links[0].latency;
    if (c.reason == AbortReason::kRtk) delay += m.uav_gnss[0].latency + m.uav_gnss[0].period;
    double early = 0.0;  // s, how long before the fault a link's silence may start
    if (c.reason == AbortReason::kLink)
      early = (c.fw_link_cut ? m.fw_rtk_gnss.period : dtc) - m.network.links[0].latency;
    const double lat = r.metric("abort_latency_s");
    EXPECT_GE(lat, c.threshold - early - 1e-9) << c.name;
    EXPECT_LE(lat, c.threshold + delay + 1e-9) << c.name;
    EXPECT_EQ(r.metric("caught_count"), 0) << c.name;
    EXPECT_EQ(r.metric("catch_after_abort_count"), 0) << c.name;
    EXPECT_GE(r.metric("abort_separation_gain_m"), 3.0) << c.name;
    std::printf(
        "[measured] %s: abort %s, latency %.3f s (thesis threshold %.1f s, bound %.3f s), "
        "separation +%.2f m\n",
        c.name, r.res.abort_reason.c_str(), lat, c.threshold, c.threshold + delay,
        r.metric("abort_separation_gain_m"));
  }
}

TEST(RecoverySim, SameSeedSameLogOtherSeedDifferent) {
  const auto rows = [](long long seed) {
    const auto sc = scenario::load_scenario(scen("ch8_recovery"), {"sim.duration=20"}, seed);
    RecoverySim sim(sc.recovery, sc.seed);
    std::vector<double> row(sim.columns().size()), all;
    while (!sim.done()) {
      if (sim.log_due()) {
        sim.log_row(row.data());
        all.insert(all.end(), row.begin(), row.end());
      }
      EXPECT_FALSE(sim.step().has_value());
    }
    return all;
  };
  const auto a = rows(5), b = rows(5), c = rows(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Ch8Runs, SweepOnAHandfulOfSeedsIsDeterministicAndCounts) {
  io::SweepOptions o;
  o.seeds = 4;
  o.jobs = 2;
  const io::SweepResult a = io::run_sweep(scen("ch8_recovery"), {}, o);
  o.jobs = 1;
  const io::SweepResult b = io::run_sweep(scen("ch8_recovery"), {}, o);
  ASSERT_EQ(a.runs.size(), 4u);
  int s = 0;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_TRUE(a.runs[i].ok) << a.runs[i].error;
    EXPECT_EQ(a.runs[i].seed, 1 + i);
    EXPECT_EQ(a.runs[i].crossing_centre_distance_m, b.runs[i].crossing_centre_distance_m);
    EXPECT_EQ(a.runs[i].uav1_peak_tension_n, b.runs[i].uav1_peak_tension_n);
    s += a.runs[i].success ? 1 : 0;
  }
  EXPECT_EQ(a.successes, s);
  EXPECT_LE(a.wilson_low, a.success_rate);
  EXPECT_GE(a.wilson_high, a.success_rate);
  const auto w = io::wilson_interval(8, 10);
  EXPECT_NEAR(w.first, 0.4902, 1e-3);
  EXPECT_NEAR(w.second, 0.9433, 1e-3);
  std::printf("[measured] sweep of 4 seeds: %d successes\n", a.successes);
}

// Issue 14.1 through the whole world: ch8_recovery in headwinds of 6.8 m/s (the reported case:
// a planned net speed near v_rel) and 8 m/s (the fixed-wing's ground speed at v_rel: the net
// held at r_c) down runways at 0 and 135 degrees, each a 4-seed sweep of 80 s. Every run
// catches with no defect: ref.along never moves more than v_max allows, the commanded along-track
// speed stays within v_max (8 m/s), and the start comes at most the longest plan's duration
// (27.3 s: 1.5 times the hold's 18.2 s travel over 40 m) plus 20 % (the prediction on a gusty
// ground speed) before impact, not the 50 s of the defect.
TEST(Ch8Runs, StrongHeadwindsAtAnyHeadingGiveAWellPosedReference) {
  for (const double heading : {0.0, 135.0})
    for (const double wind : {6.8, 8.0}) {
      const double h = heading * 3.14159265358979323846 / 180.0;
      char mean[96];
      std::snprintf(mean, sizeof mean, "wind.mean=[%.6f,%.6f,0]", -wind * std::cos(h),
                    -wind * std::sin(h));
      io::SweepOptions o;
      o.seeds = 4;
      o.jobs = 2;
      const io::SweepResult r = io::run_sweep(
          scen("ch8_recovery"),
          {mean, "fixed_wing.pattern.heading_deg=" + std::to_string(heading), "sim.duration=80"},
          o);
      for (const io::SweepRun& x : r.runs) {
        const std::string at = std::string(mean) + " heading " + std::to_string(heading) +
                               " seed " + std::to_string(x.seed);
        EXPECT_TRUE(x.ok) << at << ": " << x.error;
        EXPECT_TRUE(x.caught) << at;
        EXPECT_EQ(x.defect, "none") << at;
        EXPECT_LE(x.mission_along_speed_max_mps, 8.0 + 1e-6) << at;
        EXPECT_LE(x.ref_along_step_max_m, 8.0 * 0.1 + 1e-6) << at;
        EXPECT_LE(x.start_lead_s, 1.2 * 27.3) << at;
        EXPECT_TRUE(x.success) << at;
      }
      std::printf("[measured] headwind %.1f m/s at %.0f deg: %d/%zu successes\n", wind, heading,
                  r.successes, r.runs.size());
    }
}

TEST(RecoverySim, ScenarioErrorsNameFileLineAndKey) {
  const std::string f = std::string(SLUNG_TEST_TMP) + "/bad_recovery.yaml";
  std::filesystem::create_directories(SLUNG_TEST_TMP);
  std::ofstream(f) << "model: recovery\nuav: {mass: 2.2}\nnet:\n  widht: 5\n";
  try {
    scenario::load_scenario(f, {});
    FAIL() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(f + ":4: key 'net.widht'"), std::string::npos) << e.what();
  }
  std::ofstream(f) << "model: recovery\nuav: {mass: 2.2}\nfaults:\n  - {type: melt, t: 3}\n";
  EXPECT_THROW(scenario::load_scenario(f, {}), scenario::ScenarioError);
}
