// Virtual runway (Sections 8.2.4, 8.3), cross-track tracking generator (8.3)-(8.7), net law
// (8.8), along-track profile and r0 (Figure 8.8), mission velocity (8.9), catch geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "slung/dynamics/fixed_wing.hpp"
#include "slung/dynamics/net_catch.hpp"
#include "slung/guidance/net_recovery.hpp"
#include "slung/sim/integrators.hpp"

using namespace slung;

// ---- Runway --------------------------------------------------------------------------------

// {n} -> {p} -> {n} round trips; x_p runs along the heading, y_p to its right, z_p down.
TEST(Runway, TransformsRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-200, 200);
  for (int k = 0; k < 50; ++k) {
    VirtualRunway rw;
    rw.origin = Vec3(u(rng), u(rng), -10.0 - 0.1 * std::abs(u(rng)));
    rw.heading = 0.03 * u(rng);
    const Vec3 p_n(u(rng), u(rng), u(rng));
    EXPECT_LT((runway_to_ned(rw, runway_from_ned(rw, p_n)) - p_n).norm(), 1e-12);
    EXPECT_LT((runway_vector_to_ned(rw, runway_vector_from_ned(rw, p_n)) - p_n).norm(), 1e-12);
    const Vec3 ahead(std::cos(rw.heading), std::sin(rw.heading), 0.0);
    const Vec3 right(-std::sin(rw.heading), std::cos(rw.heading), 0.0);
    EXPECT_LT(
        (runway_from_ned(rw, rw.origin + 2 * ahead + 3 * right + Vec3(0, 0, 1)) - Vec3(2, 3, 1))
            .norm(),
        1e-12);
    EXPECT_NEAR(runway_rotation(rw).determinant(), 1.0, 1e-12);
  }
  VirtualRunway east;
  east.heading = std::numbers::pi / 2;
  // East runway: right is South.
  EXPECT_LT((runway_from_ned(east, Vec3(-1, 5, 0)) - Vec3(5, 1, 0)).norm(), 1e-12);
  EXPECT_LT((cross_track(Vec3(5, 1, -2)) - Vec2(1, -2)).norm(), 1e-15);
}

// The runway aligned with the pattern's landing leg: the leg is its centreline, r_c on it.
TEST(Runway, AlignedWithLandingLeg) {
  RectanglePatternSpec spec;
  spec.landing_start = Vec3(30, 40, 0);
  spec.landing_heading = -2.0;
  const LegEnds leg = landing_leg(rectangular_pattern(spec));
  const VirtualRunway rw = runway_along_leg(leg.start, leg.end, 0.6, 80.0, 150.0, {20.0, 10.0});
  EXPECT_NEAR(rw.heading, -2.0, 1e-12);
  EXPECT_LT((runway_recovery_point(rw) - (leg.start + 0.6 * (leg.end - leg.start))).norm(), 1e-9);
  const Vec3 s = runway_from_ned(rw, leg.start), e = runway_from_ned(rw, leg.end);
  EXPECT_NEAR(s.y(), 0, 1e-9);
  EXPECT_NEAR(e.y(), 0, 1e-9);
  EXPECT_NEAR(s.z(), 0, 1e-9);  // runway altitude = leg altitude (10 m)
  EXPECT_NEAR(rw.origin.z(), -10.0, 1e-12);
  EXPECT_NEAR(s.x(), 80.0 - 0.6 * spec.length, 1e-9);
  EXPECT_NEAR(e.x() - s.x(), spec.length, 1e-9);
}

TEST(Runway, FenceClamp) {
  const RunwayFence f{20.0, 6.0};
  const FenceClamp in = clamp_to_fence(f, Vec2(9.0, -2.9));
  EXPECT_FALSE(in.clamped[0] || in.clamped[1]);
  const FenceClamp out = clamp_to_fence(f, Vec2(-14.0, 5.0));
  EXPECT_TRUE(out.clamped[0] && out.clamped[1]);
  EXPECT_EQ(out.p, Vec2(-10.0, 3.0));
}

// ---- Tracking generator --------------------------------------------------------------------

