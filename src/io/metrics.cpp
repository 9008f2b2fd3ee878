#include "slung/io/metrics.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "slung/control/controllers.hpp"
#include "slung/guidance/formation_path.hpp"

namespace slung::io {

const std::vector<double>& Series::operator[](const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != name) continue;
    if (store) {
      if (loaded_.size() != names.size()) loaded_.assign(names.size(), false);
      if (cols.size() != names.size()) cols.resize(names.size());
      if (!loaded_[i]) cols[i] = store->column(i), loaded_[i] = true;
    }
    return cols[i];
  }
  throw std::out_of_range("no logged column " + name);
}

void Series::unload() const {
  if (!store) return;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (i < names.size() && names[i] != "t" && i < loaded_.size() && loaded_[i]) {
      std::vector<double>().swap(cols[i]);
      loaded_[i] = false;
    }
}

bool Series::has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

namespace {

using Vector3 = std::array<double, 3>;

// The three component columns of a logged vector.
struct Col3 {
  const std::vector<double>*x, *y, *z;
  Col3(const Series& s, const std::string& n) : x(&s[n + ".x"]), y(&s[n + ".y"]), z(&s[n + ".z"]) {}
  double norm(std::size_t i) const { return std::sqrt(sq(i, i, *this)); }
  double dist(std::size_t i, const Col3& o, std::size_t j) const { return std::sqrt(sq(i, j, o)); }
  double sq(std::size_t i, std::size_t j, const Col3& o) const {
    const double a = (*x)[i] - (&o == this && i == j ? 0.0 : (*o.x)[j]);
    const double b = (*y)[i] - (&o == this && i == j ? 0.0 : (*o.y)[j]);
    const double c = (*z)[i] - (&o == this && i == j ? 0.0 : (*o.z)[j]);
    return a * a + b * b + c * c;
  }
};

double rms_of(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Best time shift (s) aligning the multirotor path with the unshaped reference, refined
// between samples by a parabola through the three best shifts.
double best_lag(const std::vector<double>& t, const Col3& p, const Col3& r) {
  const std::size_t n = t.size();
  if (n < 8) return 0.0;
  const double dt = t[1] - t[0];
  const std::size_t max_shift = std::min<std::size_t>(n / 2, static_cast<std::size_t>(10.0 / dt));
  std::vector<double> cost(max_shift + 1);
  for (std::size_t k = 0; k <= max_shift; ++k) {
    double sum = 0;
    for (std::size_t i = k; i < n; ++i) sum += p.sq(i, i - k, r);
    cost[k] = sum / static_cast<double>(n - k);
  }
  const std::size_t k = std::min_element(cost.begin(), cost.end()) - cost.begin();
  double frac = 0;
  if (k > 0 && k < max_shift) {
    const double den = cost[k - 1] - 2 * cost[k] + cost[k + 1];
    if (den > 0) frac = 0.5 * (cost[k - 1] - cost[k + 1]) / den;
  }
  return (static_cast<double>(k) + frac) * dt;
}

}  // namespace

// Navigation error of each agent: RMS and maximum of |nav.p - p| over the run.
static void nav_metrics(const Series& s, std::size_t n_uav, Metrics& out) {
  double worst = 0;
  for (std::size_t k = 0; k < n_uav; ++k) {
    const std::string u = "uav" + std::to_string(k + 1);
    if (!s.has(u + ".nav.p.x")) continue;
    const Col3 p(s, u + ".p"), q(s, u + ".nav.p");
    double sq = 0, mx = 0;
    const std::size_t n = p.x->size();
    for (std::size_t i = 0; i < n; ++i) {
      const double d = p.dist(i, q, i);
      sq += d * d;
      mx = std::max(mx, d);
    }
    out[u + "_nav_error_rms_m"] = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
    out[u + "_nav_error_max_m"] = mx;
    worst = std::max(worst, mx);
  }
  out["nav_error_max_m"] = worst;
}

namespace {

// Tracking of the logged reference ref.p, over the run and over its last 10 s.
void tracking_metrics(const Series& s, Metrics& m) {
  const auto& t = s["t"];
  const std::size_t n = t.size();
  const double t_end = t.back();
  const Col3 p(s, "uav1.p"), ref(s, "ref.p");
  std::vector<double> e, e_last;
  double e_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = p.dist(i, ref, i);
    e.push_back(d);
    e_max = std::max(e_max, d);
    if (t[i] >= t_end - 10.0) e_last.push_back(d);
  }
  m["tracking_error_rms_m"] = rms_of(e);
  m["tracking_error_max_m"] = e_max;
  m["hover_error_rms_last10s_m"] = rms_of(e_last);
}

// Any single-lift controller: tracking of its logged reference ref.p (when it logs one), and the
// load's swing over the run and over its last 10 s.
Metrics generic_single_lift_metrics(const Series& s) {
  Metrics m;
  const auto& t = s["t"];
  const std::size_t n = t.size();
  const double t_end = t.back();
  const auto &phi = s["load.phi_L"], &theta = s["load.theta_L"];
  if (s.has("ref.p.x")) tracking_metrics(s, m);
  double amax = 0, mph = 0, mth = 0, cnt = 0;
  for (std::size_t i = 0; i < n; ++i) {
    amax = std::max(amax, std::hypot(phi[i], theta[i]));
    if (t[i] >= t_end - 10.0) mph += phi[i], mth += theta[i], cnt += 1;
  }
  mph /= std::max(cnt, 1.0);
  mth /= std::max(cnt, 1.0);
  double amp = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (t[i] >= t_end - 10.0) amp = std::max(amp, std::hypot(phi[i] - mph, theta[i] - mth));
  m["load_angle_max_rad"] = amax;
  m["residual_swing_amplitude_rad"] = amp;
  m["residual_swing_window_s"] = std::min(10.0, t_end);
  return m;
}

}  // namespace

