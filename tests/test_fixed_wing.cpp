// Fixed-wing point-mass model and autopilot (Section 8.3.1, Figures 8.13 and 8.15).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "slung/dynamics/fixed_wing.hpp"

using namespace slung;

namespace {

// Radius of the circle through the horizontal positions (mean distance to their centroid).
double circle_radius(const std::vector<Vec3>& pts) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  double r = 0.0;
  for (const Vec3& p : pts) r += (p - c).head<2>().norm();
  return r / static_cast<double>(pts.size());
}

// Flies a constant command for t_settle, then records one full circle; returns its radius.
double steady_turn_radius(const FixedWingParams& prm, double bank_cmd, double v, double& phi) {
  FixedWingState s;
  s.airspeed = v;
  const FixedWingCommand cmd{v, bank_cmd, 0.0};
  const double dt = 0.005;
  for (int i = 0; i < 4000; ++i) fixed_wing_step(prm, s, cmd, Vec3::Zero(), dt);
  phi = s.phi;
  const double period = 2.0 * std::numbers::pi * v / (prm.g * std::tan(std::abs(s.phi)));
  std::vector<Vec3> pts;
  const int n = static_cast<int>(period / dt);
  for (int i = 0; i < n; ++i) {
    fixed_wing_step(prm, s, cmd, Vec3::Zero(), dt);
    pts.push_back(s.p);
  }
  return circle_radius(pts);
}

}  // namespace

// A coordinated turn at constant bank flies a circle of radius V^2 / (g tan phi).
TEST(FixedWing, SteadyTurnRadius) {
  const FixedWingParams prm;
  for (const double v : {12.0, 16.0}) {
    for (const double bank : {0.2, 0.4, -0.5}) {
      double phi = 0.0;
      const double r = steady_turn_radius(prm, bank, v, phi);
      const double expect = fixed_wing_turn_radius(v, bank, prm.g);
      EXPECT_NEAR(phi, bank, 1e-6);
      EXPECT_NEAR(r, expect, 1e-3 * expect) << "V " << v << " bank " << bank;
    }
  }
  // 16 m/s at 0.4 rad: 61.72 m.
  EXPECT_NEAR(fixed_wing_turn_radius(16.0, 0.4, 9.81), 61.72, 0.01);
}

// A bank command beyond the limit settles at bank_max and the tightest circle.
TEST(FixedWing, BankLimit) {
  const FixedWingParams prm;
  double phi = 0.0;
  const double r = steady_turn_radius(prm, 1.2, 16.0, phi);
  EXPECT_NEAR(phi, prm.bank_max, 1e-6);
  const double r_min = fixed_wing_turn_radius(16.0, prm.bank_max, prm.g);
  EXPECT_NEAR(r, r_min, 1e-3 * r_min);
  EXPECT_NEAR(r_min, 37.3, 0.1);
}

// Ground velocity = air velocity + wind; airspeed and climb follow first-order responses.
TEST(FixedWing, WindAndFirstOrderResponses) {
  const FixedWingParams prm;
  FixedWingState s;
  s.airspeed = 12.0;
  const Vec3 wind(-4.0, 3.0, 0.0);
  const double dt = 0.01;
  // Airspeed step 12 -> 16: 63 % after tau_airspeed.
  const int n_tau = static_cast<int>(std::lround(prm.tau_airspeed / dt));
  for (int i = 0; i < n_tau; ++i) fixed_wing_step(prm, s, {16.0, 0.0, 0.0}, wind, dt);
  EXPECT_NEAR(s.airspeed, 16.0 - 4.0 * std::exp(-1.0), 1e-6);
  // Level, straight: ground track = air track + wind.
  for (int i = 0; i < 2000; ++i) fixed_wing_step(prm, s, {16.0, 0.0, 0.0}, wind, dt);
  const Vec3 p0 = s.p;
  for (int i = 0; i < 1000; ++i) fixed_wing_step(prm, s, {16.0, 0.0, 0.0}, wind, dt);
  EXPECT_NEAR((s.p - p0).x(), (16.0 - 4.0) * 10.0, 1e-3);
  EXPECT_NEAR((s.p - p0).y(), 3.0 * 10.0, 1e-6);
  EXPECT_NEAR(fixed_wing_ground_velocity(s, wind).x(), 12.0, 1e-4);
  // Climb-rate command 2 m/s: h' -> 2 m/s.
  for (int i = 0; i < 1000; ++i) fixed_wing_step(prm, s, {16.0, 0.0, 2.0}, wind, dt);
  EXPECT_NEAR(-fixed_wing_air_velocity(s).z(), 2.0, 1e-3);
  // Beyond gamma_max the climb is limited: V sin(gamma_max).
  for (int i = 0; i < 1000; ++i) fixed_wing_step(prm, s, {16.0, 0.0, 10.0}, wind, dt);
  EXPECT_NEAR(-fixed_wing_air_velocity(s).z(), 16.0 * std::sin(prm.gamma_max), 1e-3);
}