namespace {

// (8.3) in companion form, integrated independently of the cascade (reference solution).
template <int N>
double companion_response(const std::array<double, N>& coeff, double step, double t_end,
                          double dt) {
  using X = Eigen::Matrix<double, N, 1>;
  X x = X::Zero();
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i < n; ++i) {
    rk4_step(
        [&](double, const X& y, X& dy) {
          for (int j = 0; j + 1 < N; ++j) dy(j) = y(j + 1);
          double top = coeff[0] * step;
          for (int j = 0; j < N; ++j) top -= coeff[static_cast<std::size_t>(j)] * y(j);
          dy(N - 1) = top;
        },
        0.0, x, dt);
  }
  return x(0);
}

const RunwayFence kWideFence{1000.0, 1000.0};

}  // namespace

// The cascade gains reproduce (s + w)(s^2 + 2 z w s + w^2).
TEST(RecoveryTracking, GainsMatchCharacteristicPolynomial) {
  for (const double z : {0.7, 1.0, 1.3}) {
    for (const double w : {0.5, 1.0, 2.0}) {
      const TrackingGains k = tracking_gains({3, w, z, 3, 3, 1});
      EXPECT_NEAR(k.k3, (2 * z + 1) * w, 1e-12);
      EXPECT_NEAR(k.k3 * k.k2, (2 * z + 1) * w * w, 1e-12);
      EXPECT_NEAR(k.k3 * k.k2 * k.k1, w * w * w, 1e-12);
      // The polynomial's roots: -w and -z w +/- i w sqrt(1 - z^2); check -w is one.
      const double s = -w;
      EXPECT_NEAR(s * s * s + k.k3 * s * s + k.k3 * k.k2 * s + k.k3 * k.k2 * k.k1, 0.0, 1e-12);
    }
  }
}

// Unsaturated small step without feed-forward: the response of (8.3). For z = 1 the poles are a
// triple pole at -w: x = 1 - e^{-wt}(1 + wt + (wt)^2/2); for z = 0.7 against the companion ODE.
TEST(RecoveryTracking, StepResponseMatchesPoles) {
  const double step = 0.01, dt = 0.001;
  {
    const TrackingGeneratorParams p{3, 1.5, 1.0, 100, 100, 1};
    TrackingState s;
    for (int i = 1; i <= 6000; ++i) {
      tracking_update(p, kWideFence, s, {Vec2(step, -step), Vec2::Zero()}, dt);
      if (i % 1000 == 0) {
        const double wt = p.omega * i * dt;
        const double x = step * (1 - std::exp(-wt) * (1 + wt + 0.5 * wt * wt));
        EXPECT_NEAR(s.x.x(), x, 1e-10) << "t " << i * dt;
        EXPECT_NEAR(s.x.y(), -x, 1e-10);
      }
    }
  }
  {
    const double w = 1.2, z = 0.7;
    const TrackingGeneratorParams p{3, w, z, 100, 100, 1};
    for (const double t_end : {1.0, 2.5, 4.0, 8.0}) {
      TrackingState s;
      const int n = static_cast<int>(std::lround(t_end / dt));
      for (int i = 0; i < n; ++i)
        tracking_update(p, kWideFence, s, {Vec2(step, 0), Vec2::Zero()}, dt);
      const double ref =
          companion_response<3>({w * w * w, (2 * z + 1) * w * w, (2 * z + 1) * w}, step, t_end, dt);
      EXPECT_NEAR(s.x.x(), ref, 1e-10) << "t " << t_end;
    }
  }
}

// Large step: tau1 limits the speed to v_max, x'' never exceeds a_max (first-order lag of a
// saturated signal), and the generator arrives.
TEST(RecoveryTracking, SaturatedStep) {
  const TrackingGeneratorParams p{3, 2.0, 1.0, 3.0, 3.0, 1};
  TrackingState s;
  double v_peak = 0, a_peak = 0;
  for (int i = 0; i < 3000; ++i) {
    tracking_update(p, kWideFence, s, {Vec2(30.0, 40.0), Vec2::Zero()}, 0.01);
    v_peak = std::max(v_peak, s.v.norm());
    a_peak = std::max(a_peak, s.a.norm());
    ASSERT_LE(s.a.norm(), p.a_max * (1 + 1e-12));
  }
  EXPECT_NEAR(v_peak, p.v_max, 0.02 * p.v_max);
  EXPECT_NEAR(a_peak, p.a_max, 0.05 * p.a_max);
  EXPECT_LT((s.x - Vec2(30.0, 40.0)).norm(), 1e-3);
}