Metrics single_lift_metrics(const Series& s, const ReferenceLimits& lim) {
  Metrics m;
  const auto& t = s["t"];
  const std::size_t n = t.size();
  if (n == 0) return m;
  // The Chapter 3 metrics need the backstepping controller's reference signals.
  if (!s.has("ref.raw.p.x")) return generic_single_lift_metrics(s);
  const double t_end = t.back();
  // Each block reads its own columns and lets them go (s.unload()): with a log on disk
  // (ColumnStore) only a few columns of a long run are in memory at once.
  // Tracking of the commanded reference, and of the unshaped one; the lag behind the latter.
  tracking_metrics(s, m);
  s.unload();
  {
    const Col3 p(s, "uav1.p"), raw(s, "ref.raw.p");
    std::vector<double> e_raw;
    for (std::size_t i = 0; i < n; ++i) e_raw.push_back(p.dist(i, raw, i));
    m["raw_reference_error_rms_m"] = rms_of(e_raw);
    m["lag_s"] = best_lag(t, p, raw);
  }
  s.unload();
  // Limits actually reached by the unshaped reference, also as fractions of the limits.
  {
    const Col3 raw_v(s, "ref.raw.v"), raw_a(s, "ref.raw.a"), raw_j(s, "ref.raw.j");
    double vmax = 0, amax = 0, jmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      vmax = std::max(vmax, raw_v.norm(i));
      amax = std::max(amax, raw_a.norm(i));
      jmax = std::max(jmax, raw_j.norm(i));
    }
    m["ref_speed_max_mps"] = vmax;
    m["ref_accel_max_mps2"] = amax;
    m["ref_speed_limit_ratio"] = vmax / lim.v_max;
    m["ref_accel_limit_ratio"] = amax / lim.a_max;
    m["ref_jerk_limit_ratio"] = jmax / lim.j_max;
  }
  s.unload();
  // Wind estimate against the true total external force (uav + load), both averaged over the
  // last 10 s (the load keeps swinging in the undamped cases, and the estimate with it).
  {
    const Col3 fu(s, "uav1.f_ext"), fl(s, "load.f_ext"), wh(s, "uav1.ctrl.w_hat");
    Vector3 tr_mean{}, es_mean{};
    double cnt10 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (t[i] < t_end - 10.0) continue;
      tr_mean[0] += (*fu.x)[i] + (*fl.x)[i];
      tr_mean[1] += (*fu.y)[i] + (*fl.y)[i];
      tr_mean[2] += (*fu.z)[i] + (*fl.z)[i];
      es_mean[0] += (*wh.x)[i];
      es_mean[1] += (*wh.y)[i];
      es_mean[2] += (*wh.z)[i];
      cnt10 += 1;
    }
    double wtrue = 0, werr = 0, west = 0;
    for (int k = 0; k < 3; ++k) {
      tr_mean[k] /= cnt10;
      es_mean[k] /= cnt10;
      wtrue += tr_mean[k] * tr_mean[k];
      west += es_mean[k] * es_mean[k];
      werr += (tr_mean[k] - es_mean[k]) * (tr_mean[k] - es_mean[k]);
    }
    m["disturbance_true_n"] = std::sqrt(wtrue);
    m["disturbance_estimate_n"] = std::sqrt(west);
    if (wtrue > 0) m["disturbance_estimate_error_pct"] = 100.0 * std::sqrt(werr / wtrue);
  }
  s.unload();
  // The stop: the last instant the shaped reference still moves (> 1 cm/s).
  std::size_t i_stop = 0;
  {
    const Col3 shaped(s, "ref.shaped.p");
    for (std::size_t i = 1; i < n; ++i)
      if (shaped.dist(i, shaped, i - 1) / (t[i] - t[i - 1]) > 0.01) i_stop = i;
  }
  s.unload();
  const double t_stop = t[i_stop];
  m["stop_time_s"] = t_stop;
  {
    const auto &phi = s["load.phi_L"], &theta = s["load.theta_L"];
    // Residual swing: largest deviation of (phi_L, theta_L) from their mean over the 10 s
    // after the stop (the mean is the steady angle that wind drag on the load holds).
    double mph = 0, mth = 0, cnt = 0;
    for (std::size_t i = i_stop; i < n && t[i] <= t_stop + 10.0; ++i)
      mph += phi[i], mth += theta[i], cnt += 1;
    mph /= std::max(cnt, 1.0);
    mth /= std::max(cnt, 1.0);
    double amp = 0;
    for (std::size_t i = i_stop; i < n && t[i] <= t_stop + 10.0; ++i)
      amp = std::max(amp, std::hypot(phi[i] - mph, theta[i] - mth));
    m["residual_swing_amplitude_rad"] = amp;
    m["residual_swing_window_s"] = std::min(10.0, t_end - t_stop);
    // Swing about the quasi-static angles implied by the multirotor's horizontal acceleration,
    // theta_qs = -atan(a_x / g), phi_qs = atan(a_y / g), from the start of motion to the stop.
    const Col3 raw_v(s, "ref.raw.v"), acc(s, "uav1.a");
    std::size_t i_move = n;
    for (std::size_t i = 0; i < n; ++i)
      if (raw_v.norm(i) > 0.01) {
        i_move = i;
        break;
      }
    std::vector<double> sw;
    for (std::size_t i = i_move; i <= i_stop && i < n; ++i) {
      const double th_qs = -std::atan((*acc.x)[i] / 9.81);
      const double ph_qs = std::atan((*acc.y)[i] / 9.81);
      sw.push_back(std::hypot(theta[i] - th_qs, phi[i] - ph_qs));
    }
    m["swing_rms_rad"] = rms_of(sw);
    m["manoeuvre_start_s"] = i_move < n ? t[i_move] : t_end;
  }
  s.unload();
  double tmax = 0;
  for (double x : s["cable1.tension"]) tmax = std::max(tmax, x);
  m["tension_max_n"] = tmax;
  s.unload();
  nav_metrics(s, 1, m);
  return m;
}

