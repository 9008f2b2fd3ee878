// Supervisor (Sections 8.2.1, 8.3.4) and failsafes (Section 8.4.6).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "slung/control/supervisor.hpp"

using namespace slung;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A scripted pass: the fixed-wing approaches at 12 m/s; time to impact counts down from tti0.
struct Driver {
  SupervisorParams p;
  SupervisorState s;
  double t = 0.0;
  SupervisorOutput step(double tti, bool approaching = true, bool caught = false,
                        bool missed = false, AbortReason abort = AbortReason::kNone) {
    SupervisorInput in;
    in.t = t;
    in.time_to_impact = tti;
    in.approaching = approaching;
    in.start_lead = 4.5;
    in.catch_detected = caught;
    in.miss_detected = missed;
    in.abort = abort;
    const SupervisorOutput out = supervisor_step(p, s, in);
    t += 0.1;
    return out;
  }
  // Counts time to impact down from tti0 until the mode changes; returns the output then.
  SupervisorOutput run_until_change(double tti0) {
    for (double tti = tti0; tti > -10.0; tti -= 0.1) {
      const SupervisorOutput out = step(tti);
      if (out.changed) return out;
    }
    return {};
  }
};

// Brings a fresh driver into mode m.
Driver driver_in(RecoveryMode m) {
  Driver d;
  if (m == RecoveryMode::kStandby) return d;
  d.run_until_change(15.0);  // -> approach
  if (m == RecoveryMode::kApproach) return d;
  d.run_until_change(9.0);  // -> start
  if (m == RecoveryMode::kStart) return d;
  if (m == RecoveryMode::kCatch || m == RecoveryMode::kReturn) {
    d.step(0.0, true, true);
    if (m == RecoveryMode::kReturn) {
      for (int i = 0; i < 40; ++i) d.step(kInf, false);
    }
    return d;
  }
  d.step(0.0, true, false, true);  // miss -> retry
  return d;
}

}  // namespace

// Standby -> approach (10 s before impact, normal gain) -> start (at the profile duration, high
// gain, along-track profile started) -> catch -> return (after catch_hold).
TEST(Supervisor, NominalSequence) {
  Driver d;
  SupervisorOutput out = d.step(30.0);
  EXPECT_EQ(out.mode, RecoveryMode::kStandby);
  EXPECT_EQ(out.gain, GainProfile::kCruise);
  // Not approaching (e.g. on the far leg): no approach even with a small time to impact.
  EXPECT_FALSE(d.step(5.0, false).changed);
  out = d.run_until_change(15.0);
  EXPECT_EQ(out.mode, RecoveryMode::kApproach);
  EXPECT_EQ(out.event.from, RecoveryMode::kStandby);
  EXPECT_EQ(out.gain, GainProfile::kNormal);
  EXPECT_STREQ(out.event.reason, "time to impact below t_approach");
  EXPECT_FALSE(out.start_along_track);
  out = d.run_until_change(9.95);
  EXPECT_EQ(out.mode, RecoveryMode::kStart);
  EXPECT_TRUE(out.start_along_track);
  EXPECT_EQ(out.gain, GainProfile::kHighGain);
  EXPECT_EQ(d.s.passes, 1);
  // The start fires at the first tick with time to impact <= start_lead (4.5 s).
  out = d.step(0.3, true, true);
  EXPECT_EQ(out.mode, RecoveryMode::kCatch);
  EXPECT_EQ(out.gain, GainProfile::kHighGain);
  const double t_catch = out.event.t;
  for (int i = 0; i < 100 && out.mode == RecoveryMode::kCatch; ++i) out = d.step(kInf, false);
  EXPECT_EQ(out.mode, RecoveryMode::kReturn);
  EXPECT_NEAR(out.event.t - t_catch, d.p.catch_hold, 0.1 + 1e-9);
  EXPECT_EQ(out.gain, GainProfile::kCruise);
  EXPECT_FALSE(out.release_net);
  // Return is final (until the pilot takes over).
  EXPECT_FALSE(d.step(5.0).changed);
}

