// slung's frames to ROS conventions, in one place (REP 103, REP 105):
//  - world: slung's {n} is NED (x north, y east, z down); ROS's map is ENU (x east, y north,
//    z up), same origin: (n, e, d) -> (e, n, -d);
//  - bodies: slung's are FRD (x forward, y right, z down); ROS's are FLU: (f, r, d) -> (f, -r, -d);
//  - attitudes: R_enu_flu = T R_ned_frd B, with T the world swap and B = diag(1, -1, -1).
// Used by the MCAP output (io/mcap_export.hpp); docs/mcap.md states the same.
#pragma once

#include "slung/math/rotation.hpp"

namespace slung::io::ros {

// A world vector (position m, velocity m/s, force N): NED -> ENU.
inline Vec3 ned_to_enu(const Vec3& v) {
  return {v.y(), v.x(), -v.z()};
}
// A body vector (angular rate rad/s): FRD -> FLU.
inline Vec3 frd_to_flu(const Vec3& v) {
  return {v.x(), -v.y(), -v.z()};
}
// The attitude of a FRD body in NED -> of the FLU body in ENU; w >= 0.
Quat attitude_to_enu_flu(const Mat3& R_ned_frd);
// The same from ZYX Euler angles (roll, pitch, yaw) in NED, as log.csv's ENTITY.att.*.
Quat euler_ned_to_enu_flu(double roll, double pitch, double yaw);

}  // namespace slung::io::ros
