#include "slung/scenario/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "slung/scenario/common.hpp"
#include "slung/scenario/platform_scenario.hpp"

namespace slung::scenario {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace
// Readers shared with the other families (scenario/common.hpp).

void read_drag(Section s, DragParams& d) {
  d.linear = s.number("linear", d.linear, non_negative());
  d.quadratic = s.number("quadratic", d.quadratic, non_negative());
  s.finish();
}

void read_wind(Section s, WindParams& w) {
  w.mean = s.vec3("mean", w.mean);
  for (Section g : s.list("gusts")) {
    GustParams gp;
    gp.start = g.number("start", 0.0, non_negative());
    gp.duration = g.number("duration", 1.0, positive());
    gp.amplitude = g.vec3("amplitude", gp.amplitude);
    g.finish();
    w.gusts.push_back(gp);
  }
  Section d = s.child("dryden");
  w.dryden.enabled = d.boolean("enabled", false);
  w.dryden.sigma = d.vec3("sigma", w.dryden.sigma, non_negative());
  w.dryden.length = d.vec3("length", w.dryden.length, positive());
  w.dryden.airspeed = d.number("airspeed", w.dryden.airspeed, positive());
  d.finish();
  s.finish();
}

void read_rates(Section& root, SimSettings m, std::uint64_t& seed, long long seed_override) {
  Section sim = root.child("sim");
  SimRates& r = m.rates;
  r.duration = sim.number("duration", 40.0, positive());
  r.dt = sim.number("dt", 0.001, positive());
  const std::string integ = sim.choice("integrator", "rk4", {"rk4", "rk45"});
  m.integrator = integ == "rk4" ? IntegratorKind::kRk4 : IntegratorKind::kRk45;
  m.rk45.rtol = sim.number("rtol", 1e-9, positive());
  m.rk45.atol = sim.number("atol", 1e-12, positive());
  const long s = sim.integer("seed", 1, 0, 2147483647);
  seed = seed_override >= 0 ? static_cast<std::uint64_t>(seed_override)
                            : static_cast<std::uint64_t>(s);
  if (!is_multiple(r.duration, r.dt))
    sim.fail("duration", fmt::format("must be a whole number of physics steps dt = {} s (got {})",
                                     r.dt, r.duration));
  sim.finish();
}

void read_multirotor(Section& uav, MultirotorParams& mr, AutopilotParams& ap_out) {
  mr.mass = uav.required_number("mass", positive());
  mr.inertia = uav.vec3("inertia", mr.inertia, positive());
  mr.thrust_min = uav.number("thrust_min", mr.thrust_min, non_negative());
  mr.thrust_max = uav.number("thrust_max", mr.thrust_max, positive());
  if (mr.thrust_max <= mr.thrust_min)
    uav.fail("thrust_max",
             fmt::format("must be > thrust_min = {} (got {})", mr.thrust_min, mr.thrust_max));
  read_drag(uav.child("drag"), mr.drag);
  Section ap = uav.child("autopilot");
  ap_out.mode = ap.choice("mode", "attitude", {"attitude", "ideal"}) == "ideal"
                    ? AutopilotMode::kIdealForce
                    : AutopilotMode::kAttitude;
  ap_out.bandwidth = ap.number("bandwidth", ap_out.bandwidth, positive());
  ap_out.damping = ap.number("damping", ap_out.damping, positive());
  ap_out.tilt_max = ap.number("tilt_max_deg", 35.0, in_range(1.0, 80.0)) * kDeg;
  ap.finish();
}

void check_period(Section& s, const std::string& key, double period, double dt) {
  if (!is_multiple(period, dt))
    s.fail(key, fmt::format("must be a whole multiple of the physics step sim.dt = {} s (got {})",
                            dt, period));
}

namespace {

void read_controller(Section c, SingleLiftModel& m) {
  const std::string type = c.choice("type", "backstepping", {"backstepping", "none"});
  m.controller = type == "none" ? ControllerKind::kNone : ControllerKind::kCh3;
  m.rates.control_period = c.number("period", 0.01, positive());
  check_period(c, "period", m.rates.control_period, m.rates.dt);
  m.open_loop_force =
      c.vec3("open_loop_force", Eigen::Vector3d(0, 0, -(m.plant.m_c + m.plant.m_L) * m.plant.g));
  Ch3ControllerParams& p = m.ch3;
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
  for (Section w : t.list("waypoints")) {
    Waypoint wp;
    wp.p = w.vec3("p", m.initial.p);
    wp.hold = w.number("hold", 0.0, non_negative());
    w.finish();
    p.trajectory.waypoints.push_back(wp);
  }
  if (kind == "waypoints" && p.trajectory.waypoints.empty() && m.controller == ControllerKind::kCh3)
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
  check_period(sg, "window", p.sigmoid.window, m.rates.control_period);
  sg.finish();
  c.finish();
}

}  // namespace

// The sensor grid of the perfect profile, and the scenario-wide on-board sensors.
void read_sensors_and_log(Section& root, SimRates& r, VehicleSensorParams& vs, bool with_gnss) {
  Section sens = root.child("sensors");
  r.sensor_period = sens.number("period", 0.01, positive());
  check_period(sens, "period", r.sensor_period, r.dt);
  read_vehicle_sensors(sens, vs, r.dt, with_gnss);
  sens.finish();
}

void read_log(Section& root, SimRates& r) {
  Section log = root.child("log");
  const double rate = log.number("rate_hz", 1.0 / r.control_period, positive());
  r.log_period = 1.0 / rate;
  if (!is_multiple(r.log_period, r.dt))
    log.fail("rate_hz",
             fmt::format("its period 1/rate_hz must be a whole multiple of sim.dt = {} s "
                         "(got {} Hz)",
                         r.dt, rate));
  log.finish();
}

namespace {

void read_single_lift(Section& root, Scenario& sc, long long seed_override) {
  SingleLiftModel& m = sc.single_lift;
  read_rates(root, {m.rates, m.integrator, m.rk45}, sc.seed, seed_override);

  Section uav = root.child("uav");
  read_multirotor(uav, m.uav, m.autopilot);
  m.plant.m_c = m.uav.mass;
  Section ui = uav.child("initial");
  m.initial.p = ui.vec3("p", m.initial.p);
  m.initial.v = ui.vec3("v", m.initial.v);
  m.initial.yaw = ui.number("yaw_deg", 0.0) * kDeg;
  ui.finish();
  uav.finish();

  Section load = root.child("load");
  m.plant.m_L = load.required_number("mass", positive());
  m.plant.L = load.required_number("length", positive());
  m.plant.d = load.number("damping", 0.0, non_negative());
  m.plant.epsilon = load.number("epsilon", 0.0, non_negative());
  read_drag(load.child("drag"), m.load_drag);
  Section li = load.child("initial");
  m.initial.phi_L = li.number("phi_deg", 0.0, in_range(-80, 80)) * kDeg;
  m.initial.theta_L = li.number("theta_deg", 0.0, in_range(-80, 80)) * kDeg;
  m.initial.dphi_L = li.number("dphi_deg_s", 0.0) * kDeg;
  m.initial.dtheta_L = li.number("dtheta_deg_s", 0.0) * kDeg;
  li.finish();
  load.finish();

  read_wind(root.child("wind"), m.wind);
  read_sensors_and_log(root, m.rates, m.sensors);
  read_controller(root.child("controller"), m);
  read_log(root, m.rates);
}

}  // namespace

// Initial pose of one body: position, velocity, zyx attitude in degrees, body rate.
MbInitialBody read_initial(Section s, const Eigen::Vector3d& p_def) {
  MbInitialBody in;
  in.p = s.vec3("p", p_def);
  in.v = s.vec3("v", Eigen::Vector3d::Zero());
  const Eigen::Vector3d att = s.vec3("att_deg", Eigen::Vector3d::Zero()) * kDeg;
  in.q = quat_from_euler(att.x(), att.y(), att.z());
  in.omega = s.vec3("omega", Eigen::Vector3d::Zero());
  s.finish();
  return in;
}

namespace {

// Chapter 7 formation controller of a multibody scenario.
void read_passivity(Section& ctl, MultibodySimModel& w) {
  PassivityParams& p = w.passivity;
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
      seg.fail("t", fmt::format("segments must be in time order (got {} after {})", ms.t, last_t));
    last_t = ms.t;
    ms.v = seg.vec3("v", Eigen::Vector3d::Zero());
    seg.finish();
    p.mission.segments.push_back(ms);
  }
  mi.finish();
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
void read_kinematic(Section& ctl, MultibodySimModel& w) {
  KinematicParams& p = w.kinematic;
  const std::size_t n = w.uavs.size();
  require_own_cables(ctl, w, "kinematic", "wire");
  p.k1 = ctl.number("k1", p.k1, positive());
  p.k2 = ctl.number("k2", p.k2, positive());
  p.Kp = ctl.vec3("Kp", p.Kp, positive());
  p.Kd = ctl.vec3("Kd", p.Kd, non_negative());
  p.v_max = ctl.number("v_max", p.v_max, positive());
  const Eigen::VectorXd mu =
      ctl.vector("mu_d_deg", Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n), 45.0),
                 static_cast<Eigen::Index>(n), in_range(-89.0, 90.0));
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
  Section t = ctl.child("transport");
  p.transport = t.boolean("enabled", false);
  p.load_target = t.vec3("target", Eigen::Vector3d::Zero());
  p.K_l = t.number("K_l", p.K_l, positive());
  p.transport_start = t.number("start", p.transport_start, non_negative());
  p.transport_speed_max = t.number("speed_max", p.transport_speed_max, positive());
  p.transport_accel_max = t.number("accel_max", p.transport_accel_max, positive());
  t.finish();
}

