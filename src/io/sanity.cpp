#include "slung/io/sanity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace slung::io {

namespace {

int column(const std::vector<std::string>& cols, const std::string& name) {
  const auto it = std::find(cols.begin(), cols.end(), name);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
}

double norm3(const double* v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

SanityMonitor::SanityMonitor(const scenario::Scenario& s, const std::vector<std::string>& cols)
    : p_(s.sanity) {
  t_col_ = column(cols, "t");
  const std::vector<double> thrust = scenario::thrust_max(s);
  single_lift_ = s.family != "recovery" && s.family != "multibody";
  for (std::size_t k = 0; k < thrust.size(); ++k) {
    Vehicle v;
    v.name = "uav" + std::to_string(k + 1);
    v.p = column(cols, v.name + ".p.x");
    v.cmd = column(cols, v.name + ".cmd.F.x");
    v.thrust_max = thrust[k];
    uavs_.push_back(v);
    bodies_.push_back({v.name, column(cols, v.name + ".p.z")});
  }
  for (const char* b : {"load", "net"})
    if (const int z = column(cols, std::string(b) + ".p.z"); z >= 0) bodies_.push_back({b, z});
  if (single_lift_) ref_ = column(cols, "ref.p.x");
}

bool SanityMonitor::fail(const std::string& kind, double t, std::string msg) {
  kind_ = kind;
  t_fail_ = t;
  error_ = fmt::format("{} at t = {} s", msg, t);
  return false;
}

bool SanityMonitor::check(const double* row) {
  if (!p_.enabled || !error_.empty()) return error_.empty();
  const double t = t_col_ >= 0 ? row[t_col_] : 0.0;
  // The lowest body at the start: the reference for a fall.
  if (!started_) {
    started_ = true;
    z_start_ = -1e300;
    for (const Body& b : bodies_)
      if (b.z >= 0) z_start_ = std::max(z_start_, row[b.z]);
  }
  for (const Body& b : bodies_) {
    if (b.z < 0) continue;
    const double z = row[b.z];
    if (std::isfinite(p_.ground_z_m) && z > p_.ground_z_m)
      return fail("ground", t,
                  fmt::format("{} is below the ground (z = {:.3g} m > sanity.ground_z_m = {} m)",
                              b.name, z, p_.ground_z_m));
    if (z - z_start_ > p_.max_fall_m)
      return fail("fall", t,
                  fmt::format("{} fell {:.4g} m below the lowest start height (sanity.max_fall_m "
                              "= {} m)",
                              b.name, z - z_start_, p_.max_fall_m));
  }
  // Collisions: centres closer than min_separation_m.
  for (std::size_t i = 0; i < uavs_.size(); ++i)
    for (std::size_t j = i + 1; j < uavs_.size(); ++j) {
      if (uavs_[i].p < 0 || uavs_[j].p < 0) continue;
      const double* a = row + uavs_[i].p;
      const double* b = row + uavs_[j].p;
      const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
      const double dist = norm3(d);
      if (dist < p_.min_separation_m)
        return fail("collision", t,
                    fmt::format("{} and {} collided ({:.3g} m apart < sanity.min_separation_m = {} "
                                "m)",
                                uavs_[i].name, uavs_[j].name, dist, p_.min_separation_m));
    }
  // Commanded force beyond max_command_ratio x thrust_max, for hold_s.
  for (Vehicle& v : uavs_) {
    if (v.cmd < 0) continue;
    const double f = norm3(row + v.cmd), bound = p_.max_command_ratio * v.thrust_max;
    if (!(f > bound)) {
      v.over_cmd_since = -1;
      continue;
    }
    if (v.over_cmd_since < 0) v.over_cmd_since = t;
    if (t - v.over_cmd_since >= p_.hold_s)
      return fail("command", t,
                  fmt::format("{}'s commanded force has been over {} x thrust_max = {:.4g} N for "
                              "{} s (now {:.3g} N; sanity.max_command_ratio)",
                              v.name, p_.max_command_ratio, bound, p_.hold_s, f));
  }
  // Single lift: tracking of the reference, for hold_s.
  if (ref_ >= 0 && uavs_[0].p >= 0) {
    const double* a = row + uavs_[0].p;
    const double* r = row + ref_;
    const double d[3] = {a[0] - r[0], a[1] - r[1], a[2] - r[2]};
    const double e = norm3(d);
    if (!(e > p_.max_tracking_error_m)) {
      over_track_since_ = -1;
    } else {
      if (over_track_since_ < 0) over_track_since_ = t;
      if (t - over_track_since_ >= p_.hold_s)
        return fail("tracking", t,
                    fmt::format("uav1 has been over {} m from its reference for {} s (now {:.3g} "
                                "m; sanity.max_tracking_error_m)",
                                p_.max_tracking_error_m, p_.hold_s, e));
    }
  }
  return true;
}

}  // namespace slung::io
