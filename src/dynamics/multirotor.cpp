#include "slung/dynamics/multirotor.hpp"

#include <algorithm>
#include <cmath>

namespace slung {

AutopilotSetpoint autopilot_setpoint(const AutopilotParams& ap, const MultirotorParams& mr,
                                     const Vec3& F_d, double yaw_d) {
  AutopilotSetpoint sp;
  Vec3 F = F_d;
  // Never command a downward or zero thrust axis: keep at least the minimum thrust upward.
  const double up = std::max(-F.z(), mr.thrust_min);
  F.z() = -up;
  // Tilt limit: |F_h| <= tan(tilt_max) * |F_z|.
  const double h = F.head<2>().norm();
  const double h_max = std::tan(ap.tilt_max) * up;
  if (h > h_max && h > 0.0) F.head<2>() *= h_max / h;
  // Thrust magnitude limit, keeping the direction.
  if (F.norm() > mr.thrust_max) F *= mr.thrust_max / F.norm();
  sp.force = F;
  // (3.24)-(3.26): the force rotated into the yaw frame, F^b = Rz(yaw)^T F.
  const double cy = std::cos(yaw_d), sy = std::sin(yaw_d);
  const Vec3 Fb(cy * F.x() + sy * F.y(), -sy * F.x() + cy * F.y(), F.z());
  // Exact solution of (3.24)-(3.26) with T = |F|: th = atan2(-Fx, -Fz), ph = asin(Fy / T).
  const double theta_d = std::atan2(-Fb.x(), -Fb.z());
  const double phi_d = std::atan2(Fb.y(), std::hypot(Fb.x(), Fb.z()));
  sp.q_d = quat_from_euler(phi_d, theta_d, yaw_d);
  return sp;
}

double autopilot_thrust(const MultirotorParams& mr, const AutopilotSetpoint& sp, const Quat& q) {
  // (5.4): the body z axis in {n} is R e3; its z component is cos th cos ph.
  const double czz = (q * Vec3::UnitZ()).z();
  const double T = czz > 0.2 ? -sp.force.z() / czz : -sp.force.z() / 0.2;
  return std::clamp(T, mr.thrust_min, mr.thrust_max);
}

Vec3 autopilot_torque(const AutopilotParams& ap, const MultirotorParams& mr, const Quat& q,
                      const Vec3& omega, const Quat& q_d) {
  const Vec3 e = attitude_error(q, q_d);
  const double wn = ap.bandwidth;
  const Vec3 alpha = wn * wn * e - 2.0 * ap.damping * wn * omega;
  const Vec3 Iw = mr.inertia.cwiseProduct(omega);
  return mr.inertia.cwiseProduct(alpha) + omega.cross(Iw);
}

}  // namespace slung