// The exact approach and start instants.
TEST(Supervisor, TransitionThresholds) {
  Driver d;
  EXPECT_FALSE(d.step(10.01).changed);
  EXPECT_EQ(d.step(10.0).mode, RecoveryMode::kApproach);
  EXPECT_FALSE(d.step(4.51).changed);
  EXPECT_EQ(d.step(4.5).mode, RecoveryMode::kStart);
  // Without a profile duration, t_start (4 s) is the lead.
  SupervisorState s;
  s.mode = RecoveryMode::kApproach;
  SupervisorInput in;
  in.approaching = true;
  in.time_to_impact = 4.2;
  EXPECT_FALSE(supervisor_step(SupervisorParams{}, s, in).changed);
  in.time_to_impact = 4.0;
  EXPECT_EQ(supervisor_step(SupervisorParams{}, s, in).mode, RecoveryMode::kStart);
  // A profile longer than t_approach: approach starts approach_min before it.
  SupervisorState s2;
  in.start_lead = 9.0;
  in.time_to_impact = 12.01;
  EXPECT_FALSE(supervisor_step(SupervisorParams{}, s2, in).changed);
  in.time_to_impact = 12.0;
  EXPECT_EQ(supervisor_step(SupervisorParams{}, s2, in).mode, RecoveryMode::kApproach);
  in.time_to_impact = 9.01;
  EXPECT_FALSE(supervisor_step(SupervisorParams{}, s2, in).changed);
  in.time_to_impact = 9.0;
  EXPECT_EQ(supervisor_step(SupervisorParams{}, s2, in).mode, RecoveryMode::kStart);
}

// Approach falls back to standby when the fixed-wing leaves the gate.
TEST(Supervisor, ApproachBackToStandby) {
  Driver d = driver_in(RecoveryMode::kApproach);
  const SupervisorOutput out = d.step(kInf, false);
  EXPECT_EQ(out.mode, RecoveryMode::kStandby);
  EXPECT_STREQ(out.event.reason, "fixed-wing left the approach gate");
}

// A miss (flag), then retry: held while the fixed-wing is still on the runway and for
// retry_min, back to standby when it has gone, and the next pass is caught.
TEST(Supervisor, RetryAfterMiss) {
  Driver d = driver_in(RecoveryMode::kStart);
  SupervisorOutput out = d.step(-0.2, true, false, true);
  EXPECT_EQ(out.mode, RecoveryMode::kRetry);
  EXPECT_STREQ(out.event.reason, "miss detected");
  EXPECT_EQ(out.gain, GainProfile::kCruise);
  EXPECT_EQ(d.s.misses, 1);
  const double t_miss = out.event.t;
  // Still flying down the runway past r_c: no standby yet.
  for (int i = 0; i < 100; ++i) ASSERT_FALSE(d.step(-0.3 - 0.1 * i).changed);
  // Gone (turning on the pattern): standby once retry_min has passed (it has).
  out = d.step(kInf, false);
  EXPECT_EQ(out.mode, RecoveryMode::kStandby);
  EXPECT_STREQ(out.event.reason, "ready for the next pass");
  EXPECT_GE(out.event.t - t_miss, d.p.retry_min);
  // Next pass.
  EXPECT_EQ(d.run_until_change(12.0).mode, RecoveryMode::kApproach);
  EXPECT_EQ(d.run_until_change(9.0).mode, RecoveryMode::kStart);
  EXPECT_EQ(d.step(0.0, true, true).mode, RecoveryMode::kCatch);
  EXPECT_EQ(d.s.passes, 2);
  EXPECT_EQ(d.s.misses, 1);
}

// Retry waits retry_min even if the fixed-wing leaves at once.
TEST(Supervisor, RetryWaitsRetryMin) {
  Driver d = driver_in(RecoveryMode::kRetry);
  const double t0 = d.s.t_entered;
  SupervisorOutput out;
  while (!(out = d.step(kInf, false)).changed) ASSERT_LT(d.t - t0, 20.0);
  EXPECT_EQ(out.mode, RecoveryMode::kStandby);
  EXPECT_NEAR(out.event.t - t0, d.p.retry_min, 0.1 + 1e-9);
}

