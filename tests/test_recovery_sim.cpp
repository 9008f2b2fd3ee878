// The Chapter 8 net-recovery world end to end: the bundled ch8_* scenarios through the simulator
// and the run driver (catch, fence, weight failsafe, gust miss then catch, each fault's abort
// reason, latency and separation), determinism, the sweep API and scenario errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "slung/control/net_recovery_controller.hpp"
#include "slung/io/run.hpp"
#include "slung/io/sweep.hpp"
#include "slung/scenario/scenario.hpp"
#include "slung/world/recovery_sim.hpp"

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

// The weight failsafe stays armed through the catch (Section 8.4.6): a snag that pulls the net
// down by 30 N 4 s after the catch aborts "overweight" within 0.5 s + a control period, and
// does not once the check is disarmed at the catch (failsafe.weight_after_catch false).
TEST(RecoverySim, WeightFailsafeArmedThroughTheCatch) {
  const std::string snag = "faults=[{type: overweight, t: 28, duration: 3, force: [0, 0, 30]}]";
  for (const bool armed : {true, false}) {
    auto sc = scenario::load_scenario(
        scen("ch8_recovery"),
        {snag, std::string("failsafe.weight_after_catch=") + (armed ? "true" : "false")});
    io::RunOptions opt;
    opt.write_files = false;
    const auto res = io::run_scenario(sc, opt);
    ASSERT_TRUE(res.ok) << res.error;
    std::printf(
        "[measured] ch8_recovery, snag after the catch, check %s: weight failsafe %g, "
        "abort '%s'\n",
        armed ? "armed" : "disarmed", res.metrics.at("weight_failsafe_count"),
        res.abort_reason.c_str());
    ASSERT_LT(res.metrics.at("catch_time_s"), 28.0);
    EXPECT_EQ(res.metrics.at("caught_count"), 1);
    EXPECT_EQ(res.metrics.at("weight_failsafe_count"), armed ? 1 : 0);
    EXPECT_EQ(res.abort_reason, armed ? "overweight" : "none");
  }
}

