#include "slung/world/multibody_sim.hpp"

#include <cmath>

#include "slung/sim/row_writer.hpp"
#include "slung/world/autopilot_input.hpp"

namespace slung {

void add_multirotor_loads(const MultibodyModel& m, const MbVector& x, const MbUav& u,
                          const Vec3& F_cmd, const AutopilotSetpoint& sp, const Vec3& W,
                          MbLoads& out) {
  const Quat q = mb_attitude(m, x, u.body);
  const Vec3 w = mb_body_rate(m, x, u.body);
  Vec3 thrust;
  if (u.autopilot.mode == AutopilotMode::kIdealForce) {
    // (3.23): the force is applied exactly; the attitude is free (cable torques, damping).
    thrust = F_cmd;
  } else {
    thrust = rotor_force(q, autopilot_thrust(u.params, sp, q));
    out.torque[u.body] += autopilot_torque(u.autopilot, u.params, q, w, sp.q_d);
  }
  out.force[u.body] += thrust + drag_force(u.params.drag, W - mb_velocity(m, x, u.body));
  out.torque[u.body] -= u.angular_damping * w;
}

Vec3 cable_force_on(const MultibodyModel& m, const MbWorkspace& ws, int body, double scale_tension,
                    double scale_impulse) {
  Vec3 f = Vec3::Zero();
  for (std::size_t i = 0; i < m.cables.size(); ++i) {
    const CableSpec& c = m.cables[i];
    const CableInfo& ci = ws.cable[i];
    if (ci.length <= 0) continue;
    const Vec3 dir = (ci.end_b - ci.end_a) / ci.length;  // from end a toward end b
    const double amount = scale_tension * ci.tension + scale_impulse * ci.impulse;
    if (c.body_a == body) f += amount * dir;
    if (c.body_b == body) f -= amount * dir;
  }
  return f;
}

MultibodyPlant::MultibodyPlant(const MultibodySimModel& model, std::uint64_t seed)
    : model_(model), seed_(seed), div_(make_dividers(model.rates)) {
  model_.mb.finalize();
  const MultibodyModel& m = model_.mb;
  ws_.init(m);
  state_.x.setZero(m.nx);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const MbInitialBody& in = b < model_.initial.size() ? model_.initial[b] : MbInitialBody{};
    mb_set_body(m, state_.x, static_cast<int>(b), in.p, in.v, in.q, in.omega);
  }
  state_.active = mb_initial_active(m, model_.initially_slack);
  // Initial velocities are made consistent with the taut cables.
  mb_project_velocities(m, ws_, state_.x, state_.active);
  wind_init(model_.wind, state_.wind, seed);
  const std::size_t nu = model_.uavs.size();
  state_.setpoint.assign(nu, AutopilotSetpoint{});
  state_.F_cmd.assign(nu, Vec3::Zero());
  std::vector<int> bodies;
  for (const MbUav& u : model_.uavs) bodies.push_back(u.body);
  state_.cells.init(bodies);
  state_.acc_meas.assign(nu, Vec3::Zero());
  state_.battery.assign(nu, BatteryState{});
  for (std::size_t k = 0; k < nu; ++k) {
    const VehicleSensorParams sp =
        k < model_.sensors.size() ? model_.sensors[k] : VehicleSensorParams{};
    battery_init(sp.battery, state_.battery[k], sp.battery_soc0);
  }
  const int n_nodes = static_cast<int>(nu);
  state_.net.init(model_.links.nodes == n_nodes ? model_.links : NetworkParams::instant(n_nodes),
                  seed * 2654435761ULL + 12345ULL);
  loads_.force.assign(m.bodies.size(), Vec3::Zero());
  loads_.torque.assign(m.bodies.size(), Vec3::Zero());
  dx_.setZero(m.nx);
  buf_.resize(m.nx);
  state_.rk45_h = model_.rates.dt;
  truth_p_.assign(nu, Vec3::Zero());
}

AgentSetup MultibodyPlant::agent_setup(int k) const {
  const auto ku = static_cast<std::size_t>(k);
  const MultibodyModel& m = model_.mb;
  AgentSetup a;
  a.sensors = ku < model_.sensors.size() ? model_.sensors[ku] : VehicleSensorParams{};
  a.seed = seed_ * 1000003ULL + 7919ULL * (ku + 1);
  a.ctx.index = k;
  a.ctx.node = k;
  a.ctx.vehicles = vehicles();
  a.ctx.mass = model_.uavs[ku].params.mass;
  a.ctx.g = m.g;
  a.ctx.period = static_cast<double>(div_.control_every) * model_.rates.dt;
  for (const MbUav& u : model_.uavs) {
    a.ctx.team_p0.push_back(mb_position(m, state_.x, u.body));
    a.ctx.team_v0.push_back(mb_velocity(m, state_.x, u.body));
  }
  return a;
}

