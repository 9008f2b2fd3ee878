#include "slung/scenario/controllers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "slung/scenario/common.hpp"

namespace slung::scenario {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------------
// The thesis' controllers.

// No feedback: a scripted force (single lift: controller.open_loop_force; multibody: each uav's
// force + force_sine_amplitude sin(2 pi force_sine_hz t)).
std::shared_ptr<const ControllerSpec> read_open_loop(Section& c, const ControllerWorld& w) {
  auto spec = std::make_shared<OpenLoopSpec>();
  if (w.family == "single_lift") {
    const SingleLiftModel& m = *w.single_lift;
    OpenLoopVehicle v;
    v.force =
        c.vec3("open_loop_force", Eigen::Vector3d(0, 0, -(m.plant.m_c + m.plant.m_L) * m.plant.g));
    spec->vehicles.push_back(v);
    spec->sinusoid = false;
    spec->hold_yaw = false;
    spec->yaw = m.initial.yaw;
    // A backstepping scenario switched to open loop (--set controller.type=none) keeps its
    // backstepping keys, unused.
    for (const char* k : {"yaw_deg", "model", "gains", "reference", "trajectory", "shaper",
                          "delayed_feedback", "sigmoid"})
      c.allow(k);
  } else {
    spec->vehicles = w.scripted;
  }
  return spec;
}

std::shared_ptr<const ControllerSpec> read_cancel_constraint(Section&, const ControllerWorld&) {
  return std::make_shared<CancelConstraintSpec>();
}

std::shared_ptr<const ControllerSpec> read_backstepping(Section& c, const ControllerWorld& w) {
  const SingleLiftModel& m = *w.single_lift;
  auto spec = std::make_shared<BacksteppingSpec>();
  Ch3ControllerParams& p = spec->params;
  c.allow("open_loop_force");  // the open-loop force of type none, unused
  p.yaw = c.number("yaw_deg", 0.0) * kDeg;
  // The controller's own model; defaults to the truth.
  Section mod = c.child("model");
  KaneParams& km = p.backstepping.model;
  km = m.plant;
  km.m_c = mod.number("uav_mass", m.plant.m_c, positive());
  km.m_L = mod.number("load_mass", m.plant.m_L, positive());
  km.L = mod.number("length", m.plant.L, positive());
  km.d = mod.number("damping", std::max(m.plant.d, 0.05), positive());
  km.epsilon = mod.number("epsilon", 0.01, positive());
  mod.finish();
  Section g = c.child("gains");
  p.backstepping.K1 = g.vec3("K1", p.backstepping.K1, positive());
  p.backstepping.K2 = g.vector("K2", p.backstepping.K2, 5, positive());
  p.backstepping.rho = g.number("rho", p.backstepping.rho, non_negative());
  g.finish();
  Section r = c.child("reference");
  p.reference.omega = r.number("omega", p.reference.omega, positive());
  p.reference.zeta = r.number("zeta", p.reference.zeta, positive());
  p.reference.v_max = r.number("v_max", p.reference.v_max, positive());
  p.reference.a_max = r.number("a_max", p.reference.a_max, positive());
  p.reference.j_max = r.number("j_max", p.reference.j_max, positive());
  r.finish();
  Section t = c.child("trajectory");
  const std::string kind = t.choice("type", "waypoints", {"waypoints", "figure8"});
  p.trajectory.kind =
      kind == "figure8" ? TrajectoryParams::Kind::kFigure8 : TrajectoryParams::Kind::kWaypoints;
  p.trajectory.accept_radius = t.number("accept_radius", p.trajectory.accept_radius, positive());
  for (Section ws : t.list("waypoints")) {
    Waypoint wp;
    wp.p = ws.vec3("p", m.initial.p);
    wp.hold = ws.number("hold", 0.0, non_negative());
    ws.finish();
    p.trajectory.waypoints.push_back(wp);
  }
  if (kind == "waypoints" && p.trajectory.waypoints.empty())
    t.fail("waypoints", "is required for trajectory type 'waypoints' (a list of {p: [x, y, z]})");
  Section f = t.child("figure8");
  Figure8& f8 = p.trajectory.figure8;
  f8.center = f.vec3("center", m.initial.p);
  f8.a = f.number("a", f8.a, positive());
  f8.b = f.number("b", f8.b, positive());
  f8.period = f.number("period", f8.period, positive());
  f8.start = f.number("start", f8.start, non_negative());
  f8.laps = f.number("laps", f8.laps, positive());
  f.finish();
  t.finish();
  Section sh = c.child("shaper");
  p.shaper_enabled = sh.boolean("enabled", false);
  p.shaper_zeta = sh.number("zeta", 0.0, in_range(0.0, 0.99));
  sh.finish();
  Section fb = c.child("delayed_feedback");
  p.feedback_enabled = fb.boolean("enabled", false);
  p.feedback.gain = fb.number("gain", p.feedback.gain, non_negative());
  p.feedback.delay_factor = fb.number("delay_factor", p.feedback.delay_factor, positive());
  fb.finish();
  Section sg = c.child("sigmoid");
  p.sigmoid_enabled = sg.boolean("enabled", false);
  p.sigmoid.k = sg.number("k", p.sigmoid.k, positive());
  p.sigmoid.p_c = sg.number("p_c", p.sigmoid.p_c, in_range(0.0, 1.0));
  p.sigmoid.a_threshold = sg.number("a_threshold", p.sigmoid.a_threshold, positive());
  p.sigmoid.window = sg.number("window", p.sigmoid.window, positive());
  check_period(sg, "window", p.sigmoid.window, w.control_period, "controller.period");
  sg.finish();
  // The shaper, the delayed feedback and the sigmoid window buffer their delays, one sample a
  // control period (all three, enabled or not): bounded. The delays scale with the swing period
  // of the model's pendulum (its length defaults to load.length).
  const double wd = std::sqrt(km.g / km.L) * std::sqrt(1.0 - p.shaper_zeta * p.shaper_zeta);
  const double swing = 2.0 * std::numbers::pi / wd;
  const auto samples = [&](double delay) { return delay / w.control_period; };
  const std::string length_key = mod.has("length") ? "controller.model.length" : "load.length";
  if (samples(0.5 * swing) > kMaxBufferSamples)
    c.fail_path(length_key, fmt::format("a {} m pendulum swings with a period of {:.3g} s: the "
                                        "shaper's delay is {:.3g} control periods (at most {:.0e})",
                                        km.L, swing, samples(0.5 * swing), kMaxBufferSamples));
  if (samples(p.feedback.delay_factor * swing) > kMaxBufferSamples)
    fb.fail_either(
        "delay_factor",
        fmt::format("gives a delay of {:.3g} s, {:.3g} control periods (at most {:.0e})",
                    p.feedback.delay_factor * swing, samples(p.feedback.delay_factor * swing),
                    kMaxBufferSamples),
        length_key,
        fmt::format("a {} m pendulum swings with a period of {:.3g} s: the delayed "
                    "feedback's delay is {:.3g} control periods (at most {:.0e})",
                    km.L, swing, samples(p.feedback.delay_factor * swing), kMaxBufferSamples));
  if (samples(p.sigmoid.window) > kMaxBufferSamples)
    sg.fail("window", fmt::format("is {:.3g} control periods (at most {:.0e})",
                                  samples(p.sigmoid.window), kMaxBufferSamples));
  return spec;
}

// A vector's item as messages name it: "controller.l_d_deg[2] = 120".
std::string item(const Section& s, const std::string& key, std::size_t k, double deg) {
  return fmt::format("{}[{}] = {}", s.key_path(key), k, deg);
}

// Ch. 5 / Ch. 6 formations of wires from the load (elevation mu, azimuth l, length L): two
// vehicles on one point, or two wires along one line, are rejected naming both.
void check_wire_formation(const Section& s, const std::string& mu_key, const std::string& l_key,
                          const std::vector<double>& mu, const std::vector<double>& l,
                          const std::vector<double>& length) {
  const auto dir = [&](std::size_t k) {
    return Eigen::Vector3d(std::cos(mu[k]) * std::cos(l[k]), std::cos(mu[k]) * std::sin(l[k]),
                           -std::sin(mu[k]));
  };
  for (std::size_t j = 0; j < mu.size(); ++j)
    for (std::size_t i = 0; i < j; ++i) {
      const double gap = (length[i] * dir(i) - length[j] * dir(j)).norm();
      const double angle = std::acos(std::clamp(dir(i).dot(dir(j)), -1.0, 1.0)) / kDeg;
      if (gap >= kMinSeparation && angle >= kMinWireAngleDeg) continue;
      // Blame the azimuths when the user wrote them, else the elevations.
      const bool az = s.has(l_key) || !s.has(mu_key);
      const std::string& key = az ? l_key : mu_key;
      const std::vector<double>& v = az ? l : mu;
      const std::string what =
          gap < kMinSeparation
              ? fmt::format("put vehicles {} and {} {:.3g} m apart (at least {} m)", i + 1, j + 1,
                            gap, kMinSeparation)
              : fmt::format(
                    "put the wires of vehicles {} and {} along one line ({:.3g} deg "
                    "apart, at least {} deg)",
                    i + 1, j + 1, angle, kMinWireAngleDeg);
      s.fail(key, fmt::format("{}{} and {} {}{}", s.has(key) ? "" : "the default ",
                              item(s, key, i, v[i] / kDeg), item(s, key, j, v[j] / kDeg), what,
                              s.has(key) ? "" : fmt::format("; set {}", s.key_path(key))));
    }
}

// Ch. 7 desired positions x^d (or the initial positions they default to): no two within
// kMinSeparation, and two vehicles on cables to the load no farther apart than the cables reach.
void check_desired(const Section& ctl, const MultibodySimModel& w,
                   const std::vector<Eigen::Vector3d>& x_d, bool given) {
  const auto where = [&](std::size_t k) {
    return given ? fmt::format("controller.desired[{}].p", k)
                 : fmt::format("uavs[{}].initial.p", k);
  };
  const auto vec = [](const Eigen::Vector3d& v) {
    return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
  };
  // The cable from vehicle k to the load (its length), if any.
  const auto reach = [&](std::size_t k) {
    for (const CableSpec& c : w.mb.cables)
      if ((c.body_a == static_cast<int>(k) && c.body_b == w.load) ||
          (c.body_b == static_cast<int>(k) && c.body_a == w.load))
        return c.length;
    return -1.0;
  };
  const std::string note = given ? "" : " (the default controller.desired: the initial positions)";
  for (std::size_t j = 0; j < x_d.size(); ++j)
    for (std::size_t i = 0; i < j; ++i) {
      const double gap = (x_d[i] - x_d[j]).norm();
      if (gap < kMinSeparation)
        ctl.fail_path(where(j),
                      fmt::format("{} is {:.3g} m from {} = {}{}: two vehicles cannot hold one "
                                  "point (at least {} m apart)",
                                  vec(x_d[j]), gap, where(i), vec(x_d[i]), note, kMinSeparation));
      const double ri = reach(i), rj = reach(j);
      if (ri > 0 && rj > 0 && gap >= ri + rj)
        ctl.fail_path(where(j),
                      fmt::format("{} is {:.3g} m from {} = {}{}, but their cables to the load "
                                  "({} m + {} m) reach at most {} m apart",
                                  vec(x_d[j]), gap, where(i), vec(x_d[i]), note, ri, rj, ri + rj));
    }
}

// Chapter 7 formation controller of a multibody scenario.
std::shared_ptr<const ControllerSpec> read_passivity(Section& ctl, const ControllerWorld& cw) {
  const MultibodySimModel& w = *cw.multibody;
  auto spec = std::make_shared<PassivitySpec>();
  PassivityParams& p = spec->params;
  const int n = static_cast<int>(w.uavs.size());
  p.design = static_cast<int>(ctl.integer("design", 2, 1, 2));
  Section gs = ctl.child("graph");
  const std::string gt = gs.choice("type", "complete", {"complete", "ring", "edges"});
  std::vector<Section> edges = gs.list("edges");
  if (gt == "edges") {
    p.graph.n = n;
    for (Section& e : edges) {
      const long h = e.integer("head", 1, 1, n), t = e.integer("tail", 2, 1, n);
      if (h == t) e.fail("tail", "an edge must join two different vehicles");
      e.finish();
      p.graph.edges.emplace_back(static_cast<int>(h - 1), static_cast<int>(t - 1));
    }
    if (p.graph.edges.empty()) gs.fail("edges", "must list the edges for graph type 'edges'");
  } else {
    p.graph = gt == "ring" ? ring_graph(n) : complete_graph(n);
  }
  if (!is_connected(p.graph))
    gs.fail("edges", fmt::format("the UAV graph is not connected ({} vehicles, {} edges)", n,
                                 p.graph.edges.size()));
  gs.finish();
  // Desired positions x^d: default the initial formation (as in the field trial).
  std::vector<Section> xd = ctl.list("desired");
  if (!xd.empty() && static_cast<int>(xd.size()) != n)
    ctl.fail("desired",
             fmt::format("must list {} desired positions, one per vehicle (got {})", n, xd.size()));
  for (int i = 0; i < n; ++i) {
    if (xd.empty()) {
      p.x_d.push_back(w.initial[static_cast<std::size_t>(i)].p);
    } else {
      p.x_d.push_back(xd[static_cast<std::size_t>(i)].vec3("p", Eigen::Vector3d::Zero()));
      xd[static_cast<std::size_t>(i)].finish();
    }
  }
  check_desired(ctl, w, p.x_d, !xd.empty());
  Section g = ctl.child("gains");
  p.spring = g.choice("spring", "linear", {"linear", "cubic"}) == "cubic" ? SpringKind::kCubic
                                                                          : SpringKind::kLinear;
  p.kappa = g.vec3("kappa", p.kappa, positive());
  p.kappa3 = g.number("kappa3", 0.0, non_negative());
  p.k_v = g.number("k_v", p.k_v, positive());
  p.k_delta = g.number("k_delta", p.k_delta, positive());
  p.k = g.number("k", p.k, positive());
  p.Gamma = g.vec3("Gamma", p.Gamma, positive());
  p.Lambda = g.vec3("Lambda", p.Lambda, positive());
  g.finish();
  Section sat = ctl.child("saturation");
  p.saturate = sat.boolean("enabled", false);
  p.theta_max = sat.number("theta_max", 20.0, positive());
  sat.finish();
  Section mi = ctl.child("mission");
  p.mission.accel_max = mi.number("accel_max", 1.0, positive());
  double last_t = -1;
  for (Section seg : mi.list("segments")) {
    MissionSegment ms;
    ms.t = seg.number("t", 0.0, non_negative());
    if (ms.t < last_t)
      seg.fail("t", seg.has("t") ? fmt::format("segments must be in time order (got {} after {})",
                                               ms.t, last_t)
                                 : fmt::format("is required after a segment at t = {} (the "
                                               "default 0 would go back in time)",
                                               last_t));
    last_t = ms.t;
    ms.v = seg.vec3("v", Eigen::Vector3d::Zero());
    seg.finish();
    p.mission.segments.push_back(ms);
  }
  mi.finish();
  return spec;
}

// Controllers that read each vehicle's own load cell: vehicle k must hang on cable k to the load.
void require_own_cables(const Section& ctl, const MultibodySimModel& w, const char* what,
                        const char* measures) {
  for (std::size_t k = 0; k < w.uavs.size(); ++k) {
    const bool ok = k < w.mb.cables.size() && w.mb.cables[k].body_a == static_cast<int>(k) &&
                    w.mb.cables[k].body_b == w.load;
    if (!ok)
      ctl.fail("type", fmt::format("the {} controller needs cable {} from uav{} to load (each "
                                   "vehicle measures its own {})",
                                   what, k + 1, k + 1, measures));
  }
}

// Chapter 5 kinematic controller: vehicle k must hang on cable k to the load.
std::shared_ptr<const ControllerSpec> read_kinematic(Section& ctl, const ControllerWorld& cw) {
  const MultibodySimModel& w = *cw.multibody;
  auto spec = std::make_shared<KinematicSpec>();
  KinematicParams& p = spec->params;
  require_own_cables(ctl, w, "kinematic", "wire");  // (before cable k is read)
  for (std::size_t k = 0; k < w.uavs.size(); ++k)
    spec->wire_length.push_back(w.mb.cables[k].length);
  const std::size_t n = w.uavs.size();
  p.k1 = ctl.number("k1", p.k1, positive());
  p.k2 = ctl.number("k2", p.k2, positive());
  p.Kp = ctl.vec3("Kp", p.Kp, positive());
  p.Kd = ctl.vec3("Kd", p.Kd, non_negative());
  p.v_max = ctl.number("v_max", p.v_max, positive());
  // mu = 90 deg (straight above the load) leaves the azimuth l undefined (as in Ch. 6).
  const Eigen::VectorXd mu =
      ctl.vector("mu_d_deg", Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 45.0),
                 static_cast<Eigen::Index>(n), in_range(-89.0, 89.0));
  Eigen::VectorXd ld0(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k)
    ld0(static_cast<Eigen::Index>(k)) =
        -180.0 + 360.0 * static_cast<double>(k + 1) / static_cast<double>(n);
  const Eigen::VectorXd ld =
      ctl.vector("l_d_deg", ld0, static_cast<Eigen::Index>(n), in_range(-180.0, 180.0));
  for (std::size_t k = 0; k < n; ++k) {
    p.mu_d.push_back(mu(static_cast<Eigen::Index>(k)) * kDeg);
    p.l_d.push_back(ld(static_cast<Eigen::Index>(k)) * kDeg);
  }
  check_wire_formation(ctl, "mu_d_deg", "l_d_deg", p.mu_d, p.l_d, spec->wire_length);
  if (std::none_of(p.mu_d.begin(), p.mu_d.end(), [](double m) { return m > 0; }))
    ctl.fail("mu_d_deg",
             "no wire points up from the load (every mu_d_deg <= 0): the wires cannot hold it");
  Section t = ctl.child("transport");
  p.transport = t.boolean("enabled", false);
  p.load_target = t.vec3("target", Eigen::Vector3d::Zero());
  p.K_l = t.number("K_l", p.K_l, positive());
  p.transport_start = t.number("start", p.transport_start, non_negative());
  p.transport_speed_max = t.number("speed_max", p.transport_speed_max, positive());
  p.transport_accel_max = t.number("accel_max", p.transport_accel_max, positive());
  t.finish();
  return spec;
}

