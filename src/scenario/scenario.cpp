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

namespace {}  // namespace

// The sensor grid of the perfect profile, and the scenario-wide on-board sensors.
void read_sensors_and_log(Section& root, SimRates& r, VehicleSensorParams& vs, bool with_gnss) {
  Section sens = root.child("sensors");
  r.sensor_period = sens.number("period", 0.01, positive());
  check_period(sens, "period", r.sensor_period, r.dt);
  read_vehicle_sensors(sens, vs, r.dt, with_gnss);
  sens.finish();
}

void read_control_period(Section& ctl, SimRates& r) {
  r.control_period = ctl.number("period", 0.01, positive());
  check_period(ctl, "period", r.control_period, r.dt);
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
  Section ctl = root.child("controller");
  read_control_period(ctl, m.rates);
  ControllerWorld cw;
  cw.family = "single_lift";
  cw.control_period = m.rates.control_period;
  cw.single_lift = &m;
  m.controller = read_controller(ctl, cw, "backstepping");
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
  std::vector<OpenLoopVehicle> scripted;  // the uavs' force keys, for controller type none
  for (std::size_t k = 0; k < uavs.size(); ++k) {
    Section& u = uavs[k];
    MbUav uav;
    uav.body = static_cast<int>(k);
    read_multirotor(u, uav.params, uav.autopilot);
    uav.angular_damping = u.number("angular_damping", 0.0, non_negative());
    OpenLoopVehicle ol;
    ol.force = u.vec3("force", Eigen::Vector3d(0, 0, -uav.params.mass * 9.81));
    ol.amplitude = u.vec3("force_sine_amplitude", Eigen::Vector3d::Zero());
    ol.frequency = u.number("force_sine_hz", 0.0, non_negative());
    scripted.push_back(ol);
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
  read_control_period(ctl, w.rates);
  ControllerWorld cw;
  cw.family = "multibody";
  cw.vehicles = static_cast<int>(w.uavs.size());
  cw.control_period = w.rates.control_period;
  cw.multibody = &w;
  cw.scripted = scripted;
  w.controller = read_controller(ctl, cw, "none");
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

Scenario with_seed(const Scenario& s, std::uint64_t seed) {
  Scenario out = s;
  out.seed = seed;
  // A YAML::Node copy shares the tree and assigning to it writes through: rebind to a clone.
  out.resolved.reset(YAML::Clone(s.resolved));
  out.resolved["sim"]["seed"] = seed;
  return out;
}

double duration(const Scenario& s) {
  if (s.family == "recovery") return s.recovery.rates.duration;
  return s.family == "multibody" ? s.multibody.rates.duration : s.single_lift.rates.duration;
}

int vehicle_count(const Scenario& s) {
  if (s.family == "recovery") return static_cast<int>(s.recovery.uavs.size());
  if (s.family == "multibody") return static_cast<int>(s.multibody.uavs.size());
  return 1;
}

}  // namespace slung::scenario