namespace {

// Chapter 7: link errors, estimates against the truth, saturation.
void passivity_metrics(const Series& s, const MultibodySimModel& m, const PassivityParams& pp,
                       Metrics& out) {
  const auto& t = s["t"];
  const std::size_t n = t.size();
  const double t_end = t.back();
  const bool d1 = pp.design == 1;
  const std::size_t nl = pp.graph.edges.size();
  double worst_last = 0, worst_all = 0;
  for (std::size_t e = 0; e < nl; ++e) {
    const std::string l = "link" + std::to_string(e + 1);
    const auto &err = s[l + ".error"], &dist = s[l + ".distance"];
    double sum = 0, last = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sum += err[i];
      if (t[i] >= t_end - 10.0) last = std::max(last, err[i]);
      if (t[i] >= 5.0) worst_all = std::max(worst_all, err[i]);
    }
    out[l + "_error_mean_m"] = sum / static_cast<double>(n);
    out[l + "_error_max_last10s_m"] = last;
    out[l + "_distance_final_m"] = dist.back();
    worst_last = std::max(worst_last, last);
    s.unload();
  }
  out["link_error_max_last10s_m"] = worst_last;
  out["link_error_max_after5s_m"] = worst_all;
  // RMS over every link and sample after 5 s (the transit, for raw vs fused navigation).
  double sq = 0;
  std::size_t n_sq = 0;
  for (std::size_t e = 0; e < nl; ++e) {
    const auto& err = s["link" + std::to_string(e + 1) + ".error"];
    for (std::size_t i = 0; i < n; ++i)
      if (t[i] >= 5.0) sq += err[i] * err[i], ++n_sq;
    s.unload();
  }
  out["link_error_rms_after5s_m"] = n_sq ? std::sqrt(sq / static_cast<double>(n_sq)) : 0.0;
  // Scheduled radio outages: the peak link error from the start of each outage until 2 s after
  // it ends (the formation recovering from the stale neighbour states).
  if (!m.links.links.empty() && !m.links.links[0].outages.empty()) {
    double peak = 0, before = 0;
    for (const LinkOutage& o : m.links.links[0].outages)
      for (std::size_t e = 0; e < nl; ++e) {
        const auto& err = s["link" + std::to_string(e + 1) + ".error"];
        for (std::size_t i = 0; i < n; ++i) {
          if (t[i] >= o.start && t[i] <= o.end + 2.0) peak = std::max(peak, err[i]);
          if (t[i] >= o.start - 2.0 && t[i] < o.start) before = std::max(before, err[i]);
        }
        s.unload();
      }
    out["link_error_max_outage_m"] = peak;
    out["link_error_max_before_outage_m"] = before;
  }
  // Estimates (delta or theta_hat) against the true disturbance on each vehicle (cable force
  // at the load cell + drag), both averaged over the last 10 s.
  const std::string est = d1 ? ".ctrl.delta" : ".ctrl.theta_hat";
  double mass_est = 0, worst_pct = 0, sat_time = 0;
  Eigen::Vector3d wind_est = Eigen::Vector3d::Zero(), wind_true = Eigen::Vector3d::Zero();
  std::vector<char> saturated(n, 0);
  for (std::size_t k = 0; k < m.uavs.size(); ++k) {
    const std::string u = "uav" + std::to_string(k + 1);
    const Col3 th(s, u + est), fe(s, u + ".f_ext"), fc(s, u + ".ctrl.cable_force");
    Eigen::Vector3d e_mean = Eigen::Vector3d::Zero(), t_mean = Eigen::Vector3d::Zero();
    double cnt = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (pp.saturate && th.norm(i) >= pp.theta_max * (1 - 1e-9)) saturated[i] = 1;
      if (t[i] < t_end - 10.0) continue;
      e_mean += Eigen::Vector3d((*th.x)[i], (*th.y)[i], (*th.z)[i]);
      t_mean += Eigen::Vector3d((*fe.x)[i] + (*fc.x)[i], (*fe.y)[i] + (*fc.y)[i],
                                (*fe.z)[i] + (*fc.z)[i]);
      cnt += 1;
    }
    e_mean /= cnt;
    t_mean /= cnt;
    mass_est += e_mean.z() / pp.g;
    // Design 1's delta also carries the formation force; Design 2's theta_hat is the disturbance.
    if (!d1) {
      const double pct = 100.0 * (e_mean - t_mean).norm() / std::max(t_mean.norm(), 1e-9);
      out[u + "_estimate_error_pct"] = pct;
      worst_pct = std::max(worst_pct, pct);
    }
    wind_est.head<2>() += e_mean.head<2>() / static_cast<double>(m.uavs.size());
    Eigen::Vector3d drag = Eigen::Vector3d::Zero();
    double c2 = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (t[i] >= t_end - 10.0) drag += Eigen::Vector3d((*fe.x)[i], (*fe.y)[i], 0), c2 += 1;
    wind_true.head<2>() += drag.head<2>() / c2 / static_cast<double>(m.uavs.size());
    s.unload();
  }
  for (char c : saturated) sat_time += c;
  out["load_mass_estimate_kg"] = mass_est;
  out["wind_bias_estimate_n"] = wind_est.norm();
  out["wind_bias_true_n"] = wind_true.norm();
  if (wind_true.norm() > 0)
    out["wind_bias_error_pct"] = 100.0 * (wind_est - wind_true).norm() / wind_true.norm();
  if (!d1) out["estimate_error_max_pct"] = worst_pct;
  out["saturation_active_pct"] = 100.0 * sat_time / static_cast<double>(n);
}