// The mesh as built (Section 8.4.3), leg by leg, against the law written out here from the
// thread's facts: 0.3 mm nylon (E 2.5 GPa), 4 threads per leg, legs from the hook point to the
// frame's corners, tension-only, the bottom rod (0.28 kg) lifted rather than pulled harder than
// its weight. Net frame: x normal, y along the rods, z down the net; 5 x 3 m.
TEST(NetMesh, LegsPullAsNylonThreadsFromTheHookToTheCorners) {
  const auto sc = scenario::load_scenario(scen("ch8_recovery"), {});
  RecoveryPlant p(sc.recovery, sc.seed);
  const MultibodyModel& m = p.model().mb;
  MbVector x = p.state().x;
  const int fw = p.model().fw, net = p.model().net;
  const Vec3 pn = mb_position(m, x, net);
  const Mat3 R = mb_attitude(m, x, net).toRotationMatrix();
  ASSERT_EQ(mb_velocity(m, x, net).norm(), 0.0);
  const double EA = 2.5e9 * 4.0 * M_PI / 4.0 * 0.3e-3 * 0.3e-3;  // N
  const double g = m.g;
  p.mutable_state().caught = true;
  const auto force_at = [&](const Vec3& hook, const Vec3& r_fw, Vec3* tau,
                            const Vec3& v_fw = Vec3::Zero()) {
    p.mutable_state().catch_point_net = hook;
    mb_set_body(m, x, fw, pn + R * r_fw, R * v_fw);
    return Vec3(R.transpose() * p.catch_force(x, tau));  // {net}
  };
  // The law: each stretched leg pulls the fixed-wing toward its corner with (E A / L0) x stretch
  // plus 2 x 0.05 x sqrt(k m_fw) x the stretch rate; a slack leg does not pull at all.
  const auto expected = [&](const Vec3& hook, const Vec3& r_fw, Vec3& tau, const Vec3& v_fw) {
    Vec3 F = Vec3::Zero();
    tau.setZero();
    for (const double y : {-2.5, 2.5})
      for (const double z : {-1.5, 1.5}) {
        const Vec3 c(0.0, y, z);
        const double L0 = (hook - c).norm(), l = (r_fw - c).norm();
        if (l <= L0) continue;
        const Vec3 u = (r_fw - c) / l;
        const double k = EA / L0;
        double T = std::max(0.0, k * (l - L0) + 2.0 * 0.05 * std::sqrt(k * 1.5) * u.dot(v_fw));
        if (z > 0 && -u.z() > 0) T = std::min(T, 0.5 * 0.28 * g / -u.z());
        F -= T * u;
        tau += c.cross(T * u);
      }
    return F;
  };
  struct Case {
    const char* what;
    Vec3 hook, r_fw, v_fw = Vec3::Zero();
  };
  const Case cases[] = {
      {"centre, 5 cm down: the top legs carry it, the bottom legs go slack", Vec3::Zero(),
       Vec3(0, 0, 0.05)},
      {"centre, 0.4 m into the net", Vec3::Zero(), Vec3(0.4, 0, 0)},
      {"off-centre hook, pulled down and back", Vec3(0, 1.7, 0.4), Vec3(0.3, 1.6, 0.6)},
      {"1 m above the hook: only the bottom legs, capped at the bottom rod's weight", Vec3::Zero(),
       Vec3(0, 0, -1.0)},
      {"5 mm down, rising at 5 m/s: the damping outweighs the top legs' stretch and the slack "
       "bottom legs do not pull: no force",
       Vec3::Zero(), Vec3(0, 0, 0.005), Vec3(0, 0, -5.0)},
      {"0.2 m into the net, moving on into it at 3 m/s", Vec3::Zero(), Vec3(0.2, 0, 0.1),
       Vec3(3.0, 0, 0)},
  };
  for (const Case& k : cases) {
    Vec3 tau, tau_e;
    const Vec3 F = force_at(k.hook, k.r_fw, &tau, k.v_fw);
    const Vec3 Fe = expected(k.hook, k.r_fw, tau_e, k.v_fw);
    std::printf("[measured] mesh, %s: F = (%.3f, %.3f, %.3f) N\n", k.what, F.x(), F.y(), F.z());
    EXPECT_LT((F - Fe).norm(), 1e-9 * (1.0 + Fe.norm())) << k.what;
    EXPECT_LT((tau - tau_e).norm(), 1e-9 * (1.0 + tau_e.norm())) << k.what;
  }
  // Above the hook the pull is the bottom rod's weight, whatever the stretch.
  Vec3 tau;
  EXPECT_NEAR(force_at(Vec3::Zero(), Vec3(0, 0, -1.0), &tau).z(), 0.28 * g, 1e-9);
  // At the hook point the mesh is unstretched: no force.
  EXPECT_EQ(force_at(Vec3(0, 1.0, 0.5), Vec3(0, 1.0, 0.5), &tau).norm(), 0.0);
}