void MultibodyPlant::apply_initial(int k, const Setpoint& sp) {
  // Until the first control update each autopilot holds the controller's initial setpoint, at
  // the initial attitude.
  const auto ku = static_cast<std::size_t>(k);
  const MbUav& u = model_.uavs[ku];
  const Quat& q0 = model_.initial[static_cast<std::size_t>(u.body)].q;
  AutopilotSetpoint a;
  autopilot_input(u.autopilot, u.params, sp, q0, state_.F_cmd[ku], a);
  if (u.autopilot.mode == AutopilotMode::kAttitude) state_.setpoint[ku] = a;
  state_.setpoint[ku].q_d = q0;
}

void MultibodyPlant::start() {
  // Evaluate once so that cable tensions are known for the first sensor sample.
  loads(0.0, state_.x, loads_);
  mb_derivative(model_.mb, ws_, state_.x, loads_, dx_, state_.active, true);
}

void MultibodyPlant::loads(double t, const MbVector& x, MbLoads& out) const {
  const MultibodyModel& m = model_.mb;
  const Vec3 W = wind_velocity(model_.wind, state_.wind, t);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    out.force[b].setZero();
    out.torque[b].setZero();
  }
  for (std::size_t k = 0; k < model_.uavs.size(); ++k)
    add_multirotor_loads(m, x, model_.uavs[k], state_.F_cmd[k], state_.setpoint[k], W, out);
  if (model_.load >= 0)
    out.force[model_.load] += drag_force(model_.load_drag, W - mb_velocity(m, x, model_.load));
}

void MultibodyPlant::derivative(double t, const MbVector& x, MbVector& dx) {
  loads(t, x, loads_);
  mb_derivative(model_.mb, ws_, x, loads_, dx, state_.active, false);
}

void MultibodyPlant::begin_tick() {
  if (state_.tick % div_.sensor_every != 0) return;
  // Load cells, and the IMU's acceleration of the last dynamics evaluation.
  const MultibodyModel& m = model_.mb;
  state_.cells.sample(m, ws_);
  for (std::size_t u = 0; u < model_.uavs.size(); ++u)
    state_.acc_meas[u] = ws_.acc.segment<3>(m.v_off[model_.uavs[u].body]);
}

void MultibodyPlant::truth(int k, PlatformTruth& x) const {
  const MultibodyModel& m = model_.mb;
  const auto u = static_cast<std::size_t>(k);
  const int b = model_.uavs[u].body;
  x.p = mb_position(m, state_.x, b);
  x.v = mb_velocity(m, state_.x, b);
  x.a = state_.acc_meas[u];
  x.R = mb_attitude(m, state_.x, b).toRotationMatrix();
  x.omega_b = mb_body_rate(m, state_.x, b);
  const Vec3& f = state_.cells.meas[u];
  const double T = f.norm();
  x.tension = T;
  x.wire_n = T > 1e-12 ? Vec3(f / T) : Vec3::UnitZ();
  x.cable_force = f;
  if (model_.load >= 0) x.load_offset = x.p - mb_position(m, state_.x, model_.load);
  x.battery_soc = state_.battery[u].soc;
  x.battery_v = state_.battery[u].voltage;
}

void MultibodyPlant::deliver(int k, Inbox& ib) {
  if (model_.uavs.size() > 1) state_.net.deliver(state_.t, k, ib);
}

void MultibodyPlant::send(int, const Message& msg) {
  if (model_.uavs.size() > 1) state_.net.send(msg, state_.t);
}

void MultibodyPlant::apply(int k, const Setpoint& sp, double dt_control) {
  const auto ku = static_cast<std::size_t>(k);
  const MbUav& u = model_.uavs[ku];
  AutopilotSetpoint a;
  autopilot_input(u.autopilot, u.params, sp, mb_attitude(model_.mb, state_.x, u.body),
                  state_.F_cmd[ku], a);
  const VehicleSensorParams& vs =
      ku < model_.sensors.size() ? model_.sensors[ku] : VehicleSensorParams{};
  battery_step(vs.battery, state_.battery[ku], state_.F_cmd[ku].norm(), dt_control);
  if (u.autopilot.mode == AutopilotMode::kAttitude) state_.setpoint[ku] = a;
}

