// Virtual runway of Sections 8.2.4 and 8.3 (Figure 8.4): the path frame {p} at constant altitude,
// with origin p_{p/n}^n and heading psi, R_p^n = R_z(psi). x_p is the along-track distance (in
// the direction the fixed-wing flies), y_p the cross-track offset (positive to the right), z_p
// down relative to the runway altitude. The cross-track plane {p*} is the (y_p, z_p) plane.
// The fence (the operator's safety area, Figure 8.12) is a box of the given width and height
// centred on the runway centreline, in which the net is kept. r_c is the along-track position
// of the recovery point.
// Units: m, m/s, rad.
#pragma once

#include <array>

#include "slung/math/rotation.hpp"

namespace slung {

using Vec2 = Eigen::Vector2d;

struct RunwayFence {
  double width = 20.0;   // m, total lateral extent: |y_p| <= width / 2
  double height = 10.0;  // m, total vertical extent: |z_p| <= height / 2
};

struct VirtualRunway {
  Vec3 origin = Vec3::Zero();  // p_{p/n}^n, m (its z sets the runway altitude, h = -z)
  double heading = 0.0;        // psi, rad from North
  double r_c = 100.0;          // m, along-track position of the recovery point
  double length = 200.0;       // m, runway length (the along-track profile must end before it)
  RunwayFence fence;
};

// R_p^n = R_z(psi).
inline Mat3 runway_rotation(const VirtualRunway& rw) {
  return Eigen::AngleAxisd(rw.heading, Vec3::UnitZ()).toRotationMatrix();
}

// p^p = (R_p^n)^T (p^n - p_{p/n}^n).
inline Vec3 runway_from_ned(const VirtualRunway& rw, const Vec3& p_n) {
  return runway_rotation(rw).transpose() * (p_n - rw.origin);
}
// p^n = R_p^n p^p + p_{p/n}^n.
inline Vec3 runway_to_ned(const VirtualRunway& rw, const Vec3& p_p) {
  return runway_rotation(rw) * p_p + rw.origin;
}
// Free vectors (velocities, accelerations): v^p = (R_p^n)^T v^n, v^n = R_p^n v^p.
inline Vec3 runway_vector_from_ned(const VirtualRunway& rw, const Vec3& v_n) {
  return runway_rotation(rw).transpose() * v_n;
}
inline Vec3 runway_vector_to_ned(const VirtualRunway& rw, const Vec3& v_p) {
  return runway_rotation(rw) * v_p;
}

// The cross-track map {p} -> {p*}: p^{p*} = p^p_{2:3} = [y_p, z_p].
inline Vec2 cross_track(const Vec3& p_p) {
  return p_p.tail<2>();
}

// Recovery point r_c in {n} (on the centreline, at runway altitude).
inline Vec3 runway_recovery_point(const VirtualRunway& rw) {
  return runway_to_ned(rw, Vec3(rw.r_c, 0.0, 0.0));
}

// A cross-track position clamped to the fence, with a flag per axis telling if it was clamped.
struct FenceClamp {
  Vec2 p = Vec2::Zero();
  std::array<bool, 2> clamped{false, false};
};
inline FenceClamp clamp_to_fence(const RunwayFence& f, const Vec2& q) {
  FenceClamp c;
  const double lim[2] = {0.5 * f.width, 0.5 * f.height};
  for (int i = 0; i < 2; ++i) {
    c.p(i) = std::clamp(q(i), -lim[i], lim[i]);
    c.clamped[static_cast<std::size_t>(i)] = q(i) != c.p(i);
  }
  return c;
}

// A runway aligned with a fixed-wing leg (start -> end, in {n}; the leg's z is its altitude):
// heading along the leg; the recovery point on the leg at recovery_fraction of its length; the
// origin (where the net waits, the start of the runway) r_c metres before it, so that the
// recovery point is at x_p = r_c; runway length `length` from the origin.
VirtualRunway runway_along_leg(const Vec3& start_n, const Vec3& end_n, double recovery_fraction,
                               double r_c, double length, const RunwayFence& fence);

}  // namespace slung
