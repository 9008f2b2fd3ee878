// Coordination controller of Section 8.3.3: the cross-track tracking generator (8.3)-(8.7) with
// fence clamping and the 2nd-order high-gain variant (Figure 8.7), the net-position law (8.8)
// with the stable sign, the open-loop along-track velocity profile (Figure 8.8) with its start
// distance r0, and the mission velocity (8.9) for the two-multirotor formation.
//
// Frames: the virtual runway's {p} and its cross-track plane {p*} = (y_p, z_p)
// (slung/guidance/virtual_runway.hpp); the mission velocity is returned in {n} (NED).
// Units: m, m/s, m/s^2, m/s^3, s, rad/s. Derivations: docs/seed-notes-ch8.md.
#pragma once

#include <array>

#include "slung/guidance/virtual_runway.hpp"

namespace slung {

// ---- Tuning profiles (Section 8.4.5) -------------------------------------------------------

// Cruise during transport (standby, retry, return), Normal during approach, High Gain in the
// final phase (start, catch), where the faster 2nd-order generator replaces the 3rd-order one.
enum class GainProfile { kCruise, kNormal, kHighGain };
const char* gain_profile_name(GainProfile g);

struct TrackingGeneratorParams {
  int order = 3;       // 3: (8.4) x''' = u; 2: k3 = 0 and x'' = tau2 (dashed box, Figure 8.7)
  double omega = 1.0;  // omega_0, rad/s
  double zeta = 1.0;   // zeta
  double v_max = 3.0;  // m/s, saturation of tau1 (8.5)
  double a_max = 3.0;  // m/s^2, saturation of tau2 (8.6)
  double k_p = 1.0;    // 1/s, position gain K_p = k_p I of (8.8)
};

// Section 8.4.5 names the three profiles without numbers; these are the values of the thesis'
// on-board configuration (order 3/3/2, omega 1.2/1.0/2.0 rad/s, zeta 1.0/1.0/0.7, 3 m/s and
// 3 m/s^2); k_p (not given anywhere) is chosen 0.5/1.0/1.5 1/s.
TrackingGeneratorParams tuning_profile(GainProfile g);

// Cascade gains found "by inspection of (8.3)": k3 = (2z+1) w, k2 = (2z+1) w^2 / k3 = w,
// k1 = w^3 / (k3 k2) = w / (2z+1).
struct TrackingGains {
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;
};
TrackingGains tracking_gains(const TrackingGeneratorParams& p);

// ---- Cross-track tracking generator (8.4)-(8.7) --------------------------------------------

struct TrackingState {
  Vec2 x = Vec2::Zero();  // m, generator position in {p*}
  Vec2 v = Vec2::Zero();  // m/s, x'
  Vec2 a = Vec2::Zero();  // m/s^2, x'' (in 2nd order: the last tau2)
};

// The fixed-wing's cross-track position and velocity (measured or predicted) in {p*}.
struct TrackingInput {
  Vec2 p_f = Vec2::Zero();  // m
  Vec2 v_f = Vec2::Zero();  // m/s
};

// What the generator tracked this step: the target after fence clamping (switch A of
// Figure 8.7) and the feed-forward actually used (zero on a clamped axis, switch B).
struct TrackingStepInfo {
  Vec2 target = Vec2::Zero();
  Vec2 feed_forward = Vec2::Zero();
  std::array<bool, 2> clamped{false, false};
};

// Advances the generator by dt (RK4, input held over the step):
//   target = fixed-wing position clamped to the fence, v_ff = v_f with clamped axes zeroed,
//   (8.5) tau1 = sat(k1 (target - x), v_max)
//   (8.6) tau2 = sat(k2 (tau1 + v_ff - x'), a_max)
//   (8.7) u = k3 (tau2 - x''), (8.4) x''' = u         (order 3)
//         x'' = tau2                                  (order 2)
// sat() limits the 2-vector's norm. Switching order keeps x and x'; x'' jumps to tau2.
TrackingStepInfo tracking_update(const TrackingGeneratorParams& p, const RunwayFence& fence,
                                 TrackingState& s, const TrackingInput& in, double dt);

// (8.8) with the stable sign: the desired cross-track velocity of the net centroid p_bar,
// v_d^{p*} = x' + K_p (x - p_bar^{p*}); x'' is the acceleration feed-forward.
inline Vec2 net_cross_track_velocity(const TrackingState& s, const Vec2& p_bar_cross, double k_p) {
  return s.v + k_p * (s.x - p_bar_cross);
}

// p_bar := (p_1 + p_2)/2 + p_offset (Section 8.3.3): the controlled point, the multirotors'
// centroid plus the offset down to the net (all in {n}).
inline Vec3 net_centroid(const Vec3& p1_n, const Vec3& p2_n, const Vec3& offset_n) {
  return 0.5 * (p1_n + p2_n) + offset_n;
}

// ---- Along-track open-loop profile (Figure 8.8) --------------------------------------------

struct AlongTrackParams {
  double v_rel = 4.0;  // m/s, desired speed of the fixed-wing relative to the net at r_c
  double a_max = 3.0;  // m/s^2, net acceleration of the linear velocity profile
  double v_max = 8.0;  // m/s, net along-track speed limit
  // m/s: below this net speed (v_f - v_rel < v_floor: the fixed-wing's ground speed near v_rel,
  // a strong headwind) the profile degenerates (T = R / v_net grows without bound); the plan is
  // then to hold the net at r_c (AlongTrackPlan::hold), the catch at the fixed-wing's own
  // ground speed, below v_rel + v_floor.
  double v_floor = 1.5;
};

// The plan for one pass: the net, at rest at x_p = x_start, accelerates at `accel` to `v_net`
// and holds it, reaching r_c after `duration`; it must start when the fixed-wing (along-track
// speed v_f, assumed constant) is at x_p = r0, i.e. `start_distance` = v_f T before r_c.
//   v_net = clamp(v_f - v_rel, 0, v_max), R = r_c - x_start,
//   T = R / v_net + v_net / (2 a)             if R >= v_net^2 / (2 a)   (feasible)
//   T = sqrt(2 R / a), speed at r_c sqrt(2 a R)  otherwise               (infeasible: the net
//                                                 cannot reach v_net before r_c)
//   r0 = r_c - v_f T.
struct AlongTrackPlan {
  double v_f = 0.0;             // m/s, fixed-wing along-track speed used
  double v_net = 0.0;           // m/s, net cruise speed of the profile
  double accel = 0.0;           // m/s^2
  double x_start = 0.0;         // m, net along-track start position
  double r_c = 0.0;             // m, recovery point
  double t_ramp = 0.0;          // s, acceleration time (v_net / a, or T if infeasible)
  double duration = 0.0;        // s, T: from the start until the net is at r_c
  double r0 = 0.0;              // m, fixed-wing along-track position at which to start
  double start_distance = 0.0;  // m, v_f T: the fixed-wing's distance to r_c at the start
  double speed_at_rc = 0.0;     // m/s, net speed at r_c
  bool feasible = false;        // the net reaches v_net before r_c (and v_net > 0)
  bool hold = false;            // v_f - v_rel below v_floor: hold the net at r_c (v_net = 0)
};
AlongTrackPlan plan_along_track(const AlongTrackParams& p, double v_f, double r_c, double x_start);

// The plan re-timed at its start, so that the net, from rest at x_start at profile time 0,
// reaches r_c when the fixed-wing does, `time_to_impact` later: the cruise speed v of
// R = v T - v^2 / (2 a) (its smaller root; T >= R / v + v / (2 a)), within [0, v_max]. A start on
// time keeps the plan's v_net, a late one gives a faster net, an early one a slower net, and the
// reference starts at the net's position: it never steps. If even v_max (or accelerating all the
// way) cannot make it, the net is at r_c after the fixed-wing (a catch before r_c).
AlongTrackPlan along_track_retime(const AlongTrackParams& p, const AlongTrackPlan& plan,
                                  double time_to_impact);

struct AlongTrackState {
  bool active = false;
  double t = 0.0;  // s, time on the profile
};

struct AlongTrackSetpoint {
  double v = 0.0;  // m/s, along-track velocity v_{d,x}^p
  double a = 0.0;  // m/s^2, along-track acceleration feed-forward
};

// The linear velocity profile with constant acceleration: v(t) = min(a t, v_net) (inactive: 0).
AlongTrackSetpoint along_track_setpoint(const AlongTrackPlan& plan, const AlongTrackState& s);

// Advances the profile time by dt.
inline void along_track_step(AlongTrackState& s, double dt) {
  if (s.active) s.t += dt;
}

// Net along-track position of the plan at profile time t (closed form, for tests and logs).
double along_track_position(const AlongTrackPlan& plan, double t);

// ---- Mission velocity (8.9) ----------------------------------------------------------------

// Common mission setpoint for both multirotors of the formation, in {n}.
struct MissionSetpoint {
  Vec3 v = Vec3::Zero();  // m/s, v_d^n
  Vec3 a = Vec3::Zero();  // m/s^2, acceleration feed-forward
};

// (8.9) v_d^n = (R_n^p)^T v_d^p = R_p^n [v_{d,x}^p, (v_d^{p*})^T]^T; the same for [a_x, x''].
inline MissionSetpoint mission_setpoint(const VirtualRunway& rw, const AlongTrackSetpoint& along,
                                        const Vec2& v_cross, const Vec2& a_cross) {
  const Mat3 r = runway_rotation(rw);
  return {r * Vec3(along.v, v_cross.x(), v_cross.y()), r * Vec3(along.a, a_cross.x(), a_cross.y())};
}

}  // namespace slung