// Figure 8.18: the catch's peak on the more loaded multirotor in 2.0-3.0 kgf (thesis: about
// 2.5 kg on each as the fixed-wing enters) for the typical catch, the median over seeds 1-20
// (each seed's gusts move where the hooks meet the mesh), settling to the net and the
// fixed-wing's weight (0.6 + 1.5 kg) with a give of the mesh below 1.5 m (half the net's height).
TEST(RecoverySim, TheCatchAsBuiltAgainstFigure818) {
  const Ran r = run("ch8_recovery");
  const double p1 = r.metric("uav1_peak_tension_kg"), p2 = r.metric("uav2_peak_tension_kg");
  std::printf(
      "[measured] ch8_recovery catch: peak %.2f / %.2f kgf, give %.2f m, settled %.3f "
      "kgf (hit %.2f m from the centre)\n",
      p1, p2, r.metric("catch_give_m"), r.metric("hanging_tension_total_kg"),
      r.metric("catch_centre_distance_m"));
  io::SweepOptions o;
  o.seeds = 20;
  o.jobs = 2;
  const io::SweepResult sw = io::run_sweep(scen("ch8_recovery"), {}, o);
  std::vector<double> peak;
  for (const io::SweepRun& x : sw.runs)
    if (x.caught) peak.push_back(std::max(x.uav1_peak_tension_n, x.uav2_peak_tension_n) / 9.81);
  ASSERT_EQ(peak.size(), 20u);
  std::sort(peak.begin(), peak.end());
  const double median = 0.5 * (peak[9] + peak[10]);
  std::printf("[measured] ch8_recovery seeds 1-20: higher peak median %.2f kgf (%.2f-%.2f)\n",
              median, peak.front(), peak.back());
  EXPECT_GE(median, 2.0);
  EXPECT_LE(median, 3.0);
  EXPECT_GT(std::min(p1, p2), 1.05);  // above the settled share: a dynamic peak on both
  EXPECT_NEAR(r.metric("hanging_tension_total_kg"), 0.6 + 1.5, 0.05 * 2.1);
  EXPECT_GT(r.metric("catch_give_m"), 0.0);
  EXPECT_LT(r.metric("catch_give_m"), 1.5);
}

// Issue 14.6: the net's weak point. The nominal catch crosses dy metres inside a free side edge;
// with catch.edge_margin just above dy only the wing meets the mesh and the fixed-wing flies on
// (a miss, "wing_only" in the sweep), just below it the hooks latch as before.
TEST(RecoverySim, TheNetsFreeSideEdgeDoesNotHold) {
  const auto sc0 = scenario::load_scenario(scen("ch8_recovery"), {});
  RecoverySim sim0(sc0.recovery, sc0.seed);
  while (!sim0.done() && !sim0.state().caught) ASSERT_FALSE(sim0.step().has_value());
  ASSERT_TRUE(sim0.state().caught);  // the nominal pass catches
  const double dy = 2.5 - std::abs(sim0.state().out.catch_hit.hit.x());
  std::printf("[measured] ch8_recovery crosses %.3f m inside the side edge\n", dy);
  ASSERT_GT(dy, 0.05);
  for (const double margin : {dy + 0.01, dy - 0.01}) {
    auto sc = scenario::load_scenario(scen("ch8_recovery"),
                                      {"catch.edge_margin=" + std::to_string(margin)});
    io::RunOptions opt;
    opt.write_files = false;
    const auto res = io::run_scenario(sc, opt);
    ASSERT_TRUE(res.ok) << res.error;
    const bool weak = margin > dy;
    EXPECT_EQ(res.metrics.at("caught_count"), weak ? 0 : 1) << margin;
    EXPECT_EQ(res.metrics.at("weak_point_miss_count"), weak ? 1 : 0) << margin;
    if (weak) {
      EXPECT_EQ(res.metrics.at("miss_count"), 1);
      EXPECT_LT(res.metrics.at("miss_beside_m"), 0.0);  // it crossed inside the net's width
      io::SweepRun r;
      r.ok = true;
      r.abort_reason = res.abort_reason;
      EXPECT_EQ(io::sweep_failure(r, res.metrics), "wing_only");
    }
  }
}

// Issue 14.6: the field trial's sweep, its breakdown adding up to its runs.
TEST(RecoverySim, FieldTrialSweepBreakdownAddsUp) {
  io::SweepOptions o;
  o.seeds = 12;
  o.jobs = 2;
  const io::SweepResult r = io::run_sweep(scen("ch8_field"), {}, o);
  int total = 0;
  for (const auto& [cause, n] : r.failures) total += n;
  std::printf("[measured] ch8_field, 12 seeds: %d successes\n", r.successes);
  EXPECT_EQ(total, 12);
  EXPECT_EQ(r.failures.count("none") ? r.failures.at("none") : 0, r.successes);
  EXPECT_EQ(r.failures.count("error"), 0u);
  for (const io::SweepRun& x : r.runs) EXPECT_EQ(x.success, x.failure == "none") << x.seed;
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