// A ramp inside the fence is tracked without lag with the velocity feed-forward, and with the
// lag v / k1 without it; outside the fence the generator stops at the fence and the
// feed-forward is off on the clamped axis.
TEST(RecoveryTracking, FeedForwardAndFenceClamping) {
  const TrackingGeneratorParams p{3, 1.0, 1.0, 3.0, 3.0, 1};
  const RunwayFence fence{20.0, 6.0};
  const double v = 0.4, dt = 0.01;
  TrackingState with_ff, without_ff;
  TrackingStepInfo info;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * dt, y = -9.0 + v * t;  // inside the fence for t < 47.5 s
    info = tracking_update(p, fence, with_ff, {Vec2(y, 0), Vec2(v, 0)}, dt);
    tracking_update(p, fence, without_ff, {Vec2(y, 0), Vec2::Zero()}, dt);
  }
  const double y_end = -9.0 + v * 2000 * dt;
  EXPECT_FALSE(info.clamped[0]);
  EXPECT_DOUBLE_EQ(info.feed_forward.x(), v);
  // The input is held over each step (zero-order hold): half a step of lag, v dt / 2 = 2 mm.
  EXPECT_NEAR(y_end - with_ff.x.x(), 0.5 * v * dt, 1e-5);
  const double k1 = tracking_gains(p).k1;                              // 1/3
  EXPECT_NEAR(y_end - without_ff.x.x(), v / k1 + 0.5 * v * dt, 1e-5);  // 1.2 m lag

  // Fixed-wing outside the fence to the right and below, moving: target = fence corner, no ff.
  TrackingState s = with_ff;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * dt;
    info = tracking_update(p, fence, s, {Vec2(14.0 + v * t, 5.0), Vec2(v, 0.3)}, dt);
    ASSERT_TRUE(info.clamped[0] && info.clamped[1]);
    ASSERT_EQ(info.feed_forward, Vec2::Zero());
  }
  EXPECT_LT((s.x - Vec2(10.0, 3.0)).norm(), 1e-3);
  EXPECT_LT(s.v.norm(), 1e-3);
  // Only the vertical axis clamped: the lateral feed-forward stays.
  info = tracking_update(p, fence, s, {Vec2(2.0, -4.0), Vec2(0.5, -1.0)}, dt);
  EXPECT_FALSE(info.clamped[0]);
  EXPECT_TRUE(info.clamped[1]);
  EXPECT_EQ(info.feed_forward, Vec2(0.5, 0.0));
  EXPECT_EQ(info.target, Vec2(2.0, -3.0));
}

// High gain: the 2nd-order generator x'' = tau2 follows s^2 + k2 s + k2 k1, is faster than the
// normal profile, and the switch keeps position and velocity continuous.
TEST(RecoveryTracking, HighGainSecondOrder) {
  const TrackingGeneratorParams hg = tuning_profile(GainProfile::kHighGain);
  ASSERT_EQ(hg.order, 2);
  TrackingGeneratorParams lin = hg;
  lin.v_max = lin.a_max = 100;
  const TrackingGains k = tracking_gains(lin);
  const double step = 0.01, dt = 0.001;
  for (const double t_end : {0.5, 1.5, 3.0}) {
    TrackingState s;
    const int n = static_cast<int>(std::lround(t_end / dt));
    for (int i = 0; i < n; ++i)
      tracking_update(lin, kWideFence, s, {Vec2(step, 0), Vec2::Zero()}, dt);
    const double ref = companion_response<2>({k.k2 * k.k1, k.k2}, step, t_end, dt);
    EXPECT_NEAR(s.x.x(), ref, 1e-10);
    EXPECT_NEAR(s.a.x(), k.k2 * (k.k1 * (step - s.x.x()) - s.v.x()), 1e-12);
  }
  // 90 % rise time of a 1 m step: high gain vs normal.
  const auto rise = [&](const TrackingGeneratorParams& p) {
    TrackingState s;
    for (int i = 1; i < 20000; ++i) {
      tracking_update(p, kWideFence, s, {Vec2(1.0, 0), Vec2::Zero()}, dt);
      if (s.x.x() >= 0.9) return i * dt;
    }
    return 1e9;
  };
  const double t_hg = rise(hg), t_normal = rise(tuning_profile(GainProfile::kNormal));
  EXPECT_LT(t_hg, 0.7 * t_normal) << t_hg << " vs " << t_normal;
  // Switch mid-step from normal to high gain.
  TrackingState s;
  for (int i = 0; i < 1500; ++i) {
    tracking_update(tuning_profile(GainProfile::kNormal), kWideFence, s, {Vec2(2, 1), Vec2::Zero()},
                    dt);
  }
  const TrackingState before = s;
  tracking_update(hg, kWideFence, s, {Vec2(2, 1), Vec2::Zero()}, dt);
  EXPECT_LT((s.x - before.x - dt * before.v).norm(), 2.0 * dt * dt);
  EXPECT_LT((s.v - before.v).norm(), hg.a_max * dt * (1 + 1e-9));
}

