// Metrics of the net-recovery family (docs/scenarios.md, "model: recovery").
#include <algorithm>
#include <cmath>

#include "slung/control/supervisor.hpp"
#include "slung/guidance/virtual_runway.hpp"
#include "slung/io/metrics.hpp"

namespace slung::io {

Metrics recovery_metrics(const Series& s, const RecoverySim& sim) {
  Metrics r;
  const RecoverySimModel& m = sim.model();
  const RecoveryOutcome& o = sim.state().out;
  const std::vector<double>& t = s["t"];
  const std::size_t n = t.size();
  const double g = m.mb.g;
  r["caught_count"] = o.catches;
  r["miss_count"] = o.misses;
  if (o.first_crossing_centre >= 0) r["crossing_centre_distance_m"] = o.first_crossing_centre;
  if (o.last_miss_centre >= 0) {
    r["miss_distance_m"] = o.last_miss_centre;
    // Where the last miss passed: beside the net (> 0: beyond a side edge) and over or under
    // it (> 0: beyond the top or bottom edge), m.
    r["miss_beside_m"] = std::abs(o.last_miss_hit.x()) - 0.5 * m.net_width;
    r["miss_over_under_m"] = std::abs(o.last_miss_hit.y()) - 0.5 * m.net_height;
  }
  if (m.catch_edge_margin > 0.0) r["weak_point_miss_count"] = o.weak_point_misses;
  if (o.catches > 0) {
    r["catch_time_s"] = o.catch_time;
    r["catch_edge_distance_m"] = o.catch_hit.edge_distance;
    r["catch_centre_distance_m"] = o.catch_hit.centre_distance;
    r["catch_relative_speed_mps"] = o.catch_rel_speed;
    r["catch_net_along_m"] = o.catch_net_along;
    r["catch_net_along_error_m"] = o.catch_net_along - m.runway.r_c;
    r["catch_give_m"] = o.max_stretch;
    // Peak tension per multirotor at impact: the 3 s after the catch.
    for (int k = 0; k < 2; ++k) {
      const std::vector<double>& T = s["cable" + std::to_string(k + 1) + ".tension"];
      double peak = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        if (t[i] >= o.catch_time - 0.05 && t[i] <= o.catch_time + 3.0) peak = std::max(peak, T[i]);
      const std::string u = "uav" + std::to_string(k + 1);
      r[u + "_peak_tension_n"] = peak;
      r[u + "_peak_tension_kg"] = peak / g;
    }
    // Hanging load after the catch: both tensions, mean over the last second (kg-force).
    const std::vector<double>&T1 = s["cable1.tension"], &T2 = s["cable2.tension"];
    double sum = 0.0;
    int cnt = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (t[i] >= t.back() - 1.0) {
        sum += T1[i] + T2[i];
        ++cnt;
      }
    if (cnt > 0 && !sim.state().released) r["hanging_tension_total_kg"] = sum / cnt / g;
  }
  // Time the net centre spent outside the fence (cross-track box), until an abort.
  const std::vector<double>&ny = s["net.cross.y"], &nz = s["net.cross.z"];
  double outside = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    if (o.abort_time >= 0 && t[i] > o.abort_time) break;
    if (std::abs(ny[i]) > 0.5 * m.runway.fence.width ||
        std::abs(nz[i]) > 0.5 * m.runway.fence.height)
      outside += t[i] - t[i - 1];
  }
  r["fence_violation_s"] = outside;
  double ymax = 0.0, zmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (o.abort_time >= 0 && t[i] > o.abort_time) break;
    ymax = std::max(ymax, std::abs(ny[i]));
    zmax = std::max(zmax, std::abs(nz[i]));
  }
  r["net_cross_y_max_m"] = ymax;
  r["net_cross_z_max_m"] = zmax;
  // Largest load-cell reading (kg-force) on either multirotor before an abort.
  double load_max = 0.0;
  for (int k = 0; k < 2; ++k) {
    const std::vector<double>& L = s["uav" + std::to_string(k + 1) + ".ctrl.load_kg"];
    for (std::size_t i = 0; i < n; ++i) {
      if (o.abort_time >= 0 && t[i] > o.abort_time) break;
      load_max = std::max(load_max, L[i]);
    }
  }
  r["load_cell_max_kg"] = load_max;
  // The coordinator's reference (issue 14.1), until an abort: the largest change of ref.along
  // between two log rows against what v_max allows in that time (at least one coordinator
  // period, its update), the largest along-track component of the commanded mission velocity
  // against v_max, and the time to impact when the start profile began.
  if (s.has("ref.along") && s.has("ref.v.x")) {
    const std::vector<double>& xr = s["ref.along"];
    const std::vector<double>&vx = s["ref.v.x"], &vy = s["ref.v.y"], &vz = s["ref.v.z"];
    double step = 0.0, excess = 0.0, speed = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (o.abort_time >= 0 && t[i] > o.abort_time) break;
      speed = std::max(speed,
                       std::abs(runway_vector_from_ned(m.runway, Vec3(vx[i], vy[i], vz[i])).x()));
      if (i == 0) continue;
      const double d = std::abs(xr[i] - xr[i - 1]);
      step = std::max(step, d);
      excess = std::max(excess, d - m.along_v_max * std::max(t[i] - t[i - 1], m.coordinator_dt));
    }
    r["ref_along_step_max_m"] = step;
    r["ref_along_jump_m"] = excess;
    r["mission_along_speed_max_mps"] = speed;
    r["along_v_max_mps"] = m.along_v_max;
  }
  if (s.has("sup.mode") && s.has("sup.time_to_impact")) {
    const std::vector<double>&mode = s["sup.mode"], &tti = s["sup.time_to_impact"];
    const double start = static_cast<double>(RecoveryMode::kStart);
    for (std::size_t i = 0; i < n; ++i)
      if (mode[i] == start) {
        r["start_lead_s"] = tti[i];
        break;
      }
  }
  r["weight_failsafe_count"] = o.weight_failsafe ? 1 : 0;
  r["abort_count"] = o.abort != AbortReason::kNone ? 1 : 0;
  r["catch_after_abort_count"] = o.catches_after_abort;
  if (o.abort != AbortReason::kNone) {
    r["abort_time_s"] = o.abort_time;
    if (o.fault_time >= 0) r["abort_latency_s"] = o.abort_time - o.fault_time;
    const std::vector<double>&x1 = s["uav1.p.x"], &y1 = s["uav1.p.y"], &x2 = s["uav2.p.x"],
          &y2 = s["uav2.p.y"], &z1 = s["uav1.p.z"], &z2 = s["uav2.p.z"];
    const std::size_t e = n - 1;
    const double d =
        std::sqrt((x1[e] - x2[e]) * (x1[e] - x2[e]) + (y1[e] - y2[e]) * (y1[e] - y2[e]) +
                  (z1[e] - z2[e]) * (z1[e] - z2[e]));
    r["abort_separation_gain_m"] = d - o.abort_separation;
    r["abort_separation_final_m"] = d;
  }
  return r;
}

}  // namespace slung::io
