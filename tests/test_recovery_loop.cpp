// The Chapter 8 building blocks composed: the fixed-wing flies the landing leg on a wandering
// code-GPS estimate in a headwind; a kinematic net centroid (first-order velocity response)
// follows the mission velocity (8.9) from the supervisor, the tracking generator and the
// along-track profile at 10 Hz; the catch geometry decides. Also checks that the per-step
// functions do not allocate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "slung/control/supervisor.hpp"
#include "slung/dynamics/fixed_wing.hpp"
#include "slung/dynamics/net_catch.hpp"

using namespace slung;

namespace {

struct LoopResult {
  CatchResult hit;
  double x_net_at_hit = 0.0;  // along-track, {p}
  double rel_speed = 0.0;     // fixed-wing minus net along-track speed at the hit
  double t_high_gain = -1.0;  // s, when start fired
  double t_hit = -1.0;
  RecoveryMode final_mode = RecoveryMode::kStandby;
  AlongTrackPlan plan;
};

LoopResult fly_pass(double gps_amplitude, double offset, double r_c) {
  RectanglePatternSpec spec;
  spec.landing_heading = 0.3;
  const FlightPattern pat = rectangular_pattern(spec);
  const LegEnds leg = landing_leg(pat);
  const VirtualRunway rw = runway_along_leg(leg.start, leg.end, 0.6, r_c, 150.0, {20.0, 8.0});
  const Vec3 ahead(std::cos(0.3), std::sin(0.3), 0.0), right(-ahead.y(), ahead.x(), 0.0);
  const Vec3 wind = -3.5 * ahead;  // flying against the wind

  const FixedWingParams fwp;
  const FixedWingAutopilotParams app;
  FixedWingState fw;
  // 200 m before the recovery point (about 24 s before impact), offset to the right.
  fw.p = runway_recovery_point(rw) - 200.0 * ahead + offset * right;
  fw.chi = 0.3;
  fw.airspeed = 12.0;
  FixedWingAutopilotState aps;

  const AlongTrackParams atp{4.0, 3.0, 8.0};
  SupervisorState sup;
  TrackingState gen;
  AlongTrackState along;
  AlongTrackPlan plan;
  Vec3 p_bar = rw.origin, v_net = Vec3::Zero();
  gen.x = cross_track(runway_from_ned(rw, p_bar));
  MissionSetpoint sp;

  LoopResult res;
  const double dt = 0.01;
  NetRectangle net_prev{p_bar, right, Vec3::UnitZ(), 5.0, 3.0};
  Vec3 fw_prev = fw.p;
  for (int k = 0; k < 12000; ++k) {
    const double t = k * dt;
    // Code-GPS estimate: slowly wandering error (Figure 8.15).
    const Vec3 gps_err = gps_amplitude * Vec3(std::sin(0.21 * t), std::cos(0.37 * t + 1.0), 0.0);
    const FixedWingNavEstimate nav{fw.p + gps_err, fixed_wing_ground_velocity(fw, wind)};
    fixed_wing_step(fwp, fw, fixed_wing_autopilot(app, pat, aps, nav), wind, dt);

    if (k % 10 == 0) {
      // Coordinator at 10 Hz on the fixed-wing's RTK (true) position and velocity.
      const Vec3 v_f = fixed_wing_ground_velocity(fw, wind);
      const ImpactPrediction ip = predict_impact(rw, fw.p, v_f);
      const Vec3 p_net_p = runway_from_ned(rw, p_bar);
      if (!along.active) plan = plan_along_track(atp, ip.v_along, rw.r_c, p_net_p.x());
      SupervisorInput in;
      in.t = t;
      in.time_to_impact = ip.time_to_impact;
      in.approaching = ip.approaching;
      in.start_lead = plan.duration;
      in.catch_detected = res.hit.outcome == CatchOutcome::kCatch;
      in.miss_detected = res.hit.outcome == CatchOutcome::kMiss;
      const SupervisorOutput out = supervisor_step(SupervisorParams{}, sup, in);
      if (out.start_along_track) {
        plan = along_track_retime(atp, plan, ip.time_to_impact);
        along = {true, 0.0};
        res.t_high_gain = t;
        res.plan = plan;
      }
      const Vec3 fw_p = runway_from_ned(rw, fw.p), fw_v = runway_vector_from_ned(rw, v_f);
      const bool track = out.mode == RecoveryMode::kApproach || out.mode == RecoveryMode::kStart;
      const TrackingInput tin{track ? cross_track(fw_p) : Vec2::Zero(),
                              track ? cross_track(fw_v) : Vec2::Zero()};
      const TrackingGeneratorParams tp = tuning_profile(out.gain);
      tracking_update(tp, rw.fence, gen, tin, 0.1);
      const Vec2 v_cross = net_cross_track_velocity(gen, cross_track(p_net_p), tp.k_p);
      sp = mission_setpoint(rw, along_track_setpoint(plan, along), v_cross, gen.a);
      along_track_step(along, 0.1);
      res.final_mode = out.mode;
    }
    // Net centroid: the formation tracks the mission velocity with its acceleration feed-forward
    // and a first-order error response (tau 0.3 s).
    v_net += dt * (sp.a + (sp.v - v_net) / 0.3);
    p_bar += dt * v_net;
    const NetRectangle net{p_bar, right, Vec3::UnitZ(), 5.0, 3.0};
    if (res.hit.outcome == CatchOutcome::kNone) {
      const CatchResult c = detect_net_crossing(net_prev, net, fw_prev, fw.p);
      if (c.outcome != CatchOutcome::kNone) {
        res.hit = c;
        res.t_hit = t;
        res.x_net_at_hit = runway_from_ned(rw, c.point_n).x();
        res.rel_speed =
            runway_vector_from_ned(rw, fixed_wing_ground_velocity(fw, wind) - v_net).x();
      }
    }
    net_prev = net;
    fw_prev = fw.p;
  }
  return res;
}

}  // namespace