// Past the predicted impact by miss_grace without a catch (no flag): a miss.
TEST(Supervisor, PassedWithoutCatchIsMiss) {
  Driver d = driver_in(RecoveryMode::kStart);
  EXPECT_FALSE(d.step(-0.99).changed);
  const SupervisorOutput out = d.step(-1.01);
  EXPECT_EQ(out.mode, RecoveryMode::kRetry);
  EXPECT_STREQ(out.event.reason, "fixed-wing passed without a catch");
}

// Abort from every mode with every reason: latched, net released, reason named.
TEST(Supervisor, AbortFromEveryMode) {
  const RecoveryMode modes[] = {RecoveryMode::kStandby, RecoveryMode::kApproach,
                                RecoveryMode::kStart,   RecoveryMode::kCatch,
                                RecoveryMode::kReturn,  RecoveryMode::kRetry};
  const AbortReason reasons[] = {AbortReason::kPilot, AbortReason::kBattery,
                                 AbortReason::kOverweight, AbortReason::kLink, AbortReason::kRtk};
  const char* names[] = {"pilot", "battery", "overweight", "link", "rtk"};
  for (const RecoveryMode m : modes) {
    for (int r = 0; r < 5; ++r) {
      Driver d = driver_in(m);
      ASSERT_EQ(d.s.mode, m) << recovery_mode_name(m);
      SupervisorOutput out = d.step(3.0, true, false, false, reasons[r]);
      EXPECT_EQ(out.mode, RecoveryMode::kAbort) << recovery_mode_name(m);
      EXPECT_TRUE(out.changed);
      EXPECT_EQ(out.event.from, m);
      EXPECT_EQ(out.event.abort, reasons[r]);
      EXPECT_STREQ(out.event.reason, names[r]);
      EXPECT_STREQ(abort_reason_name(reasons[r]), names[r]);
      EXPECT_TRUE(out.release_net);
      // Latched: no way out, no second event.
      out = d.step(8.0, true, true);
      EXPECT_EQ(out.mode, RecoveryMode::kAbort);
      EXPECT_FALSE(out.changed);
      out = d.step(kInf, false);
      EXPECT_EQ(out.mode, RecoveryMode::kAbort);
      EXPECT_EQ(d.s.abort, reasons[r]);
    }
  }
  EXPECT_STREQ(recovery_mode_name(RecoveryMode::kRetry), "retry");
}

// Time to impact from the along-track distance and speed; the gate.
TEST(Supervisor, PredictImpact) {
  VirtualRunway rw;
  rw.origin = Vec3(100, 50, -10);
  rw.heading = std::atan2(1.0, 1.0);  // toward North-East
  rw.r_c = 60.0;
  const Vec3 ahead = Vec3(1, 1, 0).normalized(), right = Vec3(-1, 1, 0).normalized();
  // 120 m before the origin, 2 m to the right, 12 m/s along and 0.5 m/s across.
  const Vec3 p = rw.origin - 120.0 * ahead + 2.0 * right;
  ImpactPrediction ip = predict_impact(rw, p, 12.0 * ahead + 0.5 * right);
  EXPECT_TRUE(ip.approaching);
  EXPECT_NEAR(ip.along_distance, 180.0, 1e-9);
  EXPECT_NEAR(ip.time_to_impact, 15.0, 1e-9);
  // Flying away, or sideways beyond the gate: not approaching.
  ip = predict_impact(rw, p, -12.0 * ahead);
  EXPECT_FALSE(ip.approaching);
  EXPECT_TRUE(std::isinf(ip.time_to_impact));
  EXPECT_FALSE(predict_impact(rw, p, 12.0 * ahead + 4.0 * right).approaching);
  EXPECT_FALSE(predict_impact(rw, p + 60.0 * right, 12.0 * ahead).approaching);
  // Past r_c: negative.
  EXPECT_NEAR(predict_impact(rw, rw.origin + 72.0 * ahead, 12.0 * ahead).time_to_impact, -1.0,
              1e-9);
}

