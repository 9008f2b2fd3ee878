#include "slung/guidance/virtual_runway.hpp"

namespace slung {

VirtualRunway runway_along_leg(const Vec3& start_n, const Vec3& end_n, double recovery_fraction,
                               double r_c, double length, const RunwayFence& fence) {
  const Vec3 delta = end_n - start_n;
  const Vec3 d = Vec3(delta.x(), delta.y(), 0.0).normalized();
  // Recovery point on the leg (altitude interpolated along it), origin r_c before it.
  const Vec3 rc_n = start_n + recovery_fraction * delta;
  VirtualRunway rw;
  rw.heading = std::atan2(d.y(), d.x());
  rw.origin = rc_n - r_c * d;
  rw.r_c = r_c;
  rw.length = length;
  rw.fence = fence;
  return rw;
}

}  // namespace slung
