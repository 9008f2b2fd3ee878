// Attitude kinematics. Frames: {n} North-East-Down inertial, {b} body (x forward, z down).
// Euler angles are zyx (roll phi, pitch theta, yaw psi) in radians, as in thesis (3.2)-(3.4).
// Attitude is integrated as a unit quaternion; Euler angles are only reported.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace slung {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// (3.3) skew-symmetric matrix: S(a) b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

// (3.2) rotation {b} -> {n} for zyx Euler angles: R = Rz(psi) Ry(theta) Rx(phi).
inline Mat3 rotation_zyx(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Mat3 r;
  r << cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st,  //
      sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf,   //
      -st, ct * sf, ct * cf;
  return r;
}

// (3.4) T_Theta: Euler-angle rates from body angular rates, Theta' = T(Theta) omega.
inline Mat3 euler_rate_matrix(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), tt = std::tan(theta);
  Mat3 t;
  t << 1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf / ct, cf / ct;
  return t;
}

// zyx Euler angles (roll, pitch, yaw) of a rotation matrix {b} -> {n}.
inline Vec3 euler_zyx(const Mat3& r) {
  const double s = std::clamp(-r(2, 0), -1.0, 1.0);
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(s), std::atan2(r(1, 0), r(0, 0))};
}

inline Quat quat_from_euler(double phi, double theta, double psi) {
  return Quat(Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
              Eigen::AngleAxisd(phi, Vec3::UnitX()));
}

// Quaternion kinematics q' = 1/2 q (x) [0, omega_b], omega in {b}; returned as (w, x, y, z).
inline Eigen::Vector4d quat_derivative(const Eigen::Vector4d& q_wxyz, const Vec3& omega_b) {
  const double w = q_wxyz(0), x = q_wxyz(1), y = q_wxyz(2), z = q_wxyz(3);
  const double p = omega_b.x(), q = omega_b.y(), r = omega_b.z();
  return 0.5 * Eigen::Vector4d(-x * p - y * q - z * r, w * p + y * r - z * q, w * q - x * r + z * p,
                               w * r + x * q - y * p);
}

// Exact rotation by a constant body rate over dt (exponential map), for attitude propagation.
inline Quat quat_integrate(const Quat& q, const Vec3& omega_b, double dt) {
  const double angle = omega_b.norm() * dt;
  if (std::abs(angle) < 1e-15) return q;
  return (q * Quat(Eigen::AngleAxisd(angle, omega_b.normalized()))).normalized();
}

// Attitude error vector (body frame) that rotates q toward q_d; small-angle ~ angle errors.
inline Vec3 attitude_error(const Quat& q, const Quat& q_d) {
  Quat e = q.conjugate() * q_d;
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();
  return 2.0 * e.vec();
}

}  // namespace slung