std::optional<std::string> MultibodyPlant::advance() {
  const MultibodyModel& m = model_.mb;
  const double dt = model_.rates.dt;
  // The active set (which rigid cables pull) is chosen at the start of the step and held.
  state_.snaps +=
      mb_advance(m, ws_, loads_, dx_, buf_, state_.x, state_.active, state_.cells, state_.t, dt,
                 model_.integrator, model_.rk45, state_.rk45_h, state_.rk45_stats,
                 [this](double t, const MbVector& x, MbLoads& out) { loads(t, x, out); });
  wind_advance(model_.wind, state_.wind, dt);
  ++state_.tick;
  state_.t = static_cast<double>(state_.tick) * dt;
  if (!state_.x.allFinite())
    return "state became non-finite at t = " + std::to_string(state_.t) + " s";
  return std::nullopt;
}

void MultibodyPlant::columns(std::vector<std::string>& c) const {
  c.push_back("t");
  const auto vec = [&c](const std::string& n) {
    for (const char* k : {"x", "y", "z"}) c.push_back(n + "." + k);
  };
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
    const std::string u = "uav" + std::to_string(k + 1);
    for (const char* s : {".p", ".v", ".a"}) vec(u + s);
    for (const char* s : {".att.roll", ".att.pitch", ".att.yaw"}) c.push_back(u + s);
    for (const char* s : {".omega", ".thrust", ".cmd.F", ".f_ext", ".ctrl.cable_force"}) vec(u + s);
  }
  if (model_.load >= 0) {
    for (const char* s : {"load.p", "load.v", "load.a", "load.f_ext"}) vec(s);
    if (model_.mb.bodies[model_.load].kind == BodyKind::kRigid)
      for (const char* s : {"load.att.roll", "load.att.pitch", "load.att.yaw"}) c.push_back(s);
  }
  for (std::size_t i = 0; i < model_.mb.cables.size(); ++i) {
    const std::string n = "cable" + std::to_string(i + 1);
    c.push_back(n + ".tension");
    c.push_back(n + ".length");
    c.push_back(n + ".taut");
    vec(n + ".a");
    vec(n + ".b");
  }
  vec("wind.v");
  c.push_back("energy");
  for (std::size_t k = 0; k < model_.uavs.size(); ++k)
    c.push_back("uav" + std::to_string(k + 1) + ".battery.soc");
}

int MultibodyPlant::log_row(double* row) {
  const MultibodyModel& m = model_.mb;
  // One evaluation at the current state gives accelerations and tensions.
  loads(state_.t, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, false);
  const Vec3 W = wind_velocity(model_.wind, state_.wind, state_.t);
  RowWriter w(row);
  w.put(state_.t);
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
    const MbUav& u = model_.uavs[k];
    const Vec3 v = mb_velocity(m, state_.x, u.body);
    w.put(mb_position(m, state_.x, u.body));
    w.put(v);
    w.put(ws_.acc.segment<3>(m.v_off[u.body]));
    w.put(euler_zyx(mb_attitude(m, state_.x, u.body).toRotationMatrix()));
    w.put(mb_body_rate(m, state_.x, u.body));
    const Quat q = mb_attitude(m, state_.x, u.body);
    w.put(u.autopilot.mode == AutopilotMode::kIdealForce
              ? state_.F_cmd[k]
              : rotor_force(q, autopilot_thrust(u.params, state_.setpoint[k], q)));
    w.put(state_.F_cmd[k]);
    w.put(drag_force(u.params.drag, W - v));
    w.put(state_.cells.meas[k]);
  }
  if (model_.load >= 0) {
    const Vec3 v = mb_velocity(m, state_.x, model_.load);
    w.put(mb_position(m, state_.x, model_.load));
    w.put(v);
    w.put(ws_.acc.segment<3>(m.v_off[model_.load]));
    w.put(drag_force(model_.load_drag, W - v));
    if (m.bodies[model_.load].kind == BodyKind::kRigid)
      w.put(euler_zyx(mb_attitude(m, state_.x, model_.load).toRotationMatrix()));
  }
  for (std::size_t c = 0; c < m.cables.size(); ++c) {
    const CableInfo& ci = ws_.cable[c];
    w.put(ci.tension);
    w.put(ci.length);
    w.put(ci.active ? 1.0 : 0.0);
    w.put(ci.end_a);
    w.put(ci.end_b);
  }
  w.put(W);
  w.put(mb_energy(m, state_.x));
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) w.put(state_.battery[k].soc);
  return w.count();
}

void MultibodyPlant::team_truth(TeamTruth& tt) {
  const MultibodyModel& m = model_.mb;
  for (std::size_t k = 0; k < model_.uavs.size(); ++k)
    truth_p_[k] = mb_position(m, state_.x, model_.uavs[k].body);
  tt.p = truth_p_.data();
  tt.vehicles = vehicles();
  tt.has_load = model_.load >= 0;
  if (tt.has_load) tt.load_p = mb_position(m, state_.x, model_.load);
}

}  // namespace slung