TEST(RecoveryTracking, TuningProfiles) {
  const TrackingGeneratorParams c = tuning_profile(GainProfile::kCruise);
  const TrackingGeneratorParams n = tuning_profile(GainProfile::kNormal);
  const TrackingGeneratorParams h = tuning_profile(GainProfile::kHighGain);
  EXPECT_EQ(c.order, 3);
  EXPECT_EQ(n.order, 3);
  EXPECT_EQ(h.order, 2);
  EXPECT_DOUBLE_EQ(c.omega, 1.2);
  EXPECT_DOUBLE_EQ(n.omega, 1.0);
  EXPECT_DOUBLE_EQ(h.omega, 2.0);
  EXPECT_DOUBLE_EQ(h.zeta, 0.7);
  EXPECT_STREQ(gain_profile_name(GainProfile::kHighGain), "high_gain");
}

// (8.8) with the stable sign drives the net centroid onto the generator output; the sign as
// printed drives it away.
TEST(Recovery, NetLawStableSign) {
  TrackingState gen;
  gen.x = Vec2(2.0, -1.0);
  const double k_p = 1.0, dt = 0.01;
  Vec2 p = Vec2::Zero(), q = Vec2::Zero();
  for (int i = 0; i < 500; ++i) {
    p += dt * net_cross_track_velocity(gen, p, k_p);  // v_d = x' + K_p (x - p)
    q += dt * (gen.v + k_p * (q - gen.x));            // as printed: x' + K_p (p - x)
  }
  EXPECT_NEAR((p - gen.x).norm(), gen.x.norm() * std::pow(1 - k_p * dt, 500), 1e-9);
  EXPECT_LT((p - gen.x).norm(), 0.02);
  EXPECT_GT((q - gen.x).norm(), 100.0);
}

// ---- Along-track profile and r0 ------------------------------------------------------------

// Simulates the profile and the fixed-wing numerically (dt = 1 ms): started when the fixed-wing
// is at r0, the net is at r_c when the fixed-wing gets there, with the desired relative speed.
TEST(Recovery, AlongTrackR0AgainstSimulation) {
  struct Case {
    double v_f, v_rel, a, v_max, r_c, x_start;
  };
  // The last three hit the net speed limit v_max: the relative speed at r_c is then v_f - v_max.
  const Case cases[] = {{12, 4, 3, 8, 60, 0}, {12, 4, 1.5, 8, 40, 0}, {16, 8, 3, 10, 30, 5},
                        {16, 6, 3, 8, 30, 5}, {12, 2, 2, 8, 100, 0},  {10, 3, 4, 5, 25, -3}};
  for (const Case& c : cases) {
    const AlongTrackPlan plan = plan_along_track({c.v_rel, c.a, c.v_max}, c.v_f, c.r_c, c.x_start);
    ASSERT_TRUE(plan.feasible);
    const double dt = 0.001;
    double x_net = c.x_start, x_f = plan.r0, v_net = 0.0;
    AlongTrackState st{true, 0.0};
    while (x_f + c.v_f * dt < c.r_c) {
      const double v0 = along_track_setpoint(plan, st).v;
      along_track_step(st, dt);
      const double v1 = along_track_setpoint(plan, st).v;
      x_net += 0.5 * (v0 + v1) * dt;
      v_net = v1;
      x_f += c.v_f * dt;
    }
    // Interpolate to the instant the fixed-wing is at r_c.
    const double frac = (c.r_c - x_f) / (c.v_f * dt);
    x_net += frac * v_net * dt;
    EXPECT_NEAR(x_net, c.r_c, 0.01) << "v_f " << c.v_f << " a " << c.a;
    EXPECT_NEAR(c.v_f - v_net, std::max(c.v_rel, c.v_f - c.v_max), 1e-9);
    EXPECT_NEAR(along_track_position(plan, plan.duration), c.r_c, 1e-9);
  }
  // Case 1 in numbers: v_net 8 m/s, T = 60/8 + 8/6 = 8.83 s, r0 = 60 - 12 T = -46.0 m.
  const AlongTrackPlan p1 = plan_along_track({4, 3, 8}, 12, 60, 0);
  EXPECT_NEAR(p1.duration, 60.0 / 8 + 8.0 / 6, 1e-12);
  EXPECT_NEAR(p1.r0, -46.0, 1e-9);
  EXPECT_NEAR(p1.start_distance, 106.0, 1e-9);
}

