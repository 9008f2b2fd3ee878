#include "slung/guidance/net_recovery.hpp"

#include <algorithm>
#include <cmath>

#include "slung/sim/integrators.hpp"

namespace slung {

namespace {

Vec2 sat_norm2(const Vec2& v, double limit) {
  const double n = v.norm();
  return n > limit ? Vec2(v * (limit / n)) : v;
}

}  // namespace

const char* gain_profile_name(GainProfile g) {
  switch (g) {
    case GainProfile::kCruise:
      return "cruise";
    case GainProfile::kNormal:
      return "normal";
    case GainProfile::kHighGain:
      return "high_gain";
  }
  return "unknown";
}

TrackingGeneratorParams tuning_profile(GainProfile g) {
  switch (g) {
    case GainProfile::kCruise:
      return {3, 1.2, 1.0, 3.0, 3.0, 0.5};
    case GainProfile::kNormal:
      return {3, 1.0, 1.0, 3.0, 3.0, 1.0};
    case GainProfile::kHighGain:
      return {2, 2.0, 0.7, 3.0, 3.0, 1.5};
  }
  return {};
}

TrackingGains tracking_gains(const TrackingGeneratorParams& p) {
  // (8.3) x''' + (2z+1) w x'' + (2z+1) w^2 x' + w^3 x = w^3 p  against the cascade's
  // x''' + k3 x'' + k3 k2 x' + k3 k2 k1 x = k3 k2 k1 p.
  TrackingGains k;
  k.k3 = (2.0 * p.zeta + 1.0) * p.omega;
  k.k2 = (2.0 * p.zeta + 1.0) * p.omega * p.omega / k.k3;
  k.k1 = p.omega * p.omega * p.omega / (k.k3 * k.k2);
  return k;
}

TrackingStepInfo tracking_update(const TrackingGeneratorParams& p, const RunwayFence& fence,
                                 TrackingState& s, const TrackingInput& in, double dt) {
  // Switches A and B of Figure 8.7: outside the fence, track the nearest fence point and drop
  // the velocity feed-forward on that axis.
  TrackingStepInfo info;
  const FenceClamp c = clamp_to_fence(fence, in.p_f);
  info.target = c.p;
  info.clamped = c.clamped;
  for (int i = 0; i < 2; ++i) {
    info.feed_forward(i) = c.clamped[static_cast<std::size_t>(i)] ? 0.0 : in.v_f(i);
  }
  const TrackingGains k = tracking_gains(p);
  const auto tau2_of = [&](const Vec2& x, const Vec2& v) {
    // (8.5), (8.6).
    const Vec2 tau1 = sat_norm2(k.k1 * (info.target - x), p.v_max);
    return sat_norm2(k.k2 * (tau1 + info.feed_forward - v), p.a_max);
  };
  if (p.order == 2) {
    // 2nd order: x'' = tau2.
    using X = Eigen::Matrix<double, 4, 1>;
    X x;
    x << s.x, s.v;
    rk4_step(
        [&](double, const X& y, X& dy) {
          dy.head<2>() = y.tail<2>();
          dy.tail<2>() = tau2_of(y.head<2>(), y.tail<2>());
        },
        0.0, x, dt);
    s.x = x.head<2>();
    s.v = x.tail<2>();
    s.a = tau2_of(s.x, s.v);
  } else {
    // 3rd order: (8.4) x''' = u, (8.7) u = k3 (tau2 - x'').
    using X = Eigen::Matrix<double, 6, 1>;
    X x;
    x << s.x, s.v, s.a;
    rk4_step(
        [&](double, const X& y, X& dy) {
          dy.segment<2>(0) = y.segment<2>(2);
          dy.segment<2>(2) = y.segment<2>(4);
          dy.segment<2>(4) = k.k3 * (tau2_of(y.segment<2>(0), y.segment<2>(2)) - y.segment<2>(4));
        },
        0.0, x, dt);
    s.x = x.segment<2>(0);
    s.v = x.segment<2>(2);
    s.a = x.segment<2>(4);
  }
  return info;
}

namespace {

// The plan of a net cruising at v_net (already limited): ramp, cruise, duration and r0.
AlongTrackPlan plan_with_speed(const AlongTrackParams& p, double v_f, double r_c, double x_start,
                               double v_net) {
  AlongTrackPlan plan;
  plan.v_f = v_f;
  plan.accel = p.a_max;
  plan.x_start = x_start;
  plan.r_c = r_c;
  plan.v_net = v_net;
  const double dist = std::max(r_c - x_start, 0.0);
  const double a = std::max(p.a_max, 1e-9);
  const double d_ramp = plan.v_net * plan.v_net / (2.0 * a);
  if (plan.v_net <= 0.0) {
    // The fixed-wing is not faster than v_rel: the net stays; impact at x_start.
    plan.t_ramp = 0.0;
    plan.duration = 0.0;
    plan.speed_at_rc = 0.0;
    plan.feasible = false;
    plan.r0 = x_start;
    plan.start_distance = 0.0;
    return plan;
  }
  if (dist >= d_ramp) {
    // Ramp for v/a, then cruise (R - v^2/(2a)) / v: T = R / v + v / (2a).
    plan.t_ramp = plan.v_net / a;
    plan.duration = dist / plan.v_net + plan.v_net / (2.0 * a);
    plan.speed_at_rc = plan.v_net;
    plan.feasible = true;
  } else {
    // Still accelerating at r_c: R = a T^2 / 2.
    plan.duration = std::sqrt(2.0 * dist / a);
    plan.t_ramp = plan.duration;
    plan.speed_at_rc = a * plan.duration;
    plan.feasible = false;
  }
  // The fixed-wing covers v_f T in the same time: it must be that far before r_c at the start.
  plan.start_distance = v_f * plan.duration;
  plan.r0 = r_c - plan.start_distance;
  return plan;
}

}  // namespace

AlongTrackPlan plan_along_track(const AlongTrackParams& p, double v_f, double r_c, double x_start) {
  const double v_net = std::clamp(v_f - p.v_rel, 0.0, p.v_max);
  if (v_f - p.v_rel < p.v_floor) {
    // Degenerate: the net would crawl for R / v_net; it holds at r_c instead.
    AlongTrackPlan plan = plan_with_speed(p, v_f, r_c, x_start, 0.0);
    plan.hold = true;
    return plan;
  }
  return plan_with_speed(p, v_f, r_c, x_start, v_net);
}

AlongTrackPlan along_track_retime(const AlongTrackParams& p, const AlongTrackPlan& plan,
                                  double time_to_impact) {
  if (plan.hold || !(time_to_impact > 0.0)) return plan;
  const double T = time_to_impact, a = std::max(p.a_max, 1e-9);
  const double R = std::max(plan.r_c - plan.x_start, 0.0);
  // R = v T - v^2 / (2 a): v = a T - sqrt((a T)^2 - 2 a R); without a real root even a ramp all
  // the way is too slow, and the net goes as fast as it may.
  const double disc = a * T * a * T - 2.0 * a * R;
  const double v = disc >= 0.0 ? a * T - std::sqrt(disc) : std::sqrt(2.0 * a * R);
  return plan_with_speed(p, plan.v_f, plan.r_c, plan.x_start, std::clamp(v, 0.0, p.v_max));
}

AlongTrackSetpoint along_track_setpoint(const AlongTrackPlan& plan, const AlongTrackState& s) {
  if (!s.active) return {};
  // Linear velocity profile with constant acceleration (Section 8.3.3): v = min(a t, v_net).
  // (An infeasible plan simply reaches r_c before the ramp ends.)
  const double v = plan.accel * s.t;
  if (v < plan.v_net) return {v, plan.accel};
  return {plan.v_net, 0.0};
}

double along_track_position(const AlongTrackPlan& plan, double t) {
  if (t <= 0.0) return plan.x_start;
  const double a = plan.accel;
  const double t_ramp = plan.v_net / std::max(a, 1e-9);
  if (t <= t_ramp) return plan.x_start + 0.5 * a * t * t;
  return plan.x_start + 0.5 * a * t_ramp * t_ramp + plan.v_net * (t - t_ramp);
}

}  // namespace slung
