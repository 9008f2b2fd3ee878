#include "slung/scenario/platform_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "slung/scenario/common.hpp"
#include "slung/sim/scheduler.hpp"

namespace slung::scenario {

namespace {

GnssFix fix_of(const std::string& s) {
  return s == "fix" ? GnssFix::kFix : s == "float" ? GnssFix::kFloat : GnssFix::kLost;
}

// A sensor's sample period and latency must be whole numbers of physics steps: reported at the
// key that is not (or at sim.dt, when that key is a default the user's dt does not divide).
void timing(Section& s, double& period, double& latency, double dt) {
  period = s.number("period", period, non_negative());
  latency = s.number("latency", latency, non_negative());
  const std::string e = validate_timing(s.key_path("").c_str(), period, latency, dt);
  if (!e.empty()) {
    const bool bad_period = period > 0 && !is_multiple(period, dt);
    const std::string key = bad_period ? "period" : "latency";
    s.fail_either(key, e, "sim.dt",
                  default_period_conflict(s.key_path(key), bad_period ? period : latency, dt));
  }
  // The samples in flight are held in memory.
  const double in_flight = latency / std::max(period, dt);
  if (in_flight > kMaxBufferSamples)
    s.fail("latency",
           fmt::format("{} s is {:.3g} samples of period {} s in flight (at most {:.0e})", latency,
                       in_flight, std::max(period, dt), kMaxBufferSamples));
}

}  // namespace

void read_vehicle_sensors(Section& s, VehicleSensorParams& p, double dt, bool with_gnss) {
  const std::string prof =
      s.choice("profile", p.perfect ? "perfect" : "onboard", {"perfect", "onboard"});
  p.perfect = prof == "perfect";
  if (with_gnss) {
    Section g = s.child("gnss");
    timing(g, p.gnss.period, p.gnss.latency, dt);
    p.gnss.sigma_p_fix = g.number("sigma_p_fix", p.gnss.sigma_p_fix, non_negative());
    p.gnss.sigma_p_float = g.number("sigma_p_float", p.gnss.sigma_p_float, non_negative());
    p.gnss.sigma_p_code = g.number("sigma_p_code", p.gnss.sigma_p_code, non_negative());
    p.gnss.code_bias_sigma = g.vec3("code_bias_sigma", p.gnss.code_bias_sigma, non_negative());
    p.gnss.code_bias_tau = g.number("code_bias_tau", p.gnss.code_bias_tau, positive());
    p.gnss.sigma_v_rtk = g.number("sigma_v_rtk", p.gnss.sigma_v_rtk, non_negative());
    p.gnss.sigma_v_code = g.number("sigma_v_code", p.gnss.sigma_v_code, non_negative());
    p.gnss.default_fix = fix_of(g.choice("fix", "fix", {"fix", "float", "lost"}));
    std::vector<Section> iv = g.list("intervals");
    if (!iv.empty()) p.gnss.intervals.clear();
    for (Section& i : iv) {
      GnssFixInterval f;
      f.start = i.number("start", 0.0, non_negative());
      f.end = i.number("end", f.start, non_negative());
      if (f.end < f.start)
        i.fail("end", fmt::format("must be >= start = {} (got {})", f.start, f.end));
      f.fix = fix_of(i.choice("fix", "lost", {"fix", "float", "lost"}));
      i.finish();
      p.gnss.intervals.push_back(f);
    }
    g.finish();
  }
  Section im = s.child("imu");
  timing(im, p.imu.period, p.imu.latency, dt);
  p.imu.accel_sigma = im.number("accel_sigma", p.imu.accel_sigma, non_negative());
  p.imu.accel_bias_rw = im.number("accel_bias_rw", p.imu.accel_bias_rw, non_negative());
  p.imu.gyro_sigma = im.number("gyro_sigma", p.imu.gyro_sigma, non_negative());
  p.imu.gyro_bias_rw = im.number("gyro_bias_rw", p.imu.gyro_bias_rw, non_negative());
  im.finish();
  Section tm = s.child("telemetry");
  timing(tm, p.telemetry.period, p.telemetry.latency, dt);
  p.telemetry.sigma_att = tm.number("sigma_att", p.telemetry.sigma_att, non_negative());
  p.telemetry.sigma_v = tm.number("sigma_v", p.telemetry.sigma_v, non_negative());
  Section lc = s.child("load_cell");
  timing(lc, p.load_cell.period, p.load_cell.latency, dt);
  p.load_cell.sigma = lc.number("sigma", p.load_cell.sigma, non_negative());
  p.load_cell.bias0 = lc.number("bias0", p.load_cell.bias0);
  p.load_cell.bias_rw = lc.number("bias_rw", p.load_cell.bias_rw, non_negative());
  p.load_cell.resolution = lc.number("resolution", p.load_cell.resolution, non_negative());
  lc.finish();
  Section gb = s.child("gimbal");
  timing(gb, p.gimbal.period, p.gimbal.latency, dt);
  p.gimbal.sigma = gb.number("sigma", p.gimbal.sigma, non_negative());
  p.gimbal.bits = static_cast<int>(gb.integer("bits", p.gimbal.bits, 0, 24));
  p.wire_rate_tau = gb.number("rate_tau", p.wire_rate_tau, positive());
  gb.finish();
  p.attitude_gain = tm.number("attitude_gain", p.attitude_gain, in_range(0.0, 1.0));
  tm.finish();
  Section nv = s.child("nav");
  const char* mode_now = p.nav.mode == NavMode::kRaw           ? "raw"
                         : p.nav.mode == NavMode::kExtrapolate ? "extrapolate"
                                                               : "fused";
  const std::string mode = nv.choice("mode", mode_now, {"raw", "extrapolate", "fused"});
  p.nav.mode = mode == "raw"           ? NavMode::kRaw
               : mode == "extrapolate" ? NavMode::kExtrapolate
                                       : NavMode::kFused;
  p.velocity_from_autopilot =
      nv.choice("velocity", p.velocity_from_autopilot ? "autopilot" : "navigation",
                {"navigation", "autopilot"}) == "autopilot";
  p.nav.estimate_bias = nv.boolean("estimate_bias", p.nav.estimate_bias);
  p.nav.accel_extra = nv.number("accel_extra", p.nav.accel_extra, non_negative());
  p.nav.history =
      nv.number("history", std::max(p.nav.history, p.gnss.latency + 3 * p.gnss.period), positive());
  // The filter keeps its states over the history, one per IMU sample.
  const double imu_dt = p.imu.period > 0 ? p.imu.period : dt;
  if (p.nav.history / imu_dt > kMaxBufferSamples) {
    const std::string e =
        fmt::format("{} s is {:.3g} IMU samples of {} s to keep (at most {:.0e})", p.nav.history,
                    p.nav.history / imu_dt, imu_dt, kMaxBufferSamples);
    // The default history follows the GNSS latency and period: blame those.
    if (!nv.has("history") && with_gnss)
      s.fail_path(s.key_path("gnss.period"),
                  fmt::format("makes the default {} (the GNSS latency + 3 periods) {} s, {:.3g} "
                              "IMU samples of {} s to keep (at most {:.0e}); set {} too",
                              nv.key_path("history"), p.nav.history, p.nav.history / imu_dt, imu_dt,
                              kMaxBufferSamples, nv.key_path("history")));
    nv.fail("history", e);
  }
  if (!p.perfect && with_gnss && p.nav.history <= p.gnss.latency + p.gnss.period)
    nv.fail("history", fmt::format("must exceed the GNSS latency plus its period, {} s (got {})",
                                   p.gnss.latency + p.gnss.period, p.nav.history));
  nv.finish();
  // The filter assumes the receiver's and the IMU's noise levels (measurement sigmas > 0).
  p.nav.accel_sigma = std::max(p.imu.accel_sigma, 1e-3);
  p.nav.accel_bias_rw = p.imu.accel_bias_rw;
  p.nav.sigma_p_fix = std::max(p.gnss.sigma_p_fix, 1e-3);
  p.nav.sigma_p_float = std::max(p.gnss.sigma_p_float, 1e-3);
  for (int k = 0; k < 3; ++k)
    p.nav.sigma_p_code(k) =
        std::max(std::hypot(p.gnss.code_bias_sigma(k), p.gnss.sigma_p_code), 1e-3);
  p.nav.sigma_v_rtk = std::max(p.gnss.sigma_v_rtk, 1e-3);
  p.nav.sigma_v_code = std::max(p.gnss.sigma_v_code, 1e-3);
  const std::string e = validate(p, dt);
  if (!e.empty()) s.fail("profile", e);
}

NetworkParams read_links(Section s, int n) {
  const std::string type = s.choice("type", "instant", {"instant", "radio"});
  if (type == "instant") {
    s.finish();
    return NetworkParams::instant(n);
  }
  LinkParams proto;
  proto.latency = s.number("latency", 0.02, non_negative());
  proto.loss = s.number("loss", 0.0, in_range(0.0, 1.0));
  const double slot = s.number("slot", 0.0, non_negative());
  const double queue = static_cast<double>(s.integer("queue", 64, 1, 100000));
  struct Out {
    LinkOutage o;
    int from = -1, to = -1;
  };
  std::vector<Out> outs;
  for (Section o : s.list("outages")) {
    Out x;
    x.o.start = o.number("start", 0.0, non_negative());
    x.o.end = o.number("end", x.o.start, non_negative());
    if (x.o.end < x.o.start)
      o.fail("end", fmt::format("must be >= start = {} (got {})", x.o.start, x.o.end));
    x.from = static_cast<int>(o.integer("from", 0, 0, n)) - 1;  // 0: every vehicle
    x.to = static_cast<int>(o.integer("to", 0, 0, n)) - 1;
    o.finish();
    outs.push_back(x);
  }
  s.finish();
  NetworkParams p = NetworkParams::full_mesh(n, proto, slot);
  p.queue_capacity = static_cast<std::size_t>(queue);
  for (LinkParams& l : p.links)
    for (const Out& x : outs)
      if ((x.from < 0 || x.from == l.from) && (x.to < 0 || x.to == l.to)) l.outages.push_back(x.o);
  const std::string e = validate(p);
  if (!e.empty()) s.fail("type", e);
  return p;
}

}  // namespace slung::scenario
