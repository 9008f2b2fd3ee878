#include "slung/scenario/sanity.hpp"

#include <cmath>

namespace slung::scenario {

void read_sanity(Section s, SanityParams& p) {
  p.enabled = s.boolean("enabled", p.enabled);
  p.max_fall_m = s.number("max_fall_m", p.max_fall_m, positive());
  // Optional: no ground unless the scenario gives one.
  if (s.has("ground_z_m"))
    p.ground_z_m = s.number("ground_z_m", 0.0);
  else
    s.allow("ground_z_m");
  p.max_command_ratio = s.number("max_command_ratio", p.max_command_ratio, positive());
  p.max_tracking_error_m = s.number("max_tracking_error_m", p.max_tracking_error_m, positive());
  p.min_separation_m = s.number("min_separation_m", p.min_separation_m, non_negative());
  p.hold_s = s.number("hold_s", p.hold_s, non_negative());
  s.finish();
}

}  // namespace slung::scenario