// Chapter 6 coordinated path following: vehicle k on cable k; the formation's wire lengths are
// the cables'.
void read_path_following(Section& ctl, MultibodySimModel& w) {
  PathFollowingParams& p = w.path_following;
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
  if (s.decel_start < s.accel_end)
    sp.fail("decel_start",
            fmt::format("must be >= accel_end = {} (got {})", s.accel_end, s.decel_start));
  if (s.stop <= s.decel_start)
    sp.fail("stop", fmt::format("must be > decel_start = {} (got {})", s.decel_start, s.stop));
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
}

void read_multibody(Section& root, Scenario& sc, long long seed_override) {
  MultibodySimModel& w = sc.multibody;
  read_rates(root, {w.rates, w.integrator, w.rk45}, sc.seed, seed_override);
  Section st = root.child("stabilization");
  w.mb.stabilization.enabled = st.boolean("enabled", true);
  w.mb.stabilization.alpha = st.number("alpha", w.mb.stabilization.alpha, non_negative());
  w.mb.stabilization.beta = st.number("beta", w.mb.stabilization.beta, non_negative());
  st.finish();

  // Multirotors uav1..uavN, then the load.
  std::vector<Section> uavs = root.list("uavs");
  if (uavs.empty()) root.fail("uavs", "must list at least one multirotor");
  if (uavs.size() > 64)
    root.fail("uavs", fmt::format("at most 64 multirotors (got {})", uavs.size()));
  std::map<std::string, int> body_of;
  std::vector<Section> uav_sensors;
  for (std::size_t k = 0; k < uavs.size(); ++k) {
    Section& u = uavs[k];
    MbUav uav;
    uav.body = static_cast<int>(k);
    read_multirotor(u, uav.params, uav.autopilot);
    uav.angular_damping = u.number("angular_damping", 0.0, non_negative());
    uav.force = u.vec3("force", Eigen::Vector3d(0, 0, -uav.params.mass * 9.81));
    uav.force_amplitude = u.vec3("force_sine_amplitude", Eigen::Vector3d::Zero());
    uav.force_frequency = u.number("force_sine_hz", 0.0, non_negative());
    uav_sensors.push_back(u.child("sensors"));
    w.initial.push_back(
        read_initial(u.child("initial"), Eigen::Vector3d(2.0 * static_cast<double>(k), 0, -10)));
    u.finish();
    const std::string name = "uav" + std::to_string(k + 1);
    w.mb.bodies.push_back({name, BodyKind::kRigid, uav.params.mass, uav.params.inertia});
    body_of[name] = static_cast<int>(k);
    w.uavs.push_back(uav);
  }
  Section load = root.child("load");
  const std::string kind = load.choice("kind", "point", {"point", "rigid"});
  BodySpec lb{"load", kind == "rigid" ? BodyKind::kRigid : BodyKind::kPoint,
              load.required_number("mass", positive()), Eigen::Vector3d(0.02, 0.02, 0.02)};
  lb.inertia = load.vec3("inertia", lb.inertia, positive());
  read_drag(load.child("drag"), w.load_drag);
  w.initial.push_back(read_initial(load.child("initial"), Eigen::Vector3d(0, 0, -8)));
  load.finish();
  w.load = static_cast<int>(w.mb.bodies.size());
  body_of["load"] = w.load;
  w.mb.bodies.push_back(lb);
  w.mb.finalize();

  // Cables, each checked against the initial geometry.
  MbVector x0(w.mb.nx);
  for (std::size_t b = 0; b < w.mb.bodies.size(); ++b)
    mb_set_body(w.mb, x0, static_cast<int>(b), w.initial[b].p, w.initial[b].v, w.initial[b].q,
                w.initial[b].omega);
  std::vector<Section> cables = root.list("cables");
  for (std::size_t i = 0; i < cables.size(); ++i) {
    Section& c = cables[i];
    CableSpec cs;
    const auto body = [&](const std::string& key) {
      const std::string n = c.text(key, "");
      const auto it = body_of.find(n);
      if (it == body_of.end())
        c.fail(key, fmt::format("unknown body '{}' (bodies: uav1..uav{}, load)", n, uavs.size()));
      return it->second;
    };
    cs.body_a = body("from");
    cs.body_b = body("to");
    if (cs.body_a == cs.body_b) c.fail("to", "a cable must join two different bodies");
    cs.r_a = c.vec3("from_point", Eigen::Vector3d::Zero());
    cs.r_b = c.vec3("to_point", Eigen::Vector3d::Zero());
    cs.length = c.required_number("length", positive());
    const std::string ck = c.choice("kind", "rigid", {"rigid", "elastic"});
    cs.kind = ck == "rigid" ? CableKind::kRigid : CableKind::kElastic;
    cs.stiffness =
        c.number("stiffness", cs.kind == CableKind::kElastic ? 2000.0 : 0.0, non_negative());
    cs.damping = c.number("damping", cs.kind == CableKind::kElastic ? 20.0 : 0.0, non_negative());
    cs.restitution = c.number("restitution", 0.0, in_range(0.0, 1.0));
    const bool slack = c.boolean("slack", false);
    if (cs.kind == CableKind::kElastic && cs.stiffness <= 0)
      c.fail("stiffness", "must be > 0 for an elastic cable (got 0)");
    // Initial distance between the attachment points.
    const auto end = [&](int b, const Eigen::Vector3d& r) {
      const bool rigid = w.mb.bodies[b].kind == BodyKind::kRigid;
      return Eigen::Vector3d(
          mb_position(w.mb, x0, b) +
          (rigid ? Eigen::Vector3d(mb_attitude(w.mb, x0, b) * r) : Eigen::Vector3d::Zero()));
    };
    const double dist = (end(cs.body_a, cs.r_a) - end(cs.body_b, cs.r_b)).norm();
    const double tol = 1e-6 * cs.length;
    if (cs.kind == CableKind::kRigid && dist > cs.length + tol)
      c.fail("length", fmt::format("the initial distance between the attachment points, {:.6g} m, "
                                   "exceeds the cable length {} m (a rigid cable cannot stretch)",
                                   dist, cs.length));
    if (cs.kind == CableKind::kRigid && !slack && dist < cs.length - tol)
      c.fail("length",
             fmt::format("the initial distance between the attachment points, {:.6g} m, is "
                         "shorter than the cable length {} m: set slack: true, or fix "
                         "the initial positions",
                         dist, cs.length));
    c.finish();
    w.mb.cables.push_back(cs);
    w.initially_slack.push_back(slack);
  }
  read_wind(root.child("wind"), w.wind);
  VehicleSensorParams all;
  read_sensors_and_log(root, w.rates, all);
  for (Section& s : uav_sensors) {
    VehicleSensorParams v = all;
    read_vehicle_sensors(s, v, w.rates.dt);
    s.finish();
    w.sensors.push_back(v);
  }
  w.links = read_links(root.child("links"), static_cast<int>(w.uavs.size()));
  Section ctl = root.child("controller");
  const std::string type = ctl.choice(
      "type", "none", {"none", "cancel_constraint", "passivity", "kinematic", "path_following"});
  w.controller = type == "none"                ? MbControllerKind::kNone
                 : type == "cancel_constraint" ? MbControllerKind::kCancelConstraint
                 : type == "passivity"         ? MbControllerKind::kPassivity
                 : type == "kinematic"         ? MbControllerKind::kKinematic
                                               : MbControllerKind::kPathFollowing;
  w.rates.control_period = ctl.number("period", 0.01, positive());
  check_period(ctl, "period", w.rates.control_period, w.rates.dt);
  if (w.controller == MbControllerKind::kPassivity) read_passivity(ctl, w);
  if (w.controller == MbControllerKind::kKinematic) read_kinematic(ctl, w);
  if (w.controller == MbControllerKind::kPathFollowing) read_path_following(ctl, w);
  ctl.finish();
  read_log(root, w.rates);
}

}  // namespace

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides,
                       long long seed_override) {
  YAML::Node doc = load_file(file);
  if (!doc.IsDefined() || doc.IsNull()) doc = YAML::Node(YAML::NodeType::Map);
  auto src = std::make_shared<Source>();
  src->file = file;
  for (const std::string& o : overrides) apply_override(doc, o, *src);
  Scenario sc;
  sc.file = file;
  sc.resolved = YAML::Node(YAML::NodeType::Map);
  Section root(doc, "", src, sc.resolved);
  sc.name = root.text("name", std::filesystem::path(file).stem().string());
  sc.description = root.text("description", "");
  sc.family = root.choice("model", "single_lift", {"single_lift", "multibody", "recovery"});
  if (sc.family == "recovery")
    read_recovery(root, sc, seed_override);
  else if (sc.family == "multibody")
    read_multibody(root, sc, seed_override);
  else
    read_single_lift(root, sc, seed_override);
  if (seed_override >= 0) sc.resolved["sim"]["seed"] = seed_override;
  root.finish();
  return sc;
}

std::string resolved_yaml(const Scenario& s) {
  YAML::Emitter e;
  e << s.resolved;
  return std::string(e.c_str()) + "\n";
}

}  // namespace slung::scenario