// The same with a 10 Hz coordinator: the start fires at the first tick with time to impact <= T,
// up to 0.1 s late. Re-timed at the start (along_track_retime: from rest at the net, to arrive
// with the fixed-wing) the net reaches r_c within 2 cm plus one step of the integration, and its
// reference starts at the net (no step); the plan started late as it was would be up to
// v_net * 0.1 s late. A plan already at v_max (v_f 12) cannot be made faster: that net is late by
// at most v_max times the lateness, 0.8 m, and never over v_max.
TEST(Recovery, AlongTrackStartAtControlTicks) {
  const AlongTrackParams atp{4, 3, 8};
  for (const double v_f : {10.0, 12.0}) {
    const AlongTrackPlan plan = plan_along_track(atp, v_f, 60, 0);
    double worst = 0, worst_late = 0, worst_speed = 0;
    for (int k = 0; k < 20; ++k) {
      const double phase = 0.005 * k;  // fixed-wing start phase relative to the ticks
      const double dt = 0.001;
      double x_f = -200.0 + v_f * phase;
      AlongTrackPlan retimed = plan;
      AlongTrackState st, st_late;
      double x_net = 0, x_net_late = 0;
      for (int i = 0; x_f < plan.r_c; ++i) {
        if (i % 100 == 0 && !st.active) {
          const double tti = (plan.r_c - x_f) / v_f;
          if (tti <= plan.duration) {
            retimed = along_track_retime(atp, plan, tti);
            st = {true, 0.0};
            st_late = {true, 0.0};
            EXPECT_EQ(along_track_position(retimed, 0.0), 0.0);
          }
        }
        const AlongTrackSetpoint a = along_track_setpoint(retimed, st);
        const AlongTrackSetpoint b = along_track_setpoint(plan, st_late);
        x_net += a.v * dt + 0.5 * a.a * dt * dt;
        x_net_late += b.v * dt + 0.5 * b.a * dt * dt;
        worst_speed = std::max(worst_speed, a.v);
        along_track_step(st, dt);
        along_track_step(st_late, dt);
        x_f += v_f * dt;
      }
      worst = std::max(worst, std::abs(x_net - plan.r_c));
      worst_late = std::max(worst_late, std::abs(x_net_late - plan.r_c));
    }
    if (plan.v_net < atp.v_max) {
      EXPECT_LT(worst, 0.02 + v_f * 0.001) << v_f;
      EXPECT_GT(worst_late, 0.5 * plan.v_net * 0.1) << v_f;
    } else {
      EXPECT_LT(worst, atp.v_max * 0.1 + 0.02) << v_f;
    }
    EXPECT_LE(worst_speed, atp.v_max) << v_f;
  }
}