TEST(RecoveryLoop, KinematicNetCatchesAtTheRecoveryPoint) {
  // r_c 20 m: profile T = 20/4.5 + 4.5/6 = 5.2 s (the thesis' 3-5 s); r_c 60 m: T = 14.1 s,
  // longer than t_approach.
  for (const double r_c : {20.0, 60.0}) {
    for (const double amp : {0.0, 4.0}) {
      for (const double offset : {0.0, 6.0}) {
        const LoopResult r = fly_pass(amp, offset, r_c);
        ASSERT_EQ(r.hit.outcome, CatchOutcome::kCatch) << "gps " << amp << " offset " << offset;
        EXPECT_GT(r.hit.edge_distance, 1.0) << "hit " << r.hit.hit.transpose();
        EXPECT_LT(std::abs(r.hit.hit.x()), 0.5);
        EXPECT_NEAR(r.x_net_at_hit, r_c, 0.5);
        EXPECT_NEAR(r.rel_speed, 4.0, 0.5);
        EXPECT_TRUE(r.plan.feasible);
        printf(
            "LOOP rc %.0f amp %.0f off %.0f: edge %.3f hit (%.3f,%.3f) x %.3f rel %.3f dt %.3f T "
            "%.3f\n",
            r_c, amp, offset, r.hit.edge_distance, r.hit.hit.x(), r.hit.hit.y(), r.x_net_at_hit,
            r.rel_speed, r.t_hit - r.t_high_gain, r.plan.duration);
        EXPECT_NEAR(r.t_hit - r.t_high_gain, r.plan.duration, 0.15);
        EXPECT_EQ(r.final_mode, RecoveryMode::kReturn);
        std::printf(
            "[measured] loop r_c %2.0f m, gps %.0f m, offset %.0f m: hit y %+.3f m, edge %.2f m, "
            "net at %.2f m, relative speed %.2f m/s\n",
            r_c, amp, offset, r.hit.hit.x(), r.hit.edge_distance, r.x_net_at_hit, r.rel_speed);
      }
    }
  }
}

// The per-step functions do not allocate (Eigen's malloc guard; all types are fixed-size).
TEST(RecoveryLoop, StepFunctionsDoNotAllocate) {
  const FlightPattern pat = rectangular_pattern({});
  FixedWingState fw;
  FixedWingAutopilotState aps;
  VirtualRunway rw;
  TrackingState gen;
  SupervisorState sup;
  FailsafeState fs;
  std::array<VehicleHealth, kNetVehicles> h{};
  const NetRectangle net = net_from_top_corners(Vec3(0, -2.5, -13), Vec3(0, 2.5, -13));
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 100; ++k) {
    const FixedWingNavEstimate nav{fw.p, fixed_wing_ground_velocity(fw, Vec3::Zero())};
    fixed_wing_step({}, fw, fixed_wing_autopilot({}, pat, aps, nav), Vec3::Zero(), 0.01);
    const ImpactPrediction ip = predict_impact(rw, fw.p, nav.v_ground);
    const AlongTrackPlan plan = plan_along_track({}, ip.v_along, rw.r_c, 0.0);
    tracking_update(tuning_profile(GainProfile::kNormal), rw.fence, gen,
                    {cross_track(runway_from_ned(rw, fw.p)), Vec2::Zero()}, 0.1);
    supervisor_step({}, sup, {k * 0.1, ip.time_to_impact, ip.approaching, plan.duration});
    failsafe_update({}, fs, k * 0.1, h);
    detect_net_crossing(net, fw.p, fw.p + Vec3(1, 0, 0));
  }
  Eigen::internal::set_is_malloc_allowed(true);
  SUCCEED();
}
