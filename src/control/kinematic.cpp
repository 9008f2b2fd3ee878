#include "slung/control/kinematic.hpp"

#include <cmath>
#include <numbers>

namespace slung {

WireAngles wire_angles(const Eigen::Vector3d& xbar) {
  WireAngles a;
  const double rho = std::hypot(xbar.x(), xbar.y());
  a.mu = std::atan2(-xbar.z(), rho);     // (5.16)
  a.l = std::atan2(xbar.y(), xbar.x());  // (5.17), 0 when vertical
  a.d = xbar.norm();
  return a;
}

Eigen::Vector3d load_force(double tension, const WireAngles& a) {
  // (5.8): along the wire, from the vehicle toward the load.
  const double cm = std::cos(a.mu), sm = std::sin(a.mu);
  return tension * Eigen::Vector3d(-std::cos(a.l) * cm, -std::sin(a.l) * cm, sm);
}

double wrap_angle(double a) {
  const double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a <= 0) a += two_pi;
  return a - std::numbers::pi;
}

Eigen::Vector3d kinematic_reference(const KinematicParams& p, int j, KinematicVehicleState& s,
                                    const KinematicInput& in, double t, double dt) {
  const WireAngles& w = in.wire;
  s.mu_err = p.mu_d[j] - w.mu;
  s.l_err = wrap_angle(p.l_d[j] - w.l);
  // (5.11)/(5.12): v = R_l [k1 mu_err, -k2 l_err, 0]. The columns of R_l used are
  // x_l = d xbar/d mu / d = e_mu and y_l = -e_l with e_l = d xbar/d l / (d cos mu), so that
  // mu' = k1 mu_err / d and l' = k2 l_err / (d cos mu): both errors decay (docs/seed-notes.md).
  const double cm = std::cos(w.mu), sm = std::sin(w.mu), cl = std::cos(w.l), sl = std::sin(w.l);
  const Eigen::Vector3d e_mu(-sm * cl, -sm * sl, -cm), e_l(-sl, cl, 0.0);
  Eigen::Vector3d v = p.k1 * s.mu_err * e_mu + p.k2 * s.l_err * e_l;
  if (v.norm() > p.v_max) v *= p.v_max / v.norm();
  // Section 5.2.3: v_dp = K_l (eta_ld - eta_l), the load position estimated from the own
  // position and the measured wire; limited in speed and rate so the formation term dominates.
  s.transporting = p.transport && t >= p.transport_start;
  if (s.transporting) {
    const Eigen::Vector3d xbar = w.d * Eigen::Vector3d(cm * cl, cm * sl, -sm);
    Eigen::Vector3d target = p.K_l * (p.load_target - (in.p - xbar));
    if (target.norm() > p.transport_speed_max) target *= p.transport_speed_max / target.norm();
    Eigen::Vector3d dv = target - s.v_p;
    const double lim = p.transport_accel_max * dt;
    if (dv.norm() > lim) dv *= lim / dv.norm();
    s.v_p += dv;
  }
  v += s.v_p;
  return v;
}

Eigen::Vector3d kinematic_update(const KinematicParams& p, int j, KinematicVehicleState& s,
                                 const KinematicInput& in, double t, double dt) {
  const Eigen::Vector3d v_d = kinematic_reference(p, j, s, in, t, dt);
  // v_d' by a backward difference of the reference (zero on the first update).
  const Eigen::Vector3d v_d_dot =
      s.started ? Eigen::Vector3d((v_d - s.v_d_prev) / dt) : Eigen::Vector3d::Zero();
  s.v_d_prev = v_d;
  s.v_d = v_d;
  s.started = true;
  // (5.10) alpha = m v_d' + Kp (v_d - v) + Kd (v_d' - v').
  const Eigen::Vector3d alpha =
      in.mass * v_d_dot + p.Kp.cwiseProduct(v_d - in.v) + p.Kd.cwiseProduct(v_d_dot - in.a);
  // (5.9) tau = -F_g - F_l + alpha, F_g = m g e3 in NED.
  return Eigen::Vector3d(0, 0, -in.mass * p.g) - load_force(in.tension, in.wire) + alpha;
}

}  // namespace slung
