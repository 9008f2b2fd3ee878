// The run-time sanity bounds of a scenario (the `sanity:` section, every family): a run that
// passes one ends with status "failed", the reason and the time (io/sanity.hpp). Units SI;
// heights are NED z (positive down).
#pragma once

#include <limits>

#include "slung/scenario/reader.hpp"

namespace slung::scenario {

struct SanityParams {
  bool enabled = true;
  // A multirotor, the load or the net lower than this below the lowest of them at the start
  // (m): it fell (no bundled scenario descends more than 12.4 m).
  double max_fall_m = 100.0;
  // NED z of the ground (m), when the scenario has one: a body below it fails at once.
  double ground_z_m = std::numeric_limits<double>::quiet_NaN();
  // A commanded force |cmd.F| over this many times the vehicle's thrust_max, for hold_s
  // (bundled: at most 15 x, for at most 0.06 s above 10 x).
  double max_command_ratio = 10.0;
  // Single lift: |uav1.p - ref.p| over this (m) for hold_s (bundled: at most 3.3 m).
  double max_tracking_error_m = 20.0;
  // Two multirotors' centres closer than this (m): a collision, at once (bundled: >= 0.72 m).
  double min_separation_m = 0.2;
  double hold_s = 1.0;
};

// Reads the section (absent: the defaults) and records it in the resolved scenario.
void read_sanity(Section s, SanityParams& p);

}  // namespace slung::scenario
