#include "slung/scenario/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "slung/scenario/common.hpp"
#include "slung/scenario/platform_scenario.hpp"

namespace slung::scenario {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMinDt = 1e-6;        // s: sim.dt below a microsecond is a typo
constexpr double kMaxStepsCap = 1e12;  // sim.max_steps at most (about a year at 30 us a step)
constexpr std::size_t kMaxName = 100;  // bytes of the scenario name (a folder name)

// Empty when name is a plain file name (the run folder runs/NAME), else what is wrong.
std::string bad_name(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (!valid_utf8(name)) return "must be UTF-8 text";
  if (name.size() > kMaxName)
    return fmt::format("must be at most {} bytes (got {} bytes)", kMaxName, name.size());
  if (name == "." || name == "..") return "must not be '.' or '..'";
  if (name.find_first_of("/\\") != std::string::npos)
    return "must be a plain file name, without '/' or '\\'";
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      return "must not contain control characters";
  return {};
}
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
  Section rg = s.child("random_gusts");
  RandomGustParams& r = w.random_gusts;
  r.rate = rg.number("rate", r.rate, non_negative());
  r.amplitude = rg.vec3("amplitude", r.amplitude, non_negative());
  r.duration_min = rg.number("duration_min", r.duration_min, positive());
  r.duration_max = rg.number("duration_max", r.duration_max, positive());
  if (r.duration_max < r.duration_min)
    rg.fail("duration_max", fmt::format("must be at least duration_min ({})", num(r.duration_min)));
  r.start = rg.number("start", r.start, non_negative());
  r.until = rg.number("until", r.until, positive());
  rg.finish();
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
  if (r.dt < kMinDt) sim.fail("dt", fmt::format("must be at least {} s (got {})", kMinDt, r.dt));
  const std::string integ = sim.choice("integrator", "rk4", {"rk4", "rk45"});
  m.integrator = integ == "rk4" ? IntegratorKind::kRk4 : IntegratorKind::kRk45;
  m.rk45.rtol = sim.number("rtol", 1e-9, positive());
  m.rk45.atol = sim.number("atol", 1e-12, positive());
  const long s = sim.integer("seed", 1, 0, 2147483647);
  seed = seed_override >= 0 ? static_cast<std::uint64_t>(seed_override)
                            : static_cast<std::uint64_t>(s);
  // duration and dt together: blame dt when it is what the user changed (--set sim.dt alone, or
  // a dt with the default duration), else the duration.
  const bool blame_dt = (sim.overridden("sim.dt") && !sim.overridden("sim.duration")) ||
                        (sim.has("dt") && !sim.has("duration"));
  // The step-count limit: sim.max_steps (1e8 by default, 1250 x the longest bundled run), which
  // --set sim.max_steps raises.
  const double max_steps = sim.number("max_steps", 1e8, in_range(1, kMaxStepsCap));
  const double steps = r.duration / r.dt;
  if (steps > max_steps) {
    const std::string what = fmt::format(
        "sim.duration = {} s at sim.dt = {} s is {:.3g} physics steps, over sim.max_steps = {:.3g} "
        "(raise it with --set sim.max_steps=N to run it)",
        r.duration, r.dt, steps, max_steps);
    sim.fail(blame_dt ? "dt" : "duration", what);
  }
  if (!is_multiple(r.duration, r.dt)) {
    if (blame_dt)
      sim.fail("dt", fmt::format("{} s does not divide the {}sim.duration = {} s into whole "
                                 "physics steps{}",
                                 r.dt, sim.has("duration") ? "" : "default ", r.duration,
                                 sim.has("duration") ? "" : "; set sim.duration too"));
    sim.fail("duration", fmt::format("must be a whole number of physics steps dt = {} s (got {})",
                                     r.dt, r.duration));
  }
  sim.finish();
}