// Chapter 5: formation angle errors, settling, load drift and transport accuracy.
void kinematic_metrics(const Series& s, const MultibodySimModel& m, const KinematicParams& kp,
                       Metrics& out) {
  const auto& t = s["t"];
  const std::size_t n = t.size();
  constexpr double kDeg = 180.0 / 3.141592653589793;
  double final_err = 0, settle = 0, during = 0, drift = 0;
  const Col3 lp(s, "load.p");
  for (std::size_t i = 0; i < n; ++i) {
    double e = 0;
    bool transporting = false;
    for (std::size_t k = 0; k < m.uavs.size(); ++k) {
      const std::string u = "uav" + std::to_string(k + 1) + ".ctrl.";
      e = std::max({e, std::abs(s[u + "mu_err"][i]), std::abs(s[u + "l_err"][i])});
      transporting = transporting || s[u + "transporting"][i] > 0.5;
    }
    e *= kDeg;
    if (e > 1.0) settle = t[i];
    if (transporting) during = std::max(during, e);
    if (!transporting) drift = std::max(drift, lp.dist(i, lp, 0));
    if (i + 1 == n) final_err = e;
  }
  out["formation_error_final_deg"] = final_err;
  out["formation_settling_time_s"] = settle;
  out["load_drift_m"] = drift;
  if (kp.transport) {
    const std::size_t l = n - 1;
    out["load_final_error_m"] =
        std::hypot((*lp.x)[l] - kp.load_target.x(), (*lp.y)[l] - kp.load_target.y(),
                   (*lp.z)[l] - kp.load_target.z());
    out["formation_error_max_transport_deg"] = during;
  }
}

