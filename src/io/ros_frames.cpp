#include "slung/io/ros_frames.hpp"

namespace slung::io::ros {

Quat attitude_to_enu_flu(const Mat3& R_ned_frd) {
  // T: NED -> ENU (a swap of x and y and a flip of z); B: FLU -> FRD (flip of y and z).
  Mat3 T;
  T << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Mat3 B = Vec3(1, -1, -1).asDiagonal();
  Quat q(T * R_ned_frd * B);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Quat euler_ned_to_enu_flu(double roll, double pitch, double yaw) {
  // (3.2) R = Rz(yaw) Ry(pitch) Rx(roll), {b} FRD -> {n} NED.
  return attitude_to_enu_flu(rotation_zyx(roll, pitch, yaw));
}

}  // namespace slung::io::ros