// Chapter 6 coordinated path following: vehicle k on cable k; the formation's wire lengths are
// the cables'.
std::shared_ptr<const ControllerSpec> read_path_following(Section& ctl, const ControllerWorld& cw) {
  const MultibodySimModel& w = *cw.multibody;
  auto spec = std::make_shared<PathFollowingSpec>();
  PathFollowingParams& p = spec->params;
  const std::size_t n = w.uavs.size();
  const auto ni = static_cast<Eigen::Index>(n);
  require_own_cables(ctl, w, "path-following", "load force");
  p.g = w.mb.g;
  p.path.g = w.mb.g;
  Section path = ctl.child("path");
  const std::string kind = path.choice("type", "circle", {"circle", "line"});
  p.path.path.kind = kind == "circle" ? LoadPathKind::kCircle : LoadPathKind::kLine;
  p.path.path.origin = path.vec3("origin", p.path.path.origin);
  if (p.path.path.kind == LoadPathKind::kCircle)
    p.path.path.radius = path.number("radius", p.path.path.radius, positive());
  p.path.path.heading = path.number("heading_deg", 0.0) * kDeg;
  if (p.path.path.kind == LoadPathKind::kCircle)
    p.path.path.turn = path.choice("turn", "right", {"right", "left"}) == "right" ? 1.0 : -1.0;
  path.finish();
  Section sp = ctl.child("speed");
  SpeedProfileParams& s = p.path.speed;
  s.v0 = sp.number("v0", s.v0, non_negative());
  s.v_max = sp.number("v_max", s.v_max, positive());
  s.v_end = sp.number("v_end", s.v_end, non_negative());
  s.accel_end = sp.number("accel_end", s.accel_end, positive());
  s.decel_start = sp.number("decel_start", s.decel_start, positive());
  s.stop = sp.number("stop", s.stop, positive());
  // Each against the one before it; a default is not blamed for the user's value.
  if (s.decel_start < s.accel_end)
    sp.fail_either(
        "decel_start",
        fmt::format("must be >= accel_end = {} (got {})", s.accel_end, s.decel_start),
        sp.key_path("accel_end"),
        fmt::format("{} is after the default {} = {}; set {} too", s.accel_end,
                    sp.key_path("decel_start"), s.decel_start, sp.key_path("decel_start")));
  if (s.stop <= s.decel_start)
    sp.fail_either("stop",
                   fmt::format("must be > decel_start = {} (got {})", s.decel_start, s.stop),
                   sp.key_path("decel_start"),
                   fmt::format("{} is not before the default {} = {}; set {} too", s.decel_start,
                               sp.key_path("stop"), s.stop, sp.key_path("stop")));
  sp.finish();
  Section f = ctl.child("formation");
  Eigen::VectorXd ld0(ni);
  for (std::size_t k = 0; k < n; ++k)
    ld0(static_cast<Eigen::Index>(k)) = 360.0 * static_cast<double>(k) / static_cast<double>(n);
  const Eigen::VectorXd mu =
      f.vector("mu_deg", Eigen::VectorXd::Constant(ni, 60.0), ni, in_range(-89.0, 89.0));
  const Eigen::VectorXd l = f.vector("l_deg", ld0, ni, in_range(-360.0, 360.0));
  f.finish();
  for (std::size_t k = 0; k < n; ++k) {
    p.path.mu.push_back(mu(static_cast<Eigen::Index>(k)) * kDeg);
    p.path.l.push_back(l(static_cast<Eigen::Index>(k)) * kDeg);
    p.path.length.push_back(w.mb.cables[k].length);
  }
  check_wire_formation(f, "mu_deg", "l_deg", p.path.mu, p.path.l, p.path.length);
  p.path.tilt = ctl.boolean("tilt", true);
  p.coordinate = ctl.boolean("coordinate", true);
  const Eigen::VectorXd g0 = ctl.vector("gamma0", Eigen::VectorXd::Zero(ni), ni);
  for (std::size_t k = 0; k < n; ++k) p.gamma0.push_back(g0(static_cast<Eigen::Index>(k)));
  Section g = ctl.child("gains");
  p.Kp = g.vec3("Kp", p.Kp, positive());
  p.Kd = g.vec3("Kd", p.Kd, positive());
  p.k_psi = g.number("k_psi", p.k_psi, positive());
  p.k_eta = g.number("k_eta", p.k_eta, positive());
  p.K1 = g.number("K1", p.K1, positive());
  p.K2 = g.number("K2", p.K2, positive());
  p.D = g.vec3("D", p.D, non_negative());
  g.finish();
  // (6.47)-(6.49) the communication graph, as an adjacency list of 1-based vehicle numbers.
  Section gs = ctl.child("graph");
  const std::string gt = gs.choice("type", "adjacency", {"adjacency", "complete", "line", "ring"});
  const std::vector<std::vector<long>> adj = gs.integer_lists("adjacency", 1, static_cast<long>(n));
  if (gt == "adjacency") {
    if (adj.size() != n)
      gs.fail("adjacency", fmt::format("must list the neighbours of each of the {} vehicles "
                                       "(got {} lists)",
                                       n, adj.size()));
    std::vector<std::vector<int>> a0(n);
    for (std::size_t k = 0; k < n; ++k)
      for (const long j : adj[k]) a0[k].push_back(static_cast<int>(j - 1));
    const std::string e = graph_from_adjacency(a0, p.graph);
    if (!e.empty()) gs.fail("adjacency", e);
  } else {
    const int ni2 = static_cast<int>(n);
    p.graph = gt == "complete" ? complete_graph(ni2)
              : gt == "line"   ? line_graph(ni2)
                               : ring_graph(ni2);
  }
  if (!is_connected(p.graph))
    gs.fail(gt == "adjacency" ? "adjacency" : "type",
            fmt::format("the communication graph is not connected ({} vehicles, {} links): "
                        "coordination needs a path between every two vehicles",
                        n, p.graph.edges.size()));
  gs.finish();
  return spec;
}

