// The Chapter 8 coordinator's along-track plan in headwinds (issue 14.1), tick by tick: a gust
// does not trigger the start, the reference never steps and the command never exceeds v_max at
// any ground speed of the fixed-wing (down to and below v_rel), and below the floor speed the net
// is held at r_c. A kinematic net centroid follows the mission velocity (8.9).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "slung/control/recovery_coordinator.hpp"

using namespace slung;

namespace {

NetRecoveryParams params(double v_f_tau = 2.0) {
  NetRecoveryParams p;
  p.runway.origin = Vec3(0, 0, -10);
  p.runway.heading = 0.7;  // any heading: the coordinator works in {p}
  p.runway.r_c = 40.0;
  p.coordinator_dt = 0.1;
  p.v_f_tau = v_f_tau;
  p.along_gain = 0.0;  // the open-loop profile: only the plan shapes the command
  return p;
}

struct Pass {
  double step_max = 0.0;   // m, largest |x_ref(k+1) - x_ref(k)|
  double speed_max = 0.0;  // m/s, largest |mission velocity along the runway|
  double t_start = -1.0;   // s, when start began
  double tti_start = 0.0;  // s, the true time to impact then
  double x_net_at_impact = 0.0;
  double plan_miss = 0.0;  // m, the started profile's position at the true impact time - r_c
  bool held = false;       // the plan at the start was the hold at r_c
};

// The fixed-wing at ground speed v_g (plus `gust(t)` along the runway) from 300 m before r_c;
// the net a kinematic point that follows the mission velocity with a 0.3 s lag.
template <class Gust>
Pass fly(const NetRecoveryParams& p, double v_g, Gust gust, double t_end = 120.0) {
  CoordinatorState s;
  const Vec3 net0 = runway_to_ned(p.runway, Vec3(0, 0, 0));
  coordinator_init(p, s, net0);
  const Mat3 R = runway_rotation(p.runway);
  double x_f = -300.0 + p.runway.r_c, x_net = 0.0, v_net = 0.0, x_ref_prev = s.x_ref;
  Pass r;
  const double dt = 0.1;
  for (int k = 0; k * dt < t_end && x_f < p.runway.r_c; ++k) {
    const double t = k * dt;
    const double v = v_g + gust(t);
    CoordinatorInput in;
    in.t = t;
    in.fw_valid = true;
    in.fw_p = runway_to_ned(p.runway, Vec3(x_f, 0, 0));
    in.fw_v = R * Vec3(v, 0, 0);
    // The multirotors 2.5 m either side of the net, 3 m above (its offset is then p_offset).
    const Vec3 c = runway_to_ned(p.runway, Vec3(x_net, 0, 0));
    in.p1 = c + R * Vec3(0, -2.5, 0);
    in.p2 = c + R * Vec3(0, 2.5, 0);
    ControlOutput out;
    const RecoveryMode before = s.sup.mode;
    coordinator_step(p, s, in, dt, true, out);
    if (before != RecoveryMode::kStart && s.sup.mode == RecoveryMode::kStart) {
      r.t_start = t;
      r.tti_start = (p.runway.r_c - x_f) / v_g;
      r.held = s.hold_rc;
      r.plan_miss = along_track_position(s.plan, r.tti_start) - p.runway.r_c;
    }
    r.step_max = std::max(r.step_max, std::abs(s.x_ref - x_ref_prev));
    x_ref_prev = s.x_ref;
    r.speed_max = std::max(r.speed_max, std::abs((R.transpose() * s.mission.v).x()));
    // The net: first-order response to the along-track mission velocity.
    const double v_cmd = (R.transpose() * s.mission.v).x();
    for (int i = 0; i < 10; ++i) {
      v_net += 0.01 * (v_cmd - v_net) / 0.3;
      x_net += 0.01 * v_net;
    }
    x_f += v * dt;
  }
  r.x_net_at_impact = x_net;
  return r;
}

}  // namespace

// A gust that doubles the fixed-wing's measured speed for one coordinator tick halves the
// predicted time to impact. Through the low-pass (v_f_tau 2 s: 1/21 of the spike) it does not
// start the profile early; without it (v_f_tau 0) the start fires on that tick, seconds early.
TEST(Coordinator, AOneTickGustDoesNotTriggerTheStart) {
  const double v_g = 10.0;
  const auto spike_at = [](double t0) {
    return [t0](double t) { return std::abs(t - t0) < 0.05 ? 10.0 : 0.0; };
  };
  const Pass calm = fly(params(), v_g, [](double) { return 0.0; });
  ASSERT_GT(calm.t_start, 0.0);
  // The spike 2 s before the calm start: the predicted time to impact is then the plan's
  // duration + 2 s, and with the spike half that.
  const double t0 = std::round((calm.t_start - 2.0) * 10.0) / 10.0;
  const Pass filtered = fly(params(), v_g, spike_at(t0));
  const Pass raw = fly(params(0.0), v_g, spike_at(t0));
  EXPECT_NEAR(filtered.t_start, calm.t_start, 0.15);
  EXPECT_NEAR(raw.t_start, t0, 1e-9);
  std::printf(
      "[measured] start: calm %.1f s, one-tick gust at %.1f s: filtered %.1f s, raw %.1f s\n",
      calm.t_start, t0, filtered.t_start, raw.t_start);
}