// Re-timing: a start on time keeps v_net; late, the net goes faster (never over v_max); early,
// slower; R = v T - v^2 / (2 a) holds for the new speed.
TEST(Recovery, AlongTrackRetime) {
  const AlongTrackParams atp{4, 3, 8};
  const AlongTrackPlan plan = plan_along_track(atp, 10, 40, 0);  // v_net 6
  ASSERT_TRUE(plan.feasible);
  EXPECT_NEAR(along_track_retime(atp, plan, plan.duration).v_net, 6.0, 1e-9);
  for (double T : {plan.duration - 1.0, plan.duration + 3.0}) {
    const AlongTrackPlan r = along_track_retime(atp, plan, T);
    EXPECT_NEAR(r.v_net * T - r.v_net * r.v_net / 6.0, 40.0, 1e-9) << T;
    EXPECT_NEAR(r.duration, T, 1e-9);
    EXPECT_NEAR(along_track_position(r, T), 40.0, 1e-9);
  }
  EXPECT_GT(along_track_retime(atp, plan, plan.duration - 1.0).v_net, 6.0);
  EXPECT_LT(along_track_retime(atp, plan, plan.duration + 3.0).v_net, 6.0);
  // Far too late: v_max, and the net arrives after the fixed-wing.
  const AlongTrackPlan late = along_track_retime(atp, plan, 2.0);
  EXPECT_EQ(late.v_net, 8.0);
  EXPECT_GT(late.duration, 2.0);
}

// The degenerate plan: the fixed-wing's ground speed within v_floor of v_rel (a strong headwind):
// hold the net at r_c instead of a crawl of R / v_net.
TEST(Recovery, AlongTrackHoldBelowTheFloorSpeed) {
  const AlongTrackParams atp{4, 3, 8, 1.5};
  EXPECT_FALSE(plan_along_track(atp, 5.6, 40, 0).hold);  // v_net 1.6: 25 s
  const AlongTrackPlan h = plan_along_track(atp, 5.4, 40, 0);
  EXPECT_TRUE(h.hold);
  EXPECT_EQ(h.v_net, 0.0);
  EXPECT_FALSE(h.feasible);
}

// Too short a runway for the ramp: flagged infeasible, and the net still reaches r_c at T, at
// sqrt(2 a R) instead of v_net.
TEST(Recovery, AlongTrackInfeasiblePlan) {
  const AlongTrackPlan plan = plan_along_track({4, 1.0, 8}, 12, 20, 0);  // ramp needs 32 m
  EXPECT_FALSE(plan.feasible);
  EXPECT_NEAR(plan.duration, std::sqrt(40.0), 1e-12);
  EXPECT_NEAR(plan.speed_at_rc, std::sqrt(40.0), 1e-12);
  EXPECT_NEAR(along_track_position(plan, plan.duration), 20.0, 1e-9);
  EXPECT_NEAR(plan.r0, 20.0 - 12.0 * std::sqrt(40.0), 1e-9);
  const AlongTrackPlan slow = plan_along_track({4, 3, 8}, 3.5, 20, 0);  // v_f < v_rel
  EXPECT_FALSE(slow.feasible);
  EXPECT_EQ(slow.v_net, 0.0);
}

// (8.9): the {p} setpoint rotated into {n}.
TEST(Recovery, MissionVelocity) {
  VirtualRunway rw;
  rw.heading = std::numbers::pi / 2;  // runway toward East: right is South
  const MissionSetpoint m = mission_setpoint(rw, {5.0, 1.0}, Vec2(1.0, -0.5), Vec2(0.2, 0.0));
  EXPECT_LT((m.v - Vec3(-1.0, 5.0, -0.5)).norm(), 1e-12);
  EXPECT_LT((m.a - Vec3(-0.2, 1.0, 0.0)).norm(), 1e-12);
  EXPECT_LT(
      (net_centroid(Vec3(0, -2.5, -14), Vec3(0, 2.5, -14), Vec3(0, 0, 4)) - Vec3(0, 0, -10)).norm(),
      1e-12);
}

// ---- Catch geometry ------------------------------------------------------------------------