// ---- Failsafes -----------------------------------------------------------------------------

namespace {

struct FailsafeRun {
  FailsafeParams p;
  FailsafeState s;
  double dt = 0.1;  // control period
  // Runs ticks k dt for k = 0.. until t_end; health(t) sets the inputs. Returns the result at
  // the first tick that aborts (or the last).
  template <class H>
  FailsafeResult run(double t_end, H&& health) {
    FailsafeResult r;
    for (int k = 0; k * dt <= t_end; ++k) {
      const double t = k * dt;
      std::array<VehicleHealth, kNetVehicles> h{};
      for (auto& v : h) v.last_link_rx = t;  // messages every tick
      health(t, h);
      r = failsafe_update(p, s, t, h);
      if (r.abort()) return r;
    }
    return r;
  }
};

}  // namespace

// Each failsafe fires after its threshold and not before: the detection latency from the
// (off-grid) onset lies in [threshold, threshold + one control period].
TEST(SupervisorFailsafe, EachTriggersAfterItsThreshold) {
  const double onset = 3.03;
  struct Case {
    AbortReason reason;
    double threshold;
  };
  const Case cases[] = {{AbortReason::kPilot, 0.0},
                        {AbortReason::kBattery, 0.0},
                        {AbortReason::kOverweight, 0.5},
                        {AbortReason::kLink, 0.5},
                        {AbortReason::kRtk, 1.0}};
  for (const Case& c : cases) {
    FailsafeRun fr;
    const FailsafeResult r = fr.run(10.0, [&](double t, auto& h) {
      VehicleHealth& v = h[1];
      switch (c.reason) {
        case AbortReason::kPilot:
          v.pilot_abort = t >= onset;
          break;
        case AbortReason::kBattery:
          v.battery_fraction = t >= onset ? 0.15 : 0.5;
          break;
        case AbortReason::kOverweight:
          v.load = t >= onset ? 1.6 : 0.3;
          break;
        case AbortReason::kLink:
          // Messages every tick until the onset, none after: last at the last tick before it.
          v.last_link_rx = t < onset ? t : std::floor(onset / fr.dt) * fr.dt;
          break;
        case AbortReason::kRtk:
          v.rtk_fix = t < onset;
          break;
        default:
          break;
      }
    });
    ASSERT_EQ(r.reason, c.reason) << abort_reason_name(c.reason);
    EXPECT_EQ(r.vehicle, 1);
    const double latency = r.time - onset;
    // Link: the silence starts at the last message received (3.0 s), not at the onset.
    const double start = c.reason == AbortReason::kLink ? 3.0 : onset;
    EXPECT_GE(r.time - start, c.threshold) << r.name();
    EXPECT_LE(r.time - start, c.threshold + fr.dt + 1e-9) << r.name();
    EXPECT_LE(latency, c.threshold + fr.dt + 1e-9);
    EXPECT_STREQ(r.name(), abort_reason_name(c.reason));
  }
}

// Below the thresholds nothing fires: an impact peak of 2.5 kg for 0.45 s, exactly 1.5 kg, a
// 0.9 s RTK dropout, a 0.45 s link silence, a battery at its bound.
TEST(SupervisorFailsafe, NothingBelowThresholds) {
  FailsafeRun fr;
  const FailsafeResult r = fr.run(20.0, [&](double t, auto& h) {
    h[0].load = (t > 2.02 && t < 2.47) ? 2.5 : 1.5;
    h[1].load = (t > 5.0 && t < 5.5) ? 1.6 : 0.85;  // exactly 0.5 s: not "more than"
    h[0].rtk_fix = !(t > 6.05 && t < 6.95);
    h[1].last_link_rx = (t > 8.0 && t < 8.45) ? 8.0 : t;
    h[0].battery_fraction = 0.2;
    h[1].rtk_fix = !(t > 10.0 && t < 10.9);
  });
  EXPECT_FALSE(r.abort()) << r.name() << " at " << r.time;
}