namespace {

void check_pass(double pull, double v_g, double amp) {
  NetRecoveryParams p = params();
  p.along_gain = pull;
  const AlongTrackParams& a = p.along;
  const double R = p.runway.r_c;
  const double longest = std::max(R / a.v_floor + a.v_floor / (2 * a.a_max),
                                  1.5 * ((R - 6.0) / 3.0 + 0.5 + std::log(6.0 / 0.25) / 0.5));
  const Pass r =
      fly(p, v_g, [amp](double t) { return amp * std::sin(0.9 * t) * std::sin(0.23 * t); });
  const std::string at = "v_g " + std::to_string(v_g) + " gust " + std::to_string(amp) + " pull " +
                         std::to_string(pull);
  ASSERT_GT(r.t_start, 0.0) << at;
  EXPECT_LE(r.step_max, a.v_max * p.coordinator_dt + 1e-9) << at;
  EXPECT_LE(r.speed_max, a.v_max + 1e-9) << at;
  // (The prediction sees the gusty speed, up to amp above the mean the truth here uses.)
  EXPECT_LE(r.tti_start, longest * (v_g + amp) / v_g + 0.2) << at;
  if (v_g - a.v_rel < a.v_floor - 0.3) {
    EXPECT_TRUE(r.held) << at;
    EXPECT_NEAR(r.x_net_at_impact, R, 0.5) << at;
  }
  if (v_g - a.v_rel > a.v_floor + 0.3) {
    EXPECT_FALSE(r.held) << at;
  }
  std::printf(
      "[measured] v_g %.1f gust %.1f pull %.1f: start %.1f s before impact, step %.3f m, "
      "speed %.2f m/s, net at %.2f m%s\n",
      v_g, amp, pull, r.tti_start, r.step_max, r.speed_max, r.x_net_at_impact,
      r.held ? " (held at r_c)" : "");
}

}  // namespace

// At every ground speed, from a tailwind's 16 m/s down to v_rel and below (a headwind the
// landing airspeed can hardly beat), with a gusty speed: the reference moves at most v_max per
// second (one coordinator tick: v_max * 0.1 s), the command stays within v_max, the start comes
// no earlier than the longest plan needs (the floor speed's R / v_floor + v_floor / (2 a), or 1.5
// times the hold's travel: 3 m/s, then the 0.5 1/s approach to within 0.25 m), and below the
// floor the net is held at r_c, where the fixed-wing meets it. With
// the optional pull (along_gain) too, which the clamp keeps within v_max.
TEST(Coordinator, ReferenceNeverStepsOrExceedsVmaxAtAnyGroundSpeed) {
  for (const double pull : {0.0, 0.5})
    for (const double v_g : {16.0, 12.0, 9.0, 7.0, 5.6, 5.4, 5.0, 4.5, 4.0, 3.5})
      for (const double amp : {0.0, 1.5}) check_pass(pull, v_g, amp);
}

// Figure 8.8: the start sets the net moving so that it is at r_c when the fixed-wing arrives.
// The start test fires on a coordinator tick, up to one tick after the planned start, so the
// profile is re-timed there to the time left: at a constant ground speed (the prediction then
// exact) the started profile reaches r_c at the fixed-wing's arrival wherever the net's cruise
// speed v_g - v_rel is below v_max; started as planned it would arrive up to a tick late. Where
// the plan is already at v_max (v_g >= v_rel + v_max = 12 m/s) a late start cannot be made up:
// the net is then at most v_max * one tick short of r_c.
TEST(Coordinator, TheStartTimesTheProfileToTheFixedWingsArrival) {
  const NetRecoveryParams p = params();
  for (const double v_g : {16.0, 14.3, 12.0, 10.7, 9.0, 7.0, 6.1}) {
    const Pass r = fly(p, v_g, [](double) { return 0.0; });
    ASSERT_GT(r.t_start, 0.0) << v_g;
    ASSERT_FALSE(r.held) << v_g;
    if (v_g - p.along.v_rel < p.along.v_max) {
      EXPECT_NEAR(r.plan_miss, 0.0, 1e-6) << "v_g " << v_g;
    } else {
      EXPECT_LE(r.plan_miss, 1e-9) << "v_g " << v_g;
      EXPECT_GE(r.plan_miss, -p.along.v_max * p.coordinator_dt - 1e-9) << "v_g " << v_g;
    }
    std::printf("[measured] v_g %.1f: start %.2f s before impact, profile at r_c %+.2e m\n", v_g,
                r.tti_start, r.plan_miss);
  }
}
