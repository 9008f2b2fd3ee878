// Saturated fourth-order reference model (3.71)-(3.75) with the corrected linear part (3.70):
// x'''' + 4 z w x''' + (2 + 4 z^2) w^2 x'' + 4 z w^3 x' + w^4 x = w^4 x_d, realized as a cascade
// whose velocity, acceleration and jerk commands are saturated by vector norm.
// Units: m, m/s, m/s^2, m/s^3 in {n}.
#pragma once

#include <Eigen/Core>

namespace slung {

struct ReferenceModelParams {
  double omega = 2.5;   // rad/s
  double zeta = 1.5;    // >= 1.5 keeps the velocity loop of the cascade non-oscillatory
  double v_max = 4.0;   // m/s
  double a_max = 7.0;   // m/s^2
  double j_max = 10.0;  // m/s^3
};

struct ReferenceState {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // r
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // r'
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // r''
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  // r'''
};

// Cascade gains k1..k4 from the coefficients of (3.70).
Eigen::Vector4d reference_gains(const ReferenceModelParams& p);

// Advances the reference model by dt (s) toward x_d with RK4 (saturations inside).
void reference_advance(const ReferenceModelParams& p, ReferenceState& s, const Eigen::Vector3d& x_d,
                       double dt);

// Saturation by norm: v scaled so |v| <= limit.
inline Eigen::Vector3d sat_norm(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}

}  // namespace slung