void read_multirotor(Section& uav, MultirotorParams& mr, AutopilotParams& ap_out) {
  mr.mass = uav.required_number("mass", positive());
  mr.inertia = uav.vec3("inertia", mr.inertia, positive());
  mr.thrust_min = uav.number("thrust_min", mr.thrust_min, non_negative());
  mr.thrust_max = uav.number("thrust_max", mr.thrust_max, positive());
  if (mr.thrust_max <= mr.thrust_min)
    uav.fail_either(
        "thrust_max",
        fmt::format("must be > thrust_min = {} (got {})", mr.thrust_min, mr.thrust_max),
        uav.key_path("thrust_min"),
        fmt::format("{} N is not below the default {} = {} N; set {} too", mr.thrust_min,
                    uav.key_path("thrust_max"), mr.thrust_max, uav.key_path("thrust_max")));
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

std::string default_period_conflict(const std::string& path, double period, double base) {
  return fmt::format("{} s {} the default {} = {} s; set {} too", base,
                     base > period ? "is longer than" : "does not divide", path, period, path);
}

void check_period(Section& s, const std::string& key, double period, double base,
                  const std::string& base_path) {
  if (is_multiple(period, base)) return;
  const std::string of = base_path == "sim.dt" ? "the physics step sim.dt" : base_path;
  s.fail_either(key,
                fmt::format("must be a whole multiple of {} = {} s (got {})", of, base, period),
                base_path, default_period_conflict(s.key_path(key), period, base));
}

void check_lift(const Section& s, const std::string& thrust_path, double thrust_max, double g,
                const std::vector<LiftMass>& masses) {
  double kg = 0;
  std::string terms;
  for (const LiftMass& m : masses) {
    kg += m.shared_by > 0 ? m.kg / m.shared_by : m.kg;
    terms += fmt::format("{}{} {} kg{}", terms.empty() ? "" : " + ", m.what, m.kg,
                         m.shared_by > 0 ? fmt::format(" / {}", m.shared_by) : "");
  }
  const double need = kLiftMargin * kg * g;
  if (thrust_max >= need) return;
  const std::string detail = fmt::format("{}, g = {}", terms, g);
  const double pct = std::round((kLiftMargin - 1) * 100);
  if (s.written(thrust_path))
    s.fail_path(thrust_path, fmt::format("{} N cannot lift the vehicle and its share of the load "
                                         "with a {} % margin: needs >= {:.4g} N ({})",
                                         thrust_max, pct, need, detail));
  // The default thrust_max: blame a mass given with --set, else the heaviest share written.
  const auto share = [](const LiftMass& m) { return m.shared_by > 0 ? m.kg / m.shared_by : m.kg; };
  const LiftMass* blame = nullptr;
  for (const LiftMass& m : masses)
    if (!blame && s.overridden(m.path)) blame = &m;
  for (const LiftMass& m : masses)
    if (!blame || (!s.overridden(blame->path) && s.written(m.path) && share(m) > share(*blame)))
      blame = &m;
  s.fail_path(blame->path,
              fmt::format("{} kg is too heavy for the default {} = {} N: the vehicle and its "
                          "share of the load need >= {:.4g} N with a {} % margin ({}); set {} too",
                          blame->kg, thrust_path, thrust_max, need, pct, detail, thrust_path));
}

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
    log.fail_either("rate_hz",
                    fmt::format("its period 1/rate_hz must be a whole multiple of sim.dt = {} s "
                                "(got {} Hz)",
                                r.dt, rate),
                    "sim.dt",
                    default_period_conflict("log period 1/log.rate_hz", r.log_period, r.dt));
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
  check_lift(root, "uav.thrust_max", m.uav.thrust_max, m.plant.g,
             {{"uav.mass", "uav", m.uav.mass, 0}, {"load.mass", "load", m.plant.m_L, 1}});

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
        c.fail(key,
               fmt::format("unknown body {} (bodies: uav1..uav{}, load)", echo(n), uavs.size()));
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
  // Lift: each vehicle with its share of the load (shared by the vehicles on cables to it).
  std::vector<bool> carries(uavs.size(), false);
  for (const CableSpec& cs : w.mb.cables)
    for (const auto& [a, b] : {std::pair{cs.body_a, cs.body_b}, std::pair{cs.body_b, cs.body_a}})
      if (b == w.load && a < static_cast<int>(uavs.size()))
        carries[static_cast<std::size_t>(a)] = true;
  const int carriers = static_cast<int>(std::count(carries.begin(), carries.end(), true));
  for (std::size_t k = 0; k < uavs.size(); ++k) {
    const std::string u = fmt::format("uavs[{}]", k);
    std::vector<LiftMass> masses{{u + ".mass", "uav", w.uavs[k].params.mass, 0}};
    if (carries[k]) masses.push_back({"load.mass", "load", lb.mass, carriers});
    check_lift(root, u + ".thrust_max", w.uavs[k].params.thrust_max, w.mb.g, masses);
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
  const std::string f = printable(file, 4096);
  // The document must be a mapping, before any --set walks into it.
  if (!doc.IsDefined() || doc.IsNull())
    throw ScenarioError(fmt::format(
        "{}:1: the scenario file is empty (it must be a mapping of keys to values)", f));
  if (!doc.IsMap())
    throw ScenarioError(fmt::format("{}:{}: the scenario must be a mapping of keys to values", f,
                                    std::max(doc.Mark().line + 1, 1)));
  auto src = std::make_shared<Source>();
  src->file = file;
  for (const std::string& o : overrides) apply_override(doc, o, *src);
  src->root = doc;
  Scenario sc;
  sc.file = file;
  sc.resolved = YAML::Node(YAML::NodeType::Map);
  Section root(doc, "", src, sc.resolved);
  // The name chooses the run folder (runs/NAME): a plain file name, also when it is the default,
  // the file's stem.
  const std::string stem = std::filesystem::path(file).stem().string();
  sc.name = root.text("name", stem);
  if (const std::string e = bad_name(sc.name); !e.empty()) {
    const bool long_name = sc.name.size() > kMaxName;  // its length said, not echoed
    if (root.has("name"))
      root.fail("name", long_name ? e : fmt::format("{} (got {})", e, echo(sc.name)));
    root.fail("name", fmt::format("the default name, the file name's stem {}, {}; set name",
                                  echo(sc.name), e));
  }
  sc.description = root.text("description", "");
  sc.family = root.choice("model", "single_lift", {"single_lift", "multibody", "recovery"});
  if (sc.family == "recovery")
    read_recovery(root, sc, seed_override);
  else if (sc.family == "multibody")
    read_multibody(root, sc, seed_override);
  else
    read_single_lift(root, sc, seed_override);
  if (seed_override >= 0) sc.resolved["sim"]["seed"] = seed_override;
  // Run-time sanity bounds, every family (io/sanity.hpp).
  read_sanity(root.child("sanity"), sc.sanity);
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

std::vector<double> thrust_max(const Scenario& s) {
  std::vector<double> t;
  if (s.family == "recovery")
    for (const auto& u : s.recovery.uavs) t.push_back(u.params.thrust_max);
  else if (s.family == "multibody")
    for (const auto& u : s.multibody.uavs) t.push_back(u.params.thrust_max);
  else
    t.push_back(s.single_lift.uav.thrust_max);
  return t;
}

}  // namespace slung::scenario
