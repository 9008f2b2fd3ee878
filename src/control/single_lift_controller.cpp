#include "slung/control/single_lift_controller.hpp"

#include <cmath>
#include <numbers>

namespace slung {

double pendulum_omega_n(const Ch3ControllerParams& p) {
  return std::sqrt(p.backstepping.model.g / p.backstepping.model.L);
}

void ch3_init(const Ch3ControllerParams& p, Ch3ControllerState& s, const Eigen::Vector3d& p0,
              double dt) {
  s = Ch3ControllerState{};
  s.ref.x = p0;
  s.x_d = p0;
  Xi xi0 = Xi::Zero();
  xi0.head<3>() = p0;
  s.xi_raw = s.xi_I = s.xi = xi0;
  const double wn = pendulum_omega_n(p);
  s.shaper.init({wn, p.shaper_zeta}, dt, xi0);
  DelayedFeedbackParams fb = p.feedback;
  fb.omega_d = wn * std::sqrt(1.0 - p.shaper_zeta * p.shaper_zeta);
  fb.length = p.backstepping.model.L;
  s.feedback.init(fb, dt);
  s.sigmoid.init(p.sigmoid, dt);
}

namespace {

// Desired position x_d(t) of the trajectory source; advances the waypoint index.
Eigen::Vector3d trajectory_target(const TrajectoryParams& tp, Ch3ControllerState& s, double t,
                                  double dt) {
  if (tp.kind == TrajectoryParams::Kind::kFigure8) {
    const Figure8& f = tp.figure8;
    const double tau = std::clamp(t - f.start, 0.0, f.laps * f.period);
    const double w = 2.0 * std::numbers::pi / f.period;
    return f.center +
           Eigen::Vector3d(f.a * std::sin(w * tau), 0.5 * f.b * std::sin(2 * w * tau), 0);
  }
  if (tp.waypoints.empty()) return s.x_d;
  const Waypoint& wp = tp.waypoints[s.wp_index];
  const bool arrived = (s.ref.x - wp.p).norm() < tp.accept_radius && s.ref.v.norm() < 0.05;
  if (arrived && s.wp_hold_left < 0.0) s.wp_hold_left = wp.hold;
  if (s.wp_hold_left >= 0.0) {
    s.wp_hold_left -= dt;
    if (s.wp_hold_left < 0.0 && s.wp_index + 1 < tp.waypoints.size()) {
      ++s.wp_index;
      s.wp_hold_left = -1.0;
    } else if (s.wp_hold_left < 0.0) {
      s.wp_hold_left = 0.0;  // last waypoint: stay
    }
  }
  return tp.waypoints[s.wp_index].p;
}

}  // namespace

Eigen::Vector3d ch3_update(const Ch3ControllerParams& p, Ch3ControllerState& s,
                           const SingleLiftMeasurement& m, double t, double dt) {
  // Reference model output at this instant: xi_raw = [r, r', r''].
  s.xi_raw << s.ref.x, s.ref.v, s.ref.a;
  s.ref_j = s.ref.j;
  // (3.79) input shaping of (r, r', r'').
  s.xi_I = p.shaper_enabled ? s.shaper.update(s.xi_raw) : s.xi_raw;
  // (3.80)-(3.82) delayed feedback of the measured load angles.
  s.xi_D = p.feedback_enabled
               ? s.feedback.update(Eigen::Vector4d(m.phi_L, m.theta_L, m.dphi_L, m.dtheta_L))
               : Xi::Zero();
  // (3.83)-(3.85) gain from the recent shaped reference accelerations (Figure 3.14).
  const double S = s.sigmoid.update(s.xi_I.tail<3>().norm());
  s.gain = p.feedback_enabled ? (p.sigmoid_enabled ? S : 1.0) : 0.0;
  s.xi = s.xi_I + s.gain * s.xi_D;
  // (3.57) tracking of the composed reference.
  const BacksteppingInput in{m.p,           m.v,        m.phi_L,        m.theta_L,
                             m.dphi_L,      m.dtheta_L, s.xi.head<3>(), s.xi.segment<3>(3),
                             s.xi.tail<3>()};
  s.F = backstepping_update(p.backstepping, s.bs, in, dt);
  // Advance the trajectory source and the reference model to the next instant.
  s.x_d = trajectory_target(p.trajectory, s, t, dt);
  reference_advance(p.reference, s.ref, s.x_d, dt);
  return s.F;
}

}  // namespace slung