// Net 5 x 3 m hanging from attachments 5 m apart along East at 13 m altitude; the plane is
// x = 0 (normal North). A fixed-wing flying North crosses it.
TEST(RecoveryCatch, CatchAndMissOnConstructedCases) {
  const NetRectangle net = net_from_top_corners(Vec3(0, -2.5, -13), Vec3(0, 2.5, -13));
  EXPECT_LT((net.centre - Vec3(0, 0, -11.5)).norm(), 1e-12);
  EXPECT_LT((net.normal() - Vec3(1, 0, 0)).norm(), 1e-12);
  // Inside: hit at (y, z) = (1.0, 0.5) from the centre; nearest edge: the bottom, 1.0 m away.
  CatchResult r = detect_net_crossing(net, Vec3(-0.6, 1.0, -11.0), Vec3(0.6, 1.0, -11.0));
  EXPECT_EQ(r.outcome, CatchOutcome::kCatch);
  EXPECT_NEAR(r.fraction, 0.5, 1e-12);
  EXPECT_LT((r.hit - Vec2(1.0, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(r.edge_distance, 1.0, 1e-12);
  EXPECT_NEAR(r.centre_distance, std::sqrt(1.25), 1e-12);
  // Near the left edge, slanted path: crossing at a quarter of the step.
  r = detect_net_crossing(net, Vec3(-0.3, -2.3, -11.5), Vec3(0.9, -2.3, -11.1));
  EXPECT_EQ(r.outcome, CatchOutcome::kCatch);
  EXPECT_NEAR(r.fraction, 0.25, 1e-12);
  EXPECT_NEAR(r.edge_distance, 0.2, 1e-12);
  EXPECT_NEAR(r.hit.y(), 0.1, 1e-12);
  // Outside to the right by 0.5 m and above by 0.4 m: miss at sqrt(0.5^2 + 0.4^2) from the edge.
  r = detect_net_crossing(net, Vec3(-1, 3.0, -13.4), Vec3(1, 3.0, -13.4));
  EXPECT_EQ(r.outcome, CatchOutcome::kMiss);
  EXPECT_NEAR(r.edge_distance, -std::sqrt(0.25 + 0.16), 1e-12);
  EXPECT_NEAR(r.centre_distance, std::sqrt(9.0 + 1.9 * 1.9), 1e-12);
  // Both steps in front: no crossing yet.
  EXPECT_EQ(detect_net_crossing(net, Vec3(-2, 0, -11.5), Vec3(-1, 0, -11.5)).outcome,
            CatchOutcome::kNone);
  EXPECT_STREQ(catch_outcome_name(CatchOutcome::kMiss), "miss");
}

// A moving net (running away at 8 m/s, the fixed-wing at 12 m/s): the crossing is found in
// relative motion; the pose-built net equals the corner-built one.
TEST(RecoveryCatch, MovingNetAndPose) {
  const NetRectangle n0 = net_from_top_corners(Vec3(10.0, -2.5, -13), Vec3(10.0, 2.5, -13));
  NetRectangle n1 = n0;
  n1.centre += Vec3(0.8, 0, 0);
  // Relative to the net: -0.2 m in front at the first step, +0.2 m behind at the second.
  const CatchResult r = detect_net_crossing(n0, n1, Vec3(9.8, 0.5, -12.0), Vec3(11.0, 0.5, -12.0));
  EXPECT_EQ(r.outcome, CatchOutcome::kCatch);
  EXPECT_NEAR(r.fraction, 0.5, 1e-12);
  EXPECT_NEAR(r.point_n.x(), 10.4, 1e-12);
  EXPECT_LT((r.hit - Vec2(0.5, -0.5)).norm(), 1e-12);
  // Static net, but the fixed-wing only reaches where the net was: no crossing.
  EXPECT_EQ(detect_net_crossing(n0, n1, Vec3(9.8, 0, -12), Vec3(10.5, 0, -12)).outcome,
            CatchOutcome::kNone);
  Mat3 r_n_net;
  r_n_net.col(0) = Vec3(1, 0, 0);
  r_n_net.col(1) = Vec3(0, 1, 0);
  r_n_net.col(2) = Vec3(0, 0, 1);
  const NetRectangle pose = net_from_pose(n0.centre, r_n_net);
  EXPECT_LT((pose.centre - n0.centre).norm() + (pose.u - n0.u).norm() + (pose.w - n0.w).norm(),
            1e-12);
  // Tilted top edge (attachment 2 is 1 m lower): w stays orthogonal to u and points down.
  const NetRectangle tilt = net_from_top_corners(Vec3(0, -2.5, -13), Vec3(0, 2.4, -12));
  EXPECT_NEAR(tilt.u.dot(tilt.w), 0.0, 1e-12);
  EXPECT_GT(tilt.w.z(), 0.9);
}