// Chapter 6 (Figures 6.5-6.8): coordination error, path-following error, load speed and the
// spread of the wire tensions. "Constant-speed phase": every vehicle's gamma between the end of
// the acceleration and the start of the deceleration.
void path_following_metrics(const Series& s, const MultibodySimModel& m,
                            const PathFollowingParams& pf, Metrics& out) {
  const auto& t = s["t"];
  const std::size_t n = t.size(), nu = m.uavs.size();
  const SpeedProfileParams& sp = pf.path.speed;
  const Col3 lv(s, "load.v");
  double coord = 0, coord5 = 0, pe = 0, pe_all = 0, pe_sq = 0, spread = 0;
  double v_min = 1e300, v_max = 0, t_const = 0;
  std::size_t cnt = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double gmin = 1e300, gmax = -1e300, e = 0, tmin = 1e300, tmx = 0, tsum = 0;
    for (std::size_t k = 0; k < nu; ++k) {
      const std::string u = "uav" + std::to_string(k + 1);
      const double g = s[u + ".ctrl.gamma"][i];
      gmin = std::min(gmin, g);
      gmax = std::max(gmax, g);
      e = std::max(e, s[u + ".ctrl.path_error"][i]);
      const double T = s["cable" + std::to_string(k + 1) + ".tension"][i];
      tmin = std::min(tmin, T);
      tmx = std::max(tmx, T);
      tsum += T;
    }
    coord = std::max(coord, gmax - gmin);
    if (t[i] >= 5.0) coord5 = std::max(coord5, gmax - gmin);
    pe_all = std::max(pe_all, e);
    if (gmin >= sp.accel_end && gmax <= sp.decel_start) {
      if (cnt == 0) t_const = t[i];
      ++cnt;
      pe = std::max(pe, e);
      pe_sq += e * e;
      v_min = std::min(v_min, lv.norm(i));
      v_max = std::max(v_max, lv.norm(i));
      if (tsum > 0) spread = std::max(spread, (tmx - tmin) / (tsum / static_cast<double>(nu)));
    }
  }
  out["coordination_error_max_m"] = coord;
  out["coordination_error_max_after_5s_m"] = coord5;
  out["path_error_max_m"] = pe_all;
  out["constant_speed_phase_s"] = static_cast<double>(cnt) * (n > 1 ? t[1] - t[0] : 0.0);
  out["constant_speed_phase_start_s"] = t_const;
  if (cnt > 0) {
    out["path_error_max_constant_speed_m"] = pe;
    out["path_error_rms_constant_speed_m"] = std::sqrt(pe_sq / static_cast<double>(cnt));
    out["load_speed_min_constant_speed_mps"] = v_min;
    out["load_speed_max_constant_speed_mps"] = v_max;
    out["tension_spread_max_constant_speed_pct"] = 100.0 * spread;
  }
  out["gamma_final_m"] = s["uav1.ctrl.gamma"][n - 1];
}

}  // namespace