// From 60 m to the right of a straight leg, heading along it, the L1 follower converges to the
// leg with little overshoot.
TEST(FixedWing, L1ConvergesToStraightLeg) {
  const FixedWingParams prm;
  const FixedWingAutopilotParams ap;
  FlightPattern pat;
  pat.count = 1;
  pat.legs[0] = {Vec3(0, 0, 0), Vec3(5000, 0, 0), 40.0, 16.0};
  for (const double offset : {60.0, -25.0}) {
    FixedWingState s;
    s.p = Vec3(0.0, offset, -40.0);
    FixedWingAutopilotState st;
    const double dt = 0.01;
    double overshoot = 0.0;
    for (int i = 0; i < 6000; ++i) {
      const FixedWingNavEstimate nav{s.p, fixed_wing_ground_velocity(s, Vec3::Zero())};
      const FixedWingCommand cmd = fixed_wing_autopilot(ap, pat, st, nav);
      fixed_wing_step(prm, s, cmd, Vec3::Zero(), dt);
      const double e = leg_errors(pat.legs[0], s.p).cross_track;
      overshoot = std::max(overshoot, -e * (offset > 0 ? 1.0 : -1.0));
    }
    const double e = leg_errors(pat.legs[0], s.p).cross_track;
    EXPECT_LT(std::abs(e), 0.05) << "offset " << offset;
    EXPECT_NEAR(s.chi, 0.0, 1e-3);
    EXPECT_LT(overshoot, 0.1 * std::abs(offset)) << "offset " << offset;
    std::printf("[measured] L1 from %+.0f m: overshoot %.2f m, final cross-track %.1e m\n", offset,
                overshoot, e);
    EXPECT_EQ(st.leg, 0);
  }
}

// The rectangle of Figure 8.13: the landing leg at 10 m and 12 m/s, the rest at 40 m and
// 16 m/s, legs flown in order, small cross-track errors mid-leg.
TEST(FixedWing, PatternAltitudesAndSpeeds) {
  const FixedWingParams prm;
  const FixedWingAutopilotParams ap;
  RectanglePatternSpec spec;
  spec.landing_start = Vec3(100, -50, 0);
  spec.landing_heading = 0.3;
  const FlightPattern pat = rectangular_pattern(spec);
  ASSERT_EQ(pat.count, 4);
  const LegEnds le = landing_leg(pat);
  EXPECT_NEAR((le.end - le.start).head<2>().norm(), spec.length, 1e-9);
  EXPECT_NEAR(std::atan2(le.end.y() - le.start.y(), le.end.x() - le.start.x()), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(le.start.z(), -10.0);

  FixedWingState s;
  s.p = pat.legs[2].start + Vec3(0, 0, -40);  // start on the far long leg
  s.chi = 0.3 + std::numbers::pi;
  FixedWingAutopilotState st{2};
  const double dt = 0.01;
  int visits[4] = {0, 0, 0, 0};
  double cross_max[4] = {0, 0, 0, 0};
  int last_leg = st.leg;
  for (int i = 0; i < 40000; ++i) {
    const FixedWingNavEstimate nav{s.p, fixed_wing_ground_velocity(s, Vec3::Zero())};
    const FixedWingCommand cmd = fixed_wing_autopilot(ap, pat, st, nav);
    if (st.leg != last_leg) {
      EXPECT_EQ(st.leg, (last_leg + 1) % 4);
      last_leg = st.leg;
    }
    fixed_wing_step(prm, s, cmd, Vec3::Zero(), dt);
    const FlightLeg& leg = pat.legs[static_cast<std::size_t>(st.leg)];
    const LegErrors e = leg_errors(leg, s.p);
    // Mid-leg (the middle fifth) the airspeed is settled, and on the long legs the altitude (the
    // 30 m climb after the landing leg takes about 160 m of the 200 m short leg).
    if (i > 3000 && std::abs(e.along_track / e.length - 0.5) < 0.1) {
      ++visits[st.leg];
      if (st.leg % 2 == 0) {
        EXPECT_NEAR(-s.p.z(), leg.altitude, 0.3) << "leg " << st.leg;
      }
      EXPECT_NEAR(s.airspeed, leg.airspeed, 0.05) << "leg " << st.leg;
      cross_max[st.leg] = std::max(cross_max[st.leg], std::abs(e.cross_track));
    }
  }
  for (int k = 0; k < 4; ++k) {
    EXPECT_GT(visits[k], 0) << "leg " << k;
    // Long legs settle on the line; the 200 m short legs are still converging after the turn.
    EXPECT_LT(cross_max[k], k % 2 == 0 ? 0.5 : 6.0) << "leg " << k;
  }
}

// The autopilot navigates on the estimate it is given: a 3 m East error in the code-GPS
// estimate moves the true path 3 m West of the leg (Figure 8.15's wandering path).
TEST(FixedWing, NavigatesOnTheEstimateNotTheTruth) {
  const FixedWingParams prm;
  const FixedWingAutopilotParams ap;
  FlightPattern pat;
  pat.count = 1;
  pat.legs[0] = {Vec3(0, 0, 0), Vec3(5000, 0, 0), 40.0, 16.0};
  FixedWingState s;
  s.p = Vec3(0, 0, -40);
  FixedWingAutopilotState st;
  const Vec3 gps_error(0.0, 3.0, 0.0);
  for (int i = 0; i < 6000; ++i) {
    const FixedWingNavEstimate nav{s.p + gps_error, fixed_wing_ground_velocity(s, Vec3::Zero())};
    fixed_wing_step(prm, s, fixed_wing_autopilot(ap, pat, st, nav), Vec3::Zero(), 0.01);
  }
  EXPECT_NEAR(leg_errors(pat.legs[0], s.p).cross_track, -3.0, 0.05);
}
