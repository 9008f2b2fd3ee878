// Catch geometry for the net recovery (Chapter 8): the net as a 5 x 3 m rectangle (Section
// 8.4.3) hanging below the two multirotors' cable attachments, and the test whether the
// fixed-wing, between two consecutive steps, crossed the net plane inside the rectangle (catch)
// or outside it (miss).
// Frames: {n} NED; the net frame has its origin at the rectangle's centre, u along the width
// (from attachment 1 to attachment 2), w along the height (downward in the net plane), and the
// normal n = u x w. Net coordinates of a point in the plane: (y, z) = (u . r, w . r), m.
#pragma once

#include "slung/guidance/virtual_runway.hpp"

namespace slung {

struct NetRectangle {
  Vec3 centre = Vec3::Zero();  // m, {n}
  Vec3 u = Vec3::UnitY();      // unit, along the width
  Vec3 w = Vec3::UnitZ();      // unit, along the height (down the net)
  double width = 5.0;          // m
  double height = 3.0;         // m
  Vec3 normal() const { return u.cross(w); }
};

// Net hanging from its two top corners (the cable attachments, {n}): u from top1 to top2, w the
// downward vertical made orthogonal to u, centre half a height below the middle of the top edge.
// The rectangle is `width` wide (centred between the attachments, whatever their distance).
NetRectangle net_from_top_corners(const Vec3& top1_n, const Vec3& top2_n, double width = 5.0,
                                  double height = 3.0);

// Net from a rigid net body's pose: centre p_n (the rectangle's centre) and rotation R ({net} ->
// {n}) whose y axis runs along the width and z axis down the net (x is the normal).
NetRectangle net_from_pose(const Vec3& centre_n, const Mat3& r_n_net, double width = 5.0,
                           double height = 3.0);

enum class CatchOutcome { kNone, kCatch, kMiss };
const char* catch_outcome_name(CatchOutcome c);

struct CatchResult {
  CatchOutcome outcome = CatchOutcome::kNone;
  double fraction = 0.0;         // in [0, 1]: where between the two steps the plane was crossed
  Vec2 hit = Vec2::Zero();       // m, crossing point in net coordinates (y along u, z along w)
  double edge_distance = 0.0;    // m, distance to the nearest edge (> 0 inside, < 0 outside)
  double centre_distance = 0.0;  // m, |hit|: distance from the net centre (the miss distance)
  Vec3 point_n = Vec3::Zero();   // m, crossing point in {n}
};

// Did the segment q0 -> q1 (fixed-wing positions at two consecutive steps, {n}) cross the net
// plane? The net may move between the steps (net0 at the first, net1 at the second): the signed
// distances to the plane are interpolated linearly and the crossing point is expressed in the
// net frame interpolated at the crossing. Crossing in either direction counts; a segment lying
// in the plane does not.
CatchResult detect_net_crossing(const NetRectangle& net0, const NetRectangle& net1, const Vec3& q0,
                                const Vec3& q1);
inline CatchResult detect_net_crossing(const NetRectangle& net, const Vec3& q0, const Vec3& q1) {
  return detect_net_crossing(net, net, q0, q1);
}

}  // namespace slung