// The weight failsafe is armed only during the recovery; the first abort latches, and among
// simultaneous ones pilot wins.
TEST(SupervisorFailsafe, ArmingLatchingAndPriority) {
  FailsafeRun fr;
  fr.p.weight_check = false;
  EXPECT_FALSE(fr.run(5.0, [](double, auto& h) { h[0].load = 3.0; }).abort());
  FailsafeRun both;
  FailsafeResult r = both.run(5.0, [](double t, auto& h) {
    h[1].rtk_fix = false;
    h[0].pilot_abort = t >= 1.0;
  });
  EXPECT_EQ(r.reason, AbortReason::kPilot);  // both fire at t = 1.0
  EXPECT_EQ(r.vehicle, 0);
  EXPECT_NEAR(r.time, 1.0, 1e-12);
  std::array<VehicleHealth, kNetVehicles> ok{};
  ok[0].last_link_rx = ok[1].last_link_rx = 1.1;
  r = failsafe_update(both.p, both.s, 1.1, ok);
  EXPECT_EQ(r.reason, AbortReason::kPilot);  // latched
  EXPECT_NEAR(r.time, 1.0, 1e-12);
}

// Abort: drop the net and move 3 m directly away from each other (horizontally).
TEST(SupervisorFailsafe, AbortTargetsAndVelocity) {
  const Vec3 p1(10, 0, -14), p2(10, 5, -14.5);
  const AbortParams ap;
  const AbortCommand cmd = abort_targets(p1, p2, ap);
  EXPECT_TRUE(cmd.release_net);
  EXPECT_LT((cmd.target[0] - Vec3(10, -3, -14)).norm(), 1e-12);
  EXPECT_LT((cmd.target[1] - Vec3(10, 8, -14.5)).norm(), 1e-12);
  EXPECT_NEAR((cmd.target[1] - cmd.target[0]).head<2>().norm(), 5.0 + 6.0, 1e-12);
  // Saturated at the abort speed far away, proportional close by, zero at the target.
  EXPECT_NEAR(abort_velocity(p1, cmd.target[0], ap).norm(), ap.speed, 1e-12);
  EXPECT_LT((abort_velocity(cmd.target[0] + Vec3(0, 0.5, 0), cmd.target[0], ap) - Vec3(0, -0.5, 0))
                .norm(),
            1e-12);
  // A kinematic vehicle following it arrives.
  Vec3 p = p1;
  for (int i = 0; i < 1000; ++i) p += 0.01 * abort_velocity(p, cmd.target[0], ap);
  EXPECT_LT((p - cmd.target[0]).norm(), 1e-3);
  // Vertically stacked: still separate (along North/South).
  const AbortCommand stacked = abort_targets(Vec3(0, 0, -10), Vec3(0, 0, -12), ap);
  EXPECT_NEAR((stacked.target[0] - stacked.target[1]).head<2>().norm(), 6.0, 1e-12);
}

// The failsafe monitor feeding the supervisor: an RTK loss on multirotor 0 during start aborts
// with reason "rtk".
TEST(SupervisorFailsafe, IntoSupervisor) {
  Driver d = driver_in(RecoveryMode::kStart);
  FailsafeParams fp;
  FailsafeState fs;
  std::array<VehicleHealth, kNetVehicles> h{};
  SupervisorOutput out;
  double t_lost = d.t;
  for (int i = 0; i < 30 && out.mode != RecoveryMode::kAbort; ++i) {
    h[0].rtk_fix = false;
    h[0].last_link_rx = h[1].last_link_rx = d.t;
    const FailsafeResult r = failsafe_update(fp, fs, d.t, h);
    out = d.step(3.0 - 0.1 * i, true, false, false, r.reason);
  }
  EXPECT_EQ(out.mode, RecoveryMode::kAbort);
  EXPECT_STREQ(out.event.reason, "rtk");
  EXPECT_NEAR(out.event.t - t_lost, 1.0, 1e-9);
}