Metrics multibody_metrics(const Series& s, const MultibodySimModel& m) {
  Metrics out;
  const auto& t = s["t"];
  const std::size_t n = t.size();
  if (n == 0) return out;
  double len_err = 0, tmax = 0;
  for (std::size_t i = 0; i < m.mb.cables.size(); ++i) {
    const std::string c = "cable" + std::to_string(i + 1);
    const auto &len = s[c + ".length"], &taut = s[c + ".taut"], &ten = s[c + ".tension"];
    for (std::size_t k = 0; k < n; ++k) {
      if (m.mb.cables[i].kind == CableKind::kRigid && taut[k] > 0.5)
        len_err = std::max(len_err, std::abs(len[k] - m.mb.cables[i].length));
      tmax = std::max(tmax, ten[k]);
    }
    s.unload();
  }
  out["cable_length_error_max_m"] = len_err;
  out["tension_max_n"] = tmax;
  // Alignment of each multirotor's body z axis with its (first) cable over the last second.
  double worst_align = 0;
  for (std::size_t k = 0; k < m.uavs.size(); ++k) {
    int cable = -1;
    bool at_a = true;
    for (std::size_t i = 0; i < m.mb.cables.size() && cable < 0; ++i) {
      if (m.mb.cables[i].body_a == m.uavs[k].body) cable = static_cast<int>(i);
      if (m.mb.cables[i].body_b == m.uavs[k].body) cable = static_cast<int>(i), at_a = false;
    }
    const Vector3 r = at_a ? Vector3{m.mb.cables[cable < 0 ? 0 : cable].r_a.x(),
                                     m.mb.cables[cable < 0 ? 0 : cable].r_a.y(),
                                     m.mb.cables[cable < 0 ? 0 : cable].r_a.z()}
                           : Vector3{0, 0, 0};
    if (cable < 0 || std::hypot(r[0], r[1], r[2]) == 0) continue;
    const std::string u = "uav" + std::to_string(k + 1), c = "cable" + std::to_string(cable + 1);
    const Col3 a(s, c + ".a"), b(s, c + ".b");
    double sum = 0, cnt = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (t[i] < t.back() - 1.0) continue;
      const Eigen::Matrix3d R =
          rotation_zyx(s[u + ".att.roll"][i], s[u + ".att.pitch"][i], s[u + ".att.yaw"][i]);
      const Eigen::Vector3d zb = R * Eigen::Vector3d(r[0], r[1], r[2]).normalized();
      Eigen::Vector3d w((*b.x)[i] - (*a.x)[i], (*b.y)[i] - (*a.y)[i], (*b.z)[i] - (*a.z)[i]);
      if (!at_a) w = -w;
      sum += std::acos(std::clamp(zb.dot(w.normalized()), -1.0, 1.0));
      cnt += 1;
    }
    const double deg = cnt > 0 ? sum / cnt * 180.0 / 3.141592653589793 : 0.0;
    out[u + "_wire_alignment_error_deg"] = deg;
    worst_align = std::max(worst_align, deg);
    s.unload();
  }
  out["wire_alignment_error_max_deg"] = worst_align;
  // The metrics of the thesis' controller families, from their parameters.
  const ControllerSpec* c = m.controller.get();
  if (const auto* p = dynamic_cast<const PassivitySpec*>(c))
    passivity_metrics(s, m, p->params, out);
  if (const auto* k = dynamic_cast<const KinematicSpec*>(c))
    kinematic_metrics(s, m, k->params, out);
  if (const auto* f = dynamic_cast<const PathFollowingSpec*>(c))
    path_following_metrics(s, m, f->params, out);
  nav_metrics(s, m.uavs.size(), out);
  return out;
}

}  // namespace slung::io