std::vector<ControllerType> builtin_types() {
  // Contract cases: each controller in its own thesis case (the first 10 s of it).
  const auto in = [](const char* scenario) { return std::vector<ContractCase>{{scenario, {}}}; };
  ControllerType none{
      "none", {"single_lift", "multibody"}, "no feedback: a scripted force", read_open_loop, {}};
  ControllerType bs{"backstepping",
                    {"single_lift"},
                    "Ch. 3 backstepping with swing damping (Figure 3.16)",
                    read_backstepping,
                    in("ch3_step_damped")};
  ControllerType cc{"cancel_constraint",
                    {"multibody"},
                    "Ch. 4 Section 4.4.3: cancel the measured cable force",
                    read_cancel_constraint,
                    in("ch4_three_offset")};
  ControllerType kin{"kinematic",
                     {"multibody"},
                     "Ch. 5 distributed kinematic control",
                     read_kinematic,
                     in("ch5_formation")};
  ControllerType pf{"path_following",
                    {"multibody"},
                    "Ch. 6 coordinated path following",
                    read_path_following,
                    in("ch6_circle")};
  ControllerType pa{"passivity",
                    {"multibody"},
                    "Ch. 7 passivity-based formation control (Designs 1, 2)",
                    read_passivity,
                    {{"ch7_design1", {}}, {"ch7_design2_rtk_fused", {}}}};
  ControllerType nr = net_recovery_controller_type();
  nr.contract = in("ch8_recovery");
  return {none, bs, cc, kin, pf, pa, nr};
}

