// Chapter 6 path generation (6.51)-(6.56): a desired load path p_L(gamma) parameterised by arc
// length gamma (m), a speed profile v_L(gamma), and for each vehicle a path that keeps it at
// fixed spherical coordinates (mu_i, l_i, L_i) in a load frame {l} that turns with the path
// tangent and tilts so that its z axis lies along the effective gravity g e3 - a_L felt by the
// load (equal wire tensions). Frames {n} NED; angles rad; lengths m.
#pragma once

#include <vector>

#include "slung/guidance/speed_profile.hpp"
#include "slung/math/rotation.hpp"

namespace slung {

enum class LoadPathKind { kLine, kCircle };

struct LoadPathParams {
  LoadPathKind kind = LoadPathKind::kCircle;
  // Line: p_L(s) = origin + s (cos heading, sin heading, 0).
  // Circle: centre origin, radius, p_L(s) = origin + R (cos b, sin b, 0), b = heading + turn s/R
  // (turn +1 = clockwise seen from above = to the right in NED).
  Vec3 origin = Vec3(0, 0, -10);
  double radius = 10.0;  // m
  double heading = 0.0;  // line direction / circle start angle b0 (rad)
  double turn = 1.0;     // +1 or -1
};

struct FormationPathParams {
  LoadPathParams path;
  SpeedProfileParams speed;
  std::vector<double> mu, l, length;  // (6.51) per vehicle: elevation, azimuth (rad), wire (m)
  bool tilt = true;                   // (6.54)-(6.55) tilt {l} with the load acceleration
  double g = 9.81;
};

// The desired load path and its arc-length derivatives.
struct LoadPathPoint {
  Vec3 p = Vec3::Zero(), p_s = Vec3::Zero(), p_ss = Vec3::Zero();
};
LoadPathPoint load_path(const LoadPathParams& p, double s);

// The desired path of vehicle i at gamma, its first two gamma-derivatives, the yaw reference
// psi_d (6.53) with its derivative, the speed profile and the load frame.
struct FormationPathPoint {
  Vec3 p = Vec3::Zero(), p_g = Vec3::Zero(), p_gg = Vec3::Zero();  // m, m/m, 1/m
  double psi = 0.0, psi_g = 0.0;                                   // rad, rad/m
  SpeedSample speed;
  double phi_l = 0.0, theta_l = 0.0;  // (6.54), (6.55) tilt of {l} (rad)
  Mat3 R_l = Mat3::Identity();        // (6.52) {l} -> {n}
  Vec3 a_load = Vec3::Zero();         // acceleration of the load along the path (m/s^2)
};
// vehicle i = -1 gives the load path itself (rho = 0).
FormationPathPoint formation_path(const FormationPathParams& p, int i, double gamma);

// (6.51) the vehicle's offset in {l}: R_z(l) R_y(mu) [L, 0, 0]^T.
Vec3 formation_offset(double mu, double l, double length);

}  // namespace slung
