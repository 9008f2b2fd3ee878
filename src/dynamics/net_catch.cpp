#include "slung/dynamics/net_catch.hpp"

namespace slung {

NetRectangle net_from_top_corners(const Vec3& top1_n, const Vec3& top2_n, double width,
                                  double height) {
  NetRectangle net;
  const Vec3 span = top2_n - top1_n;
  net.u = span.norm() > 1e-9 ? Vec3(span.normalized()) : Vec3(Vec3::UnitY());
  // Down (+z in NED) with its component along u removed: the net hangs in the vertical plane
  // through the top edge.
  Vec3 w = Vec3::UnitZ() - net.u.z() * net.u;
  net.w = w.norm() > 1e-9 ? Vec3(w.normalized()) : Vec3(Vec3::UnitX());
  net.centre = 0.5 * (top1_n + top2_n) + 0.5 * height * net.w;
  net.width = width;
  net.height = height;
  return net;
}

NetRectangle net_from_pose(const Vec3& centre_n, const Mat3& r_n_net, double width, double height) {
  return {centre_n, r_n_net.col(1), r_n_net.col(2), width, height};
}

const char* catch_outcome_name(CatchOutcome c) {
  switch (c) {
    case CatchOutcome::kNone:
      return "none";
    case CatchOutcome::kCatch:
      return "catch";
    case CatchOutcome::kMiss:
      return "miss";
  }
  return "unknown";
}

CatchResult detect_net_crossing(const NetRectangle& net0, const NetRectangle& net1, const Vec3& q0,
                                const Vec3& q1) {
  CatchResult res;
  // Signed distances to the plane at the two steps, each against the net of its own step.
  const double s0 = net0.normal().dot(q0 - net0.centre);
  const double s1 = net1.normal().dot(q1 - net1.centre);
  const bool crossed = (s0 > 0.0 && s1 <= 0.0) || (s0 < 0.0 && s1 >= 0.0);
  if (!crossed) return res;
  // Linear interpolation of the signed distance: zero at fraction f.
  const double f = s0 / (s0 - s1);
  res.fraction = f;
  const Vec3 c = (1.0 - f) * net0.centre + f * net1.centre;
  const Vec3 u = ((1.0 - f) * net0.u + f * net1.u).normalized();
  Vec3 w = (1.0 - f) * net0.w + f * net1.w;
  w = (w - w.dot(u) * u).normalized();
  res.point_n = (1.0 - f) * q0 + f * q1;
  const Vec3 r = res.point_n - c;
  res.hit = Vec2(u.dot(r), w.dot(r));
  const double hw = 0.5 * ((1.0 - f) * net0.width + f * net1.width);
  const double hh = 0.5 * ((1.0 - f) * net0.height + f * net1.height);
  const double dy = hw - std::abs(res.hit.x()), dz = hh - std::abs(res.hit.y());
  res.centre_distance = res.hit.norm();
  if (dy >= 0.0 && dz >= 0.0) {
    res.outcome = CatchOutcome::kCatch;
    res.edge_distance = std::min(dy, dz);
  } else {
    // Outside: minus the Euclidean distance to the rectangle.
    res.outcome = CatchOutcome::kMiss;
    res.edge_distance = -Vec2(std::max(-dy, 0.0), std::max(-dz, 0.0)).norm();
  }
  return res;
}

}  // namespace slung