struct Registry {
  std::mutex mu;
  std::vector<ControllerType> types = builtin_types();
};

Registry& registry() {
  static Registry r;
  return r;
}

bool serves(const ControllerType& t, const std::string& family) {
  return std::find(t.families.begin(), t.families.end(), family) != t.families.end();
}

}  // namespace

void register_controller(ControllerType type) {
  if (type.name.empty() || !type.read || type.families.empty())
    throw std::invalid_argument("register_controller: a type needs a name, a reader and a family");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  for (const ControllerType& t : r.types)
    if (t.name == type.name)
      for (const std::string& f : type.families)
        if (serves(t, f))
          throw std::invalid_argument(
              fmt::format("register_controller: '{}' is already registered for {}", type.name, f));
  r.types.push_back(std::move(type));
}

std::vector<ControllerType> controller_types() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mu);
  return r.types;
}

std::vector<std::string> controller_names(const std::string& family) {
  std::vector<std::string> out;
  for (const ControllerType& t : controller_types())
    if (serves(t, family)) out.push_back(t.name);
  return out;
}

std::shared_ptr<const ControllerSpec> read_controller(Section& ctl, const ControllerWorld& w,
                                                      const std::string& def) {
  const std::vector<std::string> names = controller_names(w.family);
  const std::string type = ctl.text("type", def);
  for (const ControllerType& t : controller_types()) {
    if (t.name != type || !serves(t, w.family)) continue;
    std::shared_ptr<const ControllerSpec> spec = t.read(ctl, w);
    if (!spec) ctl.fail("type", fmt::format("the '{}' controller's reader made nothing", type));
    ctl.finish();
    return spec;
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  ctl.fail("type", fmt::format("unknown controller {} for a {} scenario (registered: {})",
                               echo(type), w.family, list));
}

}  // namespace slung::scenario
