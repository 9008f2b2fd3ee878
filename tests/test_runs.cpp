// The bundled Chapter 3 scenarios, run end to end through the run driver, measured against
// the figures of the foundation issue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "slung/control/controllers.hpp"
#include "slung/io/log_csv.hpp"
#include "slung/io/run.hpp"

using namespace slung;
namespace fs = std::filesystem;

namespace {

io::RunResult run(const std::string& name, const std::vector<std::string>& sets = {},
                  const std::string& tag = "") {
  const auto sc = scenario::load_scenario(io::bundled_scenario_dir() + "/" + name + ".yaml", sets);
  // One folder per test: ctest runs tests as parallel processes.
  const std::string out = std::string(SLUNG_TEST_TMP) + "/runs_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/" +
                          name + tag;
  auto res = io::run_scenario(sc, {out, false});
  EXPECT_TRUE(res.ok) << res.error;
  return res;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void print(const std::string& what, double v) {
  std::printf("[measured] %s = %.6g\n", what.c_str(), v);
}

}  // namespace

// ch3_step: the wind estimate converges to the true disturbance within 2 %, hover error RMS over
// the last 10 s < 2 cm, and the reference stays inside its speed/acceleration/jerk limits.
TEST(Ch3Runs, StepTracksAndEstimatesWind) {
  const auto m = run("ch3_step").metrics;
  print("ch3_step disturbance_estimate_error_pct", m.at("disturbance_estimate_error_pct"));
  print("ch3_step hover_error_rms_last10s_m", m.at("hover_error_rms_last10s_m"));
  EXPECT_LT(m.at("disturbance_estimate_error_pct"), 2.0);
  EXPECT_LT(m.at("hover_error_rms_last10s_m"), 0.02);
  // Near what it does (0.75 %, 1.31 cm): half the adaptation gain or a wrong term moves these.
  EXPECT_LT(m.at("disturbance_estimate_error_pct"), 1.0);
  EXPECT_LT(m.at("hover_error_rms_last10s_m"), 0.016);
  EXPECT_LE(m.at("ref_speed_limit_ratio"), 1.0);
  EXPECT_LE(m.at("ref_accel_limit_ratio"), 1.0);
  EXPECT_LE(m.at("ref_jerk_limit_ratio"), 1.0);
  EXPECT_GT(m.at("ref_speed_limit_ratio"), 0.99);  // the 4 m/s setpoint of Table 3.1 is reached
}

// Swing damping: residual swing in the 10 s after the stop at least 80 % below the undamped
// step; swing RMS about the quasi-static angle over the figure-8 at least 50 % below.
TEST(Ch3Runs, SwingDampingReducesSwing) {
  const auto a = run("ch3_step").metrics, b = run("ch3_step_damped").metrics;
  const double step_red =
      1 - b.at("residual_swing_amplitude_rad") / a.at("residual_swing_amplitude_rad");
  print("step residual swing reduction", step_red);
  EXPECT_GE(step_red, 0.80);
  // Near what it does (0.0073 rad left of 0.360 rad: 98 %); the delayed feedback with half its
  // delay leaves about 4x as much.
  EXPECT_GE(step_red, 0.97);
  EXPECT_LT(b.at("residual_swing_amplitude_rad"), 0.0095);
  EXPECT_GT(a.at("residual_swing_amplitude_rad"), 0.30);
  EXPECT_GE(a.at("residual_swing_window_s"), 10.0);
  EXPECT_GE(b.at("residual_swing_window_s"), 10.0);
  const auto c = run("ch3_figure8").metrics, d = run("ch3_figure8_damped").metrics;
  const double f8_red = 1 - d.at("swing_rms_rad") / c.at("swing_rms_rad");
  print("figure-8 swing RMS reduction", f8_red);
  EXPECT_GE(f8_red, 0.50);
  EXPECT_GE(f8_red, 0.85);  // measured 87.6 %
  // The price: the shaper's lag (about t2 / 2 = pi / (2 w_d)), not a loss of tracking.
  EXPECT_GT(b.at("lag_s") - a.at("lag_s"), 0.8);
  EXPECT_LT(b.at("lag_s") - a.at("lag_s"), 1.3);
  EXPECT_LT(d.at("tracking_error_rms_m"), 0.1);
}

// Wrong controller model (load mass +30 %, wire -20 %): the step stays stable and accurate.
TEST(Ch3Runs, RobustToModelError) {
  for (const char* name : {"ch3_step", "ch3_step_damped"}) {
    const auto m =
        run(name, {"controller.model.load_mass=0.325", "controller.model.length=3.36"}, "_robust")
            .metrics;
    print(std::string(name) + " robust tracking_error_max_m", m.at("tracking_error_max_m"));
    EXPECT_LT(m.at("tracking_error_max_m"), 0.5) << name;
    EXPECT_LT(m.at("hover_error_rms_last10s_m"), 0.05) << name;
  }
}

// Same scenario and seed: byte-identical log.csv.
TEST(Ch3Runs, Deterministic) {
  const std::vector<std::string> sets{"wind.dryden.enabled=true",
                                      "wind.dryden.sigma=[0.5,0.5,0.2]"};
  run("ch3_step_damped", sets, "_det_a");
  run("ch3_step_damped", sets, "_det_b");
  const fs::path base = fs::path(SLUNG_TEST_TMP) / "runs_Deterministic";
  const std::string a = slurp(base / "ch3_step_damped_det_a/log.csv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, slurp(base / "ch3_step_damped_det_b/log.csv"));
}

// Section 4.4.3: with forces cancelling the constraint forces, each multirotor's attitude
// settles so that its cable passes through its centre of gravity (Figure 4.4).
TEST(Ch4Runs, ThreeOffsetAlignsWithWire) {
  const auto m = run("ch4_three_offset").metrics;
  print("ch4_three_offset wire_alignment_error_max_deg", m.at("wire_alignment_error_max_deg"));
  print("ch4_three_offset cable_length_error_max_m", m.at("cable_length_error_max_m"));
  EXPECT_LT(m.at("wire_alignment_error_max_deg"), 0.5);
  EXPECT_LT(m.at("cable_length_error_max_m"), 1e-9);
  EXPECT_GT(m.at("tension_max_n"), 0.5 * 9.81 / 3);
}

// Section 7.4 (Design 1): the load mass (sum of vertical deltas over g) within 2 % of 3 kg, the
// wind bias within 5 % of the true force, inter-UAV distances settle slightly below Delta.
TEST(Ch7Runs, Design1EstimatesLoadAndWind) {
  const auto m = run("ch7_design1").metrics;
  print("ch7_design1 load_mass_estimate_kg", m.at("load_mass_estimate_kg"));
  print("ch7_design1 wind_bias_error_pct", m.at("wind_bias_error_pct"));
  EXPECT_NEAR(m.at("load_mass_estimate_kg"), 3.0, 0.06);
  EXPECT_LT(m.at("wind_bias_error_pct"), 5.0);
  for (int l = 1; l <= 3; ++l) {
    const double d = m.at("link" + std::to_string(l) + "_distance_final_m");
    print("ch7_design1 link" + std::to_string(l) + "_distance_final_m", d);
    EXPECT_LT(d, 2.0);
    EXPECT_GT(d, 1.5);
  }
}

// Section 7.6 (Design 2): link errors below 1 cm in steady transit, estimates within 5 % of
// the true per-vehicle disturbance; a time-varying mission velocity keeps the links bounded.
TEST(Ch7Runs, Design2ConvergesInTransit) {
  const auto m = run("ch7_design2").metrics;
  print("ch7_design2 link_error_max_last10s_m", m.at("link_error_max_last10s_m"));
  print("ch7_design2 estimate_error_max_pct", m.at("estimate_error_max_pct"));
  EXPECT_LT(m.at("link_error_max_last10s_m"), 0.01);
  EXPECT_LT(m.at("estimate_error_max_pct"), 5.0);
  // Near what it does (0.14 mm, 0.016 %): half the adaptation gain Lambda gives about 0.6 %.
  EXPECT_LT(m.at("link_error_max_last10s_m"), 0.0005);
  EXPECT_LT(m.at("estimate_error_max_pct"), 0.05);
  const auto tv = run("ch7_design2",
                      {"controller.mission.segments=[{t: 0, v: [1, 0, 0]}, {t: 30, v: [2, 1, 0]},"
                       " {t: 45, v: [0, -1, 0]}, {t: 55, v: [1, 0, 0]}]"},
                      "_varying")
                      .metrics;
  print("ch7_design2 time-varying v(t): link_error_max_after5s_m",
        tv.at("link_error_max_after5s_m"));
  EXPECT_LT(tv.at("link_error_max_after5s_m"), 0.5);
  EXPECT_LT(tv.at("link_error_max_last10s_m"), 0.05);
}

// Section 7.7 on ideal sensors and links: the field missions are flown; mean link error per
// link (Table 7.1) is printed; the too-low bias limit saturates with the heavy load only, and
// without it the heavy load's mass is estimated.
TEST(Ch7Runs, FieldTrials) {
  const auto light = run("ch7_field_light_ideal").metrics,
             heavy = run("ch7_field_heavy_ideal").metrics;
  for (int l = 1; l <= 3; ++l) {
    const std::string k = "link" + std::to_string(l) + "_error_mean_m";
    print("ch7_field_light_ideal " + k, light.at(k));
    print("ch7_field_heavy_ideal " + k, heavy.at(k));
    EXPECT_LT(light.at(k), 1.0);
    EXPECT_LT(heavy.at(k), 1.5);
  }
  EXPECT_EQ(light.at("saturation_active_pct"), 0.0);
  EXPECT_GT(heavy.at("saturation_active_pct"), 10.0);
  const auto unsat =
      run("ch7_field_heavy_ideal", {"controller.saturation.enabled=false"}, "_unsat").metrics;
  print("ch7_field_heavy_ideal unsaturated link1_error_mean_m", unsat.at("link1_error_mean_m"));
  EXPECT_NEAR(unsat.at("load_mass_estimate_kg"), 2.2, 0.15);
  EXPECT_LT(unsat.at("link1_error_mean_m") + unsat.at("link2_error_mean_m") +
                unsat.at("link3_error_mean_m"),
            heavy.at("link1_error_mean_m") + heavy.at("link2_error_mean_m") +
                heavy.at("link3_error_mean_m"));
}

// Section 7.7 on the platform that flew it (ch7_field_light/heavy: 200 ms RTK extrapolated,
// the autopilot's velocity, TDMA radio, attitude autopilots). The thesis: the mean link errors
// stay below 0.4 m (light) and 0.6 m (heavy); the goal: the heavy load's mean over
// the links within a factor of 1.5 of Table 7.1's (0.57 + 0.34 + 0.46) / 3. With the 200 ms
// RTK velocity in the damping term instead, the loop rings (the reason for the autopilot's
// velocity); the Chapter 9 fusion does better than the extrapolation.
TEST(Ch7Runs, FieldTrialsOnTheirPlatform) {
  const auto mean = [](const std::map<std::string, double>& m) {
    return (m.at("link1_error_mean_m") + m.at("link2_error_mean_m") + m.at("link3_error_mean_m")) /
           3.0;
  };
  const auto light = run("ch7_field_light").metrics, heavy = run("ch7_field_heavy").metrics;
  for (int l = 1; l <= 3; ++l) {
    const std::string k = "link" + std::to_string(l) + "_error_mean_m";
    print("ch7_field_light " + k, light.at(k));
    print("ch7_field_heavy " + k, heavy.at(k));
    EXPECT_LT(light.at(k), 0.4);
    EXPECT_LT(heavy.at(k), 0.6);
  }
  const double table_heavy = (0.57 + 0.34 + 0.46) / 3.0;
  EXPECT_GT(mean(heavy), table_heavy / 1.5);
  EXPECT_LT(mean(heavy), table_heavy * 1.5);
  const auto ringing =
      run("ch7_field_light", {"sensors.nav.velocity=navigation"}, "_rtk_velocity").metrics;
  print("ch7_field_light with the RTK velocity: mean link error", mean(ringing));
  EXPECT_GT(mean(ringing), 0.6);
  for (const char* n : {"ch7_field_light", "ch7_field_heavy"}) {
    const auto fused = run(std::string(n) + "_fused").metrics;
    print(std::string(n) + "_fused mean link error", mean(fused));
    EXPECT_LT(mean(fused), mean(std::string(n) == "ch7_field_light" ? light : heavy));
  }
}

// Issue 14.2, the along-track profile open loop as the thesis designed it (along_gain 0).
// Integrating xi = v - v^d - Gamma u of (7.50)-(7.51) with Y = I over the start, the
// multirotors' mean along-track position falls behind the profile by the mean change of the
// bias estimate over Lambda (Gamma u cancels between the two ends of the one link):
// x - x_profile = Delta theta_hat / Lambda. The estimate must learn the drag's rise with speed
// (about 5 N per multirotor), so the Chapter 7 defaults (Lambda 2) leave the formation metres
// behind (the 31 m catch for r_c 40), and the bandwidth of Section 8.4.5 (Lambda 22.5)
// a fraction of a metre.
TEST(Ch8Runs, OpenLoopProfileLagIsTheBiasChangeOverLambda) {
  const double dtc = 0.1;  // coordinator.period: ref.along is the profile one period ahead
  // Section 8.4.5's rule for the default: critically damped at 1.5 x the high-gain generator's
  // 2.0 rad/s, m = 2.2 kg multirotor + half the 0.6 kg net.
  const double Lambda_rule = (2.2 + 0.3) * 3.0 * 3.0;
  for (const auto& [tag, sets, Lambda] :
       std::vector<std::tuple<std::string, std::vector<std::string>, double>>{
           {"_bandwidth", {}, Lambda_rule},
           {"_ch7_gains", {"formation.k=4", "formation.Lambda=[2,2,2]"}, 2.0}}) {
    run("ch8_recovery", sets, tag);
    const io::LogTable log = io::read_log_csv(fs::path(SLUNG_TEST_TMP) /
                                              "runs_OpenLoopProfileLagIsTheBiasChangeOverLambda" /
                                              ("ch8_recovery" + tag) / "log.csv");
    std::map<std::string, std::vector<double>> c;
    for (std::size_t k = 0; k < log.columns.size(); ++k) c[log.columns[k]] = log.data[k];
    std::size_t i0 = 0, i1 = 0;
    while (i0 < c.at("t").size() && c.at("sup.mode")[i0] != 2.0) ++i0;  // start
    while (i1 < c.at("t").size() && c.at("fw.caught")[i1] < 0.5) ++i1;  // the catch
    ASSERT_LT(i1, c.at("t").size()) << tag;
    ASSERT_LT(i0, i1) << tag;
    // Runway heading 0 from the origin: along-track = north.
    auto lag = [&](std::size_t i) {
      const double mid = 0.5 * (c.at("uav1.p.x")[i] + c.at("uav2.p.x")[i]);
      // ref.along is the profile at the coordinator's last tick + one period.
      const double t = c.at("t")[i], lead = dtc - std::fmod(t + 1e-9, dtc);
      return mid - (c.at("ref.along")[i] - lead * c.at("ref.v.x")[i]);
    };
    auto theta = [&](std::size_t i) {
      return 0.5 * (c.at("uav1.ctrl.theta_hat.x")[i] + c.at("uav2.ctrl.theta_hat.x")[i]);
    };
    const double d_lag = lag(i1) - lag(i0), predicted = (theta(i1) - theta(i0)) / Lambda;
    print("ch8_recovery" + tag + " formation lag gained over the start (m)", d_lag);
    print("ch8_recovery" + tag + " Delta theta_hat / Lambda (m)", predicted);
    print("ch8_recovery" + tag + " catch_net_along_m", c.at("net.along")[i1]);
    // One coordinator period of the profile's speed change bounds the ref.along timing.
    EXPECT_NEAR(d_lag, predicted, 0.15) << tag;
    if (tag == "_bandwidth")
      EXPECT_GT(d_lag, -1.0);
    else
      EXPECT_LT(d_lag, -2.0);
  }
}

// Six vehicles on a ring graph (each sees two neighbours) converge with one load.
TEST(Ch7Runs, Ring6Converges) {
  const auto m = run("ch7_ring6").metrics;
  print("ch7_ring6 link_error_max_last10s_m", m.at("link_error_max_last10s_m"));
  print("ch7_ring6 estimate_error_max_pct", m.at("estimate_error_max_pct"));
  EXPECT_LT(m.at("link_error_max_last10s_m"), 0.1);
  EXPECT_LT(m.at("estimate_error_max_pct"), 5.0);
  EXPECT_NEAR(m.at("load_mass_estimate_kg"), 4.0, 0.2);
}

// Section 5.2.1 / 5.2.3: the formation angles within 1 deg; the load carried to [1, 5, 0]
// within 0.1 m with the formation error below 2 deg during transport.
TEST(Ch5Runs, FormationAndTransport) {
  const auto f = run("ch5_formation").metrics;
  print("ch5_formation formation_error_final_deg", f.at("formation_error_final_deg"));
  print("ch5_formation formation_settling_time_s", f.at("formation_settling_time_s"));
  print("ch5_formation load_drift_m", f.at("load_drift_m"));
  EXPECT_LT(f.at("formation_error_final_deg"), 1.0);
  EXPECT_LT(f.at("formation_settling_time_s"), 20.0);
  const auto t = run("ch5_transport").metrics;
  print("ch5_transport load_final_error_m", t.at("load_final_error_m"));
  print("ch5_transport formation_error_max_transport_deg",
        t.at("formation_error_max_transport_deg"));
  EXPECT_LT(t.at("load_final_error_m"), 0.1);
  EXPECT_LT(t.at("formation_error_max_transport_deg"), 2.0);
  // Near what it does (load drift 0.187 m while the formation forms, 0.146 deg of formation
  // error in transport): without the m v_d' feed-forward of (5.10) they are 0.215 m, 0.170 deg.
  EXPECT_LT(f.at("load_drift_m"), 0.2);
  EXPECT_LT(t.at("formation_error_max_transport_deg"), 0.16);
}

// Chapter 6 (Figures 6.5-6.8), complete graph and line graph 1-2-3: coordination error after
// 5 s < 0.01 m, path-following error < 0.1 m, load speed 3 +/- 0.1 m/s and wire-tension spread
// < 15 % in the constant-speed phase. Without the tilt of (6.54)-(6.55) the spread is larger.
TEST(Ch6Runs, CoordinatedPathFollowing) {
  for (const char* name : {"ch6_circle", "ch6_circle_line"}) {
    const auto m = run(name).metrics;
    const std::string n = name;
    print(n + " coordination_error_max_after_5s_m", m.at("coordination_error_max_after_5s_m"));
    print(n + " path_error_max_constant_speed_m", m.at("path_error_max_constant_speed_m"));
    print(n + " load_speed_min_constant_speed_mps", m.at("load_speed_min_constant_speed_mps"));
    print(n + " load_speed_max_constant_speed_mps", m.at("load_speed_max_constant_speed_mps"));
    print(n + " tension_spread_max_constant_speed_pct",
          m.at("tension_spread_max_constant_speed_pct"));
    print(n + " constant_speed_phase_s", m.at("constant_speed_phase_s"));
    EXPECT_GT(m.at("constant_speed_phase_s"), 5.0);
    EXPECT_GT(m.at("coordination_error_max_m"), 0.9);  // the vehicles started 1 m apart in gamma
    EXPECT_LT(m.at("coordination_error_max_after_5s_m"), 0.01);
    EXPECT_LT(m.at("path_error_max_constant_speed_m"), 0.1);
    EXPECT_NEAR(m.at("load_speed_min_constant_speed_mps"), 3.0, 0.1);
    EXPECT_NEAR(m.at("load_speed_max_constant_speed_mps"), 3.0, 0.1);
    EXPECT_LT(m.at("tension_spread_max_constant_speed_pct"), 15.0);
  }
  const auto flat = run("ch6_circle", {"controller.tilt=false"}, "_flat").metrics;
  print("ch6_circle tilt=false tension_spread_max_constant_speed_pct",
        flat.at("tension_spread_max_constant_speed_pct"));
  const auto tilted = run("ch6_circle").metrics;
  EXPECT_GT(flat.at("tension_spread_max_constant_speed_pct"),
            tilted.at("tension_spread_max_constant_speed_pct"));
}

// The on-board platform (issue: sensors, links, agents). Raw delayed RTK against the Chapter 9
// fused estimator: tracking error RMS for the Ch. 3 damped step and link error RMS for the
// Ch. 7 Design 2 transit, each at least 30 % lower with fusion.
TEST(PlatformRuns, FusedNavigationBeatsRawDelayedRtk) {
  const auto r3 = run("ch3_step_rtk").metrics, f3 = run("ch3_step_rtk_fused").metrics;
  print("ch3_step_rtk tracking_error_rms_m", r3.at("tracking_error_rms_m"));
  print("ch3_step_rtk_fused tracking_error_rms_m", f3.at("tracking_error_rms_m"));
  print("ch3_step_rtk uav1_nav_error_rms_m", r3.at("uav1_nav_error_rms_m"));
  print("ch3_step_rtk_fused uav1_nav_error_rms_m", f3.at("uav1_nav_error_rms_m"));
  EXPECT_LT(f3.at("tracking_error_rms_m"), 0.7 * r3.at("tracking_error_rms_m"));
  EXPECT_LT(f3.at("uav1_nav_error_rms_m"), 0.7 * r3.at("uav1_nav_error_rms_m"));
  const auto r7 = run("ch7_design2_rtk").metrics, f7 = run("ch7_design2_rtk_fused").metrics;
  print("ch7_design2_rtk link_error_rms_after5s_m", r7.at("link_error_rms_after5s_m"));
  print("ch7_design2_rtk_fused link_error_rms_after5s_m", f7.at("link_error_rms_after5s_m"));
  EXPECT_LT(f7.at("link_error_rms_after5s_m"), 0.7 * r7.at("link_error_rms_after5s_m"));
  // The delay is what hurts: the raw estimate lags by about v x (latency + period / 2).
  EXPECT_GT(r7.at("uav1_nav_error_rms_m"), 5.0 * f7.at("uav1_nav_error_rms_m"));
  // Each figure near what it is (tracking RMS 0.792 / 0.074 m, peak tension 17.7 N, link RMS
  // 1.19 / 0.094 m): a controller that reads the truth instead of its estimate flies the raw
  // case at 0.17 m and 2.8 N.
  EXPECT_NEAR(r3.at("tracking_error_rms_m"), 0.79, 0.12);
  EXPECT_NEAR(r3.at("tension_max_n"), 17.7, 2.5);
  EXPECT_LT(f3.at("tracking_error_rms_m"), 0.09);
  EXPECT_NEAR(r7.at("link_error_rms_after5s_m"), 1.19, 0.2);
  EXPECT_LT(f7.at("link_error_rms_after5s_m"), 0.115);
}

// A 0.3 s outage of every link mid-transit: the formation stays stable, the radio statistics in
// summary.json count the messages lost in the window.
TEST(PlatformRuns, OutageStaysStable) {
  const auto res = run("ch7_design2_outage");
  const auto& m = res.metrics;
  print("ch7_design2_outage link_error_max_outage_m", m.at("link_error_max_outage_m"));
  print("ch7_design2_outage link_error_max_before_outage_m",
        m.at("link_error_max_before_outage_m"));
  EXPECT_LT(m.at("link_error_max_outage_m"), 0.5);
  EXPECT_LT(m.at("link_error_max_last10s_m"), 0.5);
  // Near what it does (0.076 m in the outage, 0.086 m over the last 10 s).
  EXPECT_LT(m.at("link_error_max_outage_m"), 0.1);
  EXPECT_LT(m.at("link_error_max_last10s_m"), 0.11);
  const fs::path dir = fs::path(SLUNG_TEST_TMP) / "runs_OutageStaysStable/ch7_design2_outage";
  const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
  long lost = 0, sent = 0;
  for (const auto& [name, l] : j.at("links").items()) {
    lost += l.at("dropped_outage").get<long>();
    sent += l.at("sent").get<long>();
    EXPECT_NEAR(l.at("mean_latency_s").get<double>(), 0.02, 0.03) << name;
  }
  // 30 Hz broadcasts on 6 directed links over 0.3 s: 9 or 10 per link.
  EXPECT_GE(lost, 6 * 9);
  EXPECT_LE(lost, 6 * 10);
  EXPECT_GT(sent, 6 * 2000);
}

// Noise on, same seed: byte-identical logs; another seed differs.
TEST(PlatformRuns, DeterministicWithNoise) {
  run("ch3_step_rtk_fused", {}, "_a");
  run("ch3_step_rtk_fused", {}, "_b");
  run("ch3_step_rtk_fused", {"sim.seed=7"}, "_c");
  const fs::path base = fs::path(SLUNG_TEST_TMP) / "runs_DeterministicWithNoise";
  const std::string a = slurp(base / "ch3_step_rtk_fused_a/log.csv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, slurp(base / "ch3_step_rtk_fused_b/log.csv"));
  EXPECT_NE(a, slurp(base / "ch3_step_rtk_fused_c/log.csv"));
}

// With the perfect profile and instant links every controller input is the truth of its tick:
// each agent's estimate is the vehicle's true state and what it heard from the others is their
// true state at the same instant (so results are as before the agents existed).
TEST(PlatformRuns, PerfectAgentsSeeTheTruth) {
  for (const char* name : {"ch7_design2", "ch6_circle"}) {
    const auto sc = scenario::load_scenario(io::bundled_scenario_dir() + "/" + name + ".yaml", {});
    MultibodySim sim(sc.multibody, sc.seed);
    const std::size_t nu = sc.multibody.uavs.size();
    double worst = 0;
    for (int k = 0; k < 500; ++k) {
      std::vector<Eigen::Vector3d> p(nu);
      for (std::size_t u = 0; u < nu; ++u)
        p[u] = mb_position(sim.model().mb, sim.state().x, sc.multibody.uavs[u].body);
      const bool control = sim.state().tick % 10 == 0;
      ASSERT_FALSE(sim.step().has_value());
      if (!control) continue;
      for (std::size_t u = 0; u < nu; ++u) {
        const Agent& a = sim.agent(static_cast<int>(u));
        worst = std::max(worst, (a.measurement().p - p[u]).norm());
        // What the formation controller heard from the others over the instant radio.
        if (const auto* pc = dynamic_cast<const PassivityController*>(&a.controller()))
          for (std::size_t j = 0; j < nu; ++j)
            if (j != u) worst = std::max(worst, (pc->heard_p(static_cast<int>(j)) - p[j]).norm());
      }
    }
    EXPECT_EQ(worst, 0.0) << name;
  }
}
