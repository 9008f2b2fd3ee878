#include "slung/dynamics/fixed_wing.hpp"

#include <numbers>

#include "slung/sim/integrators.hpp"

namespace slung {

namespace {

using FwX = Eigen::Matrix<double, 7, 1>;  // p (3), V, chi, gamma, phi

// Horizontal unit direction of a leg and its right-hand normal (NED: right of North is East).
void leg_axes(const FlightLeg& leg, Eigen::Vector2d& d, Eigen::Vector2d& r, double& length) {
  const Eigen::Vector2d delta = (leg.end - leg.start).head<2>();
  length = delta.norm();
  d = length > 1e-9 ? Eigen::Vector2d(delta / length) : Eigen::Vector2d(1.0, 0.0);
  r = Eigen::Vector2d(-d.y(), d.x());
}

}  // namespace

Vec3 fixed_wing_air_velocity(const FixedWingState& s) {
  const double cg = std::cos(s.gamma);
  return s.airspeed * Vec3(cg * std::cos(s.chi), cg * std::sin(s.chi), -std::sin(s.gamma));
}

void fixed_wing_step(const FixedWingParams& prm, FixedWingState& s, const FixedWingCommand& cmd,
                     const Vec3& wind_n, double dt) {
  const double v_c = std::clamp(cmd.airspeed, prm.airspeed_min, prm.airspeed_max);
  const double phi_c = std::clamp(cmd.bank, -prm.bank_max, prm.bank_max);
  FwX x;
  x << s.p, s.airspeed, s.chi, s.gamma, s.phi;
  const auto f = [&](double, const FwX& y, FwX& dy) {
    const double v = std::max(y(3), 1.0);
    const double chi = y(4), gam = y(5), phi = y(6);
    // Climb-rate command -> flight-path-angle command, h' = V sin(gamma).
    const double gamma_c = std::clamp(std::asin(std::clamp(cmd.climb_rate / v, -1.0, 1.0)),
                                      -prm.gamma_max, prm.gamma_max);
    // Kinematics: p' = V [cos g cos chi, cos g sin chi, -sin g] + wind.
    dy.segment<3>(0) =
        v * Vec3(std::cos(gam) * std::cos(chi), std::cos(gam) * std::sin(chi), -std::sin(gam)) +
        wind_n;
    // First-order airspeed, climb and bank responses.
    dy(3) = (v_c - y(3)) / prm.tau_airspeed;
    // Coordinated turn: chi' = g tan(phi) / V.
    dy(4) = prm.g * std::tan(phi) / v;
    dy(5) = (gamma_c - gam) / prm.tau_gamma;
    dy(6) = (phi_c - phi) / prm.tau_bank;
  };
  rk4_step(f, 0.0, x, dt);
  s.p = x.segment<3>(0);
  s.airspeed = x(3);
  s.chi = std::remainder(x(4), 2.0 * std::numbers::pi);
  s.gamma = x(5);
  s.phi = x(6);
}

FlightPattern rectangular_pattern(const RectanglePatternSpec& spec) {
  const Vec3 d(std::cos(spec.landing_heading), std::sin(spec.landing_heading), 0.0);
  const Vec3 right(-d.y(), d.x(), 0.0);
  const Vec3 side = spec.turn_right ? right : Vec3(-right);
  const Vec3 a(spec.landing_start.x(), spec.landing_start.y(), 0.0);
  const Vec3 b = a + spec.length * d;
  const Vec3 c = b + spec.width * side;
  const Vec3 e = a + spec.width * side;
  FlightPattern pat;
  pat.count = 4;
  pat.landing_leg = 0;
  pat.legs[0] = {a, b, spec.landing_altitude, spec.landing_airspeed};
  pat.legs[1] = {b, c, spec.cruise_altitude, spec.cruise_airspeed};
  pat.legs[2] = {c, e, spec.cruise_altitude, spec.cruise_airspeed};
  pat.legs[3] = {e, a, spec.cruise_altitude, spec.cruise_airspeed};
  return pat;
}

LegEnds landing_leg(const FlightPattern& pattern) {
  const FlightLeg& leg = pattern.legs[static_cast<std::size_t>(pattern.landing_leg)];
  return {Vec3(leg.start.x(), leg.start.y(), -leg.altitude),
          Vec3(leg.end.x(), leg.end.y(), -leg.altitude)};
}

LegErrors leg_errors(const FlightLeg& leg, const Vec3& p_n) {
  Eigen::Vector2d d, r;
  double length = 0.0;
  leg_axes(leg, d, r, length);
  const Eigen::Vector2d rel = (p_n - leg.start).head<2>();
  return {r.dot(rel), d.dot(rel), length};
}

double l1_lateral_acceleration(const FixedWingAutopilotParams& prm, const FlightLeg& leg,
                               const FixedWingNavEstimate& nav) {
  Eigen::Vector2d d, r;
  double length = 0.0;
  leg_axes(leg, d, r, length);
  const Eigen::Vector2d v = nav.v_ground.head<2>();
  const double speed = std::max(v.norm(), 1.0);
  // L1 distance from the period and damping (Park, Deyst, How 2004; ArduPilot AP_L1).
  const double l1 = std::max(prm.l1_min, prm.l1_period * prm.l1_damping * speed / std::numbers::pi);
  const Eigen::Vector2d rel = (nav.p - leg.start).head<2>();
  const double e = r.dot(rel), s = d.dot(rel);
  // Reference point: where the circle of radius L1 about the vehicle cuts the leg, ahead; if the
  // leg is farther than L1, the foot of the perpendicular (eta near 90 deg: full turn toward it).
  const double ahead = std::abs(e) < l1 ? std::sqrt(l1 * l1 - e * e) : 0.0;
  const Eigen::Vector2d l1_vec = leg.start.head<2>() + (s + ahead) * d - nav.p.head<2>();
  // eta: signed angle from the ground velocity to the L1 vector (positive = to the right).
  const Eigen::Vector2d v_dir = v.norm() > 1e-6 ? Eigen::Vector2d(v / v.norm()) : d;
  double eta = std::atan2(v_dir.x() * l1_vec.y() - v_dir.y() * l1_vec.x(), v_dir.dot(l1_vec));
  eta = std::clamp(eta, -0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
  // a_cmd = 2 V^2 / L1 sin(eta).
  return 2.0 * speed * speed / l1 * std::sin(eta);
}

FixedWingCommand fixed_wing_autopilot(const FixedWingAutopilotParams& prm,
                                      const FlightPattern& pattern, FixedWingAutopilotState& st,
                                      const FixedWingNavEstimate& nav) {
  FixedWingCommand cmd;
  if (pattern.count <= 0) return cmd;
  st.leg = std::clamp(st.leg, 0, pattern.count - 1);
  // Leg switching: take the next leg within switch_distance of this one's end.
  {
    const FlightLeg& leg = pattern.legs[static_cast<std::size_t>(st.leg)];
    const LegErrors le = leg_errors(leg, nav.p);
    if (le.along_track >= le.length - prm.switch_distance) st.leg = (st.leg + 1) % pattern.count;
  }
  const FlightLeg& leg = pattern.legs[static_cast<std::size_t>(st.leg)];
  // Lateral: L1 acceleration -> coordinated-turn bank, phi_c = atan(a / g).
  const double a = l1_lateral_acceleration(prm, leg, nav);
  cmd.bank = std::clamp(std::atan(a / prm.g), -prm.bank_max, prm.bank_max);
  // Vertical: proportional altitude loop on the estimate, climb and sink limited.
  const double h = -nav.p.z();
  cmd.climb_rate =
      std::clamp(prm.k_altitude * (leg.altitude - h), -prm.sink_rate_max, prm.climb_rate_max);
  cmd.airspeed = leg.airspeed;
  return cmd;
}

}  // namespace slung
