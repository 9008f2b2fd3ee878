#include "slung/world/multibody_sim.hpp"

#include <cmath>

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

MultibodySim::MultibodySim(const MultibodySimModel& model, std::uint64_t seed)
    : model_(model), div_(make_dividers(model.rates)) {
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
  state_.cable_force_meas.assign(nu, Vec3::Zero());
  state_.cable_force_int.assign(nu, Vec3::Zero());
  // Until the first control update each multirotor holds its weight (or its set force).
  for (std::size_t k = 0; k < nu; ++k) {
    const MbUav& u = model_.uavs[k];
    state_.F_cmd[k] =
        model_.controller == MbControllerKind::kNone ? u.force : Vec3(0, 0, -u.params.mass * m.g);
    if (u.autopilot.mode == AutopilotMode::kAttitude) {
      const Vec3 e = euler_zyx(model_.initial[u.body].q.toRotationMatrix());
      state_.setpoint[k] = autopilot_setpoint(u.autopilot, u.params, state_.F_cmd[k], e.z());
    }
  }
  for (std::size_t k = 0; k < nu; ++k)
    state_.setpoint[k].q_d = model_.initial[model_.uavs[k].body].q;
  if (model_.controller == MbControllerKind::kPassivity) {
    state_.pv.assign(nu, PassivityVehicleState{});
    state_.z_d = desired_links(model_.passivity);
  }
  if (model_.controller == MbControllerKind::kKinematic)
    state_.kv.assign(nu, KinematicVehicleState{});
  if (model_.controller == MbControllerKind::kPathFollowing) {
    neighbours_ = neighbours(model_.path_following.graph);
    neighbours_.resize(nu);
    state_.pf.assign(nu, PathFollowingState{});
    state_.pf_gamma.assign(nu, 0.0);
    state_.pf_gamma_dot.assign(nu, 0.0);
    for (std::size_t k = 0; k < nu; ++k) {
      const std::vector<double>& g0 = model_.path_following.gamma0;
      state_.pf_gamma[k] = k < g0.size() ? g0[k] : 0.0;
      state_.pf[k].gamma = state_.pf_gamma[k];
      state_.pf_nb_gamma.emplace_back(neighbours_[k].size(), 0.0);
      state_.pf_nb_gamma_dot.emplace_back(neighbours_[k].size(), 0.0);
    }
  }
  state_.acc_meas.assign(nu, Vec3::Zero());
  // The on-board side: one agent per vehicle, the radio between them.
  state_.agents.resize(nu);
  for (std::size_t k = 0; k < nu; ++k) {
    const VehicleSensorParams sp =
        k < model_.sensors.size() ? model_.sensors[k] : VehicleSensorParams{};
    const int b = model_.uavs[k].body;
    state_.agents[k].init(sp, model_.rates.dt, seed * 1000003ULL + 7919ULL * (k + 1),
                          mb_position(m, state_.x, b), mb_velocity(m, state_.x, b));
  }
  const int n_nodes = static_cast<int>(nu);
  state_.net.init(model_.links.nodes == n_nodes ? model_.links : NetworkParams::instant(n_nodes),
                  seed * 2654435761ULL + 12345ULL);
  state_.inbox.resize(nu);
  for (Inbox& ib : state_.inbox) ib.init(8 * nu + 8);
  state_.heard_p.assign(nu * nu, Vec3::Zero());
  state_.heard_v.assign(nu * nu, Vec3::Zero());
  state_.heard_gamma.assign(nu * nu, 0.0);
  state_.heard_gamma_dot.assign(nu * nu, 0.0);
  state_.heard_t.assign(nu * nu, 0.0);
  for (std::size_t u = 0; u < nu; ++u)
    for (std::size_t j = 0; j < nu; ++j) {
      state_.heard_p[u * nu + j] = mb_position(m, state_.x, model_.uavs[j].body);
      state_.heard_v[u * nu + j] = mb_velocity(m, state_.x, model_.uavs[j].body);
    }
  const std::size_t n_edges =
      model_.controller == MbControllerKind::kPassivity ? model_.passivity.graph.edges.size() : 0;
  state_.z_view.assign(nu, std::vector<Vec3>(n_edges, Vec3::Zero()));
  state_.z_dot_view.assign(nu, std::vector<Vec3>(n_edges, Vec3::Zero()));
  loads_.force.assign(m.bodies.size(), Vec3::Zero());
  loads_.torque.assign(m.bodies.size(), Vec3::Zero());
  dx_.setZero(m.nx);
  buf_.resize(m.nx);
  state_.rk45_h = model_.rates.dt;
  // Evaluate once so that cable tensions are known for the first sensor sample.
  loads(0.0, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, true);
}

void MultibodySim::loads(double t, const MbVector& x, MbLoads& out) const {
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

void MultibodySim::derivative(double t, const MbVector& x, MbVector& dx) {
  loads(t, x, loads_);
  mb_derivative(model_.mb, ws_, x, loads_, dx, state_.active, false);
}

void MultibodySim::receive() {
  const std::size_t nu = model_.uavs.size();
  for (std::size_t u = 0; u < nu; ++u) {
    Inbox& ib = state_.inbox[u];
    ib.clear();
    state_.net.deliver(state_.t, static_cast<int>(u), ib);
    for (std::size_t i = 0; i < ib.size(); ++i) {
      const Message& msg = ib[i];
      const std::size_t idx = u * nu + static_cast<std::size_t>(msg.from);
      state_.heard_p[idx] = Vec3(msg.data[0], msg.data[1], msg.data[2]);
      state_.heard_v[idx] = Vec3(msg.data[3], msg.data[4], msg.data[5]);
      state_.heard_gamma[idx] = msg.data[6];
      state_.heard_gamma_dot[idx] = msg.data[7];
      state_.heard_t[idx] = msg.t_sent;
    }
  }
}

void MultibodySim::sense_and_control() {
  const long k = state_.tick;
  const MultibodyModel& m = model_.mb;
  if (k % div_.sensor_every == 0) {
    // Load cells: the mean cable force on each multirotor since the last sample, impulses of
    // cables snapping taut included (a load cell integrates them); the first sample is the
    // instantaneous force.
    for (std::size_t u = 0; u < model_.uavs.size(); ++u) {
      Vec3 f = state_.cable_force_int[u] / std::max(state_.cable_int_time, 1e-12);
      if (state_.cable_int_time == 0.0) f = cable_force_on(m, ws_, model_.uavs[u].body, 1.0, 0.0);
      state_.cable_force_meas[u] = f;
      state_.cable_force_int[u].setZero();
      // IMU: the acceleration of the last dynamics evaluation.
      state_.acc_meas[u] = ws_.acc.segment<3>(m.v_off[model_.uavs[u].body]);
    }
    state_.cable_int_time = 0.0;
  }
  // Each vehicle's sensors look at its truth: perfect ones on the sensor grid, modelled ones
  // every tick (they keep their own rates and delays).
  const std::size_t nu = model_.uavs.size();
  const bool sensor_tick = k % div_.sensor_every == 0;
  for (std::size_t u = 0; u < nu; ++u) {
    VehicleAgent& ag = state_.agents[u];
    if (ag.params().perfect && !sensor_tick) continue;
    const int b = model_.uavs[u].body;
    PlatformTruth x;
    x.p = mb_position(m, state_.x, b);
    x.v = mb_velocity(m, state_.x, b);
    x.a = state_.acc_meas[u];
    x.R = mb_attitude(m, state_.x, b).toRotationMatrix();
    x.omega_b = mb_body_rate(m, state_.x, b);
    const double T = state_.cable_force_meas[u].norm();
    x.tension = T;
    x.wire_n = T > 1e-12 ? Vec3(state_.cable_force_meas[u] / T) : Vec3::UnitZ();
    ag.sense(state_.t, x);
  }
  // The radio: deliveries due now, into what each vehicle has heard.
  if (nu > 1) receive();
  if (k % div_.control_every == 0) {
    const double dtc = static_cast<double>(div_.control_every) * model_.rates.dt;
    // Every vehicle broadcasts its navigation state (and path parameter) at the start of the
    // control period; with instant links the others hear it in this tick.
    for (std::size_t u = 0; u < nu; ++u) {
      const VehicleMeasurement& me = state_.agents[u].measurement();
      Message msg;
      msg.type = MessageType::kState;
      msg.from = static_cast<int>(u);
      msg.to = kBroadcast;
      msg.count = 8;
      for (int i = 0; i < 3; ++i) {
        msg.data[static_cast<std::size_t>(i)] = me.p(i);
        msg.data[static_cast<std::size_t>(3 + i)] = me.v(i);
      }
      if (model_.controller == MbControllerKind::kPathFollowing) {
        msg.data[6] = state_.pf_gamma[u];
        msg.data[7] = state_.pf_gamma_dot[u];
      }
      if (nu > 1) state_.net.send(msg, state_.t);
    }
    if (nu > 1) receive();
    if (model_.controller == MbControllerKind::kPassivity) {
      // Each vehicle's view of its edges: its own estimate against what the neighbour sent.
      const FormationGraph& g = model_.passivity.graph;
      for (std::size_t u = 0; u < nu; ++u) {
        const VehicleMeasurement& me = state_.agents[u].measurement();
        for (std::size_t e = 0; e < g.edges.size(); ++e) {
          const auto h = static_cast<std::size_t>(g.edges[e].first);
          const auto t = static_cast<std::size_t>(g.edges[e].second);
          if (u == h) {
            state_.z_view[u][e] = me.p - state_.heard_p[u * nu + t];
            state_.z_dot_view[u][e] = me.v - state_.heard_v[u * nu + t];
          } else if (u == t) {
            state_.z_view[u][e] = state_.heard_p[u * nu + h] - me.p;
            state_.z_dot_view[u][e] = state_.heard_v[u * nu + h] - me.v;
          }
        }
      }
    }
    if (model_.controller == MbControllerKind::kPathFollowing) {
      for (std::size_t u = 0; u < nu; ++u)
        for (std::size_t j = 0; j < neighbours_[u].size(); ++j) {
          const auto n = u * nu + static_cast<std::size_t>(neighbours_[u][j]);
          state_.pf_nb_gamma[u][j] = state_.heard_gamma[n];
          state_.pf_nb_gamma_dot[u][j] = state_.heard_gamma_dot[n];
        }
    }
    for (std::size_t u = 0; u < model_.uavs.size(); ++u) {
      const MbUav& uav = model_.uavs[u];
      double yaw_cmd = euler_zyx(mb_attitude(m, state_.x, uav.body).toRotationMatrix()).z();
      Vec3 F = uav.force + uav.force_amplitude *
                               std::sin(2.0 * 3.141592653589793 * uav.force_frequency * state_.t);
      const VehicleMeasurement& me = state_.agents[u].measurement();
      if (model_.controller == MbControllerKind::kCancelConstraint)
        F = -state_.cable_force_meas[u] * me.tension_scale - uav.params.mass * Vec3(0, 0, m.g);
      if (model_.controller == MbControllerKind::kKinematic) {
        KinematicInput in;
        in.mass = uav.params.mass;
        in.p = me.p;
        in.v = me.v;
        in.a = me.acc;
        in.tension = me.tension;
        // (5.16)-(5.17): wire angles from the direction the gimbal encoders measure (the
        // vehicle sits a wire length against it); perfect: the true relative position.
        in.wire = wire_angles(
            state_.agents[u].params().perfect
                ? Vec3(mb_position(m, state_.x, uav.body) - mb_position(m, state_.x, model_.load))
                : Vec3(-me.wire_n * model_.mb.cables[u].length));
        F = kinematic_update(model_.kinematic, static_cast<int>(u), state_.kv[u], in, state_.t,
                             dtc);
      }
      if (model_.controller == MbControllerKind::kPassivity) {
        PassivityInput in;
        in.v = me.v;
        in.mass = uav.params.mass;
        in.z = &state_.z_view[u];
        in.z_dot = &state_.z_dot_view[u];
        F = passivity_update(model_.passivity, static_cast<int>(u), state_.pv[u], in, state_.z_d,
                             state_.mission, dtc);
      }
      if (model_.controller == MbControllerKind::kPathFollowing) {
        PathFollowingInput in;
        in.mass = uav.params.mass;
        in.p = me.p;
        in.v = me.v;
        in.psi = yaw_cmd;
        in.f_load = state_.cable_force_meas[u] * me.tension_scale;
        in.nb_gamma = state_.pf_nb_gamma[u].data();
        in.nb_gamma_dot = state_.pf_nb_gamma_dot[u].data();
        in.n_nb = static_cast<int>(neighbours_[u].size());
        F = path_following_update(model_.path_following, static_cast<int>(u), state_.pf[u], in,
                                  dtc);
        yaw_cmd = state_.pf[u].psi_cmd;
      }
      state_.F_cmd[u] = F;
      state_.agents[u].draw(F.norm(), dtc);
      if (uav.autopilot.mode == AutopilotMode::kAttitude)
        state_.setpoint[u] = autopilot_setpoint(uav.autopilot, uav.params, F, yaw_cmd);
    }
    if (model_.controller == MbControllerKind::kPathFollowing)
      for (std::size_t u = 0; u < model_.uavs.size(); ++u) {
        state_.pf_gamma[u] = state_.pf[u].gamma;
        state_.pf_gamma_dot[u] = state_.pf[u].gamma_dot;
      }
    if (model_.controller == MbControllerKind::kPassivity)
      mission_advance(model_.passivity.mission, state_.mission, state_.t, dtc);
  }
}

std::optional<std::string> MultibodySim::step() {
  sense_and_control();
  const MultibodyModel& m = model_.mb;
  const double dt = model_.rates.dt;
  // The active set (which rigid cables pull) is chosen at the start of the step and held.
  loads(state_.t, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, true);
  // Load-cell integrals: tension over the step (rectangle rule at the step start).
  for (std::size_t u = 0; u < model_.uavs.size(); ++u) {
    state_.cable_force_int[u] += cable_force_on(m, ws_, model_.uavs[u].body, dt, 0.0);
  }
  state_.cable_int_time += dt;
  const auto f = [this](double t, const MbVector& x, MbVector& dx) { derivative(t, x, dx); };
  if (model_.integrator == IntegratorKind::kRk4)
    rk4_step(f, state_.t, state_.x, dt, buf_);
  else
    rk45_advance(f, state_.t, state_.x, dt, state_.rk45_h, model_.rk45, state_.rk45_stats, buf_);
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies[b].kind == BodyKind::kRigid) state_.x.segment<4>(m.x_off[b] + 6).normalize();
  // Slack cables that reached their length snap taut (impulse + projection).
  const int snapped = mb_resolve_taut(m, ws_, state_.x, state_.active);
  if (snapped > 0) {
    state_.snaps += snapped;
    for (std::size_t u = 0; u < model_.uavs.size(); ++u) {
      state_.cable_force_int[u] += cable_force_on(m, ws_, model_.uavs[u].body, 0.0, 1.0);
    }
  }
  wind_advance(model_.wind, state_.wind, dt);
  ++state_.tick;
  state_.t = static_cast<double>(state_.tick) * dt;
  if (!state_.x.allFinite())
    return "state became non-finite at t = " + std::to_string(state_.t) + " s";
  return std::nullopt;
}

std::vector<std::string> MultibodySim::columns() const {
  std::vector<std::string> c{"t"};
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
  if (model_.controller == MbControllerKind::kPassivity) {
    const bool d1 = model_.passivity.design == 1;
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      const std::string u = "uav" + std::to_string(k + 1) + ".ctrl.";
      vec(u + (d1 ? "delta" : "theta_hat"));
      vec(u + "u");
      vec(u + "xi");
    }
    for (std::size_t e = 0; e < model_.passivity.graph.edges.size(); ++e) {
      const std::string l = "link" + std::to_string(e + 1);
      c.push_back(l + ".error");
      c.push_back(l + ".distance");
    }
    vec("ref.v");
    vec("ref.a");
  }
  if (model_.controller == MbControllerKind::kKinematic) {
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      const std::string u = "uav" + std::to_string(k + 1) + ".ctrl.";
      for (const char* n : {"mu", "l", "mu_err", "l_err", "transporting"}) c.push_back(u + n);
      vec(u + "v_d");
    }
  }
  if (model_.controller == MbControllerKind::kPathFollowing) {
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      const std::string u = "uav" + std::to_string(k + 1) + ".ctrl.";
      for (const char* n : {"gamma", "gamma_dot", "v_L", "eta", "v_tilde", "path_error", "z_psi"})
        c.push_back(u + n);
      vec(u + "p_d");
    }
    vec("ref.p");
    vec("ref.v");
    c.push_back("ref.gamma");
    c.push_back("ref.speed");
  }
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
    const std::string u = "uav" + std::to_string(k + 1) + ".nav.";
    vec(u + "p");
    vec(u + "v");
    c.push_back(u + "fix");
    c.push_back("uav" + std::to_string(k + 1) + ".battery.soc");
  }
  return c;
}

void MultibodySim::log_row(double* row) {
  const MultibodyModel& m = model_.mb;
  // One evaluation at the current state gives accelerations and tensions.
  loads(state_.t, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, false);
  const Vec3 W = wind_velocity(model_.wind, state_.wind, state_.t);
  int i = 0;
  const auto put = [&](const Vec3& v) {
    row[i++] = v.x();
    row[i++] = v.y();
    row[i++] = v.z();
  };
  row[i++] = state_.t;
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
    const MbUav& u = model_.uavs[k];
    const Vec3 v = mb_velocity(m, state_.x, u.body);
    put(mb_position(m, state_.x, u.body));
    put(v);
    put(ws_.acc.segment<3>(m.v_off[u.body]));
    put(euler_zyx(mb_attitude(m, state_.x, u.body).toRotationMatrix()));
    put(mb_body_rate(m, state_.x, u.body));
    const Quat q = mb_attitude(m, state_.x, u.body);
    put(u.autopilot.mode == AutopilotMode::kIdealForce
            ? state_.F_cmd[k]
            : rotor_force(q, autopilot_thrust(u.params, state_.setpoint[k], q)));
    put(state_.F_cmd[k]);
    put(drag_force(u.params.drag, W - v));
    put(state_.cable_force_meas[k]);
  }
  if (model_.load >= 0) {
    const Vec3 v = mb_velocity(m, state_.x, model_.load);
    put(mb_position(m, state_.x, model_.load));
    put(v);
    put(ws_.acc.segment<3>(m.v_off[model_.load]));
    put(drag_force(model_.load_drag, W - v));
    if (m.bodies[model_.load].kind == BodyKind::kRigid)
      put(euler_zyx(mb_attitude(m, state_.x, model_.load).toRotationMatrix()));
  }
  for (std::size_t c = 0; c < m.cables.size(); ++c) {
    const CableInfo& ci = ws_.cable[c];
    row[i++] = ci.tension;
    row[i++] = ci.length;
    row[i++] = ci.active ? 1.0 : 0.0;
    put(ci.end_a);
    put(ci.end_b);
  }
  put(W);
  row[i++] = mb_energy(m, state_.x);
  if (model_.controller == MbControllerKind::kPassivity) {
    const bool d1 = model_.passivity.design == 1;
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      put(d1 ? state_.pv[k].delta : state_.pv[k].theta_hat);
      put(state_.pv[k].u);
      put(state_.pv[k].xi);
    }
    const FormationGraph& g = model_.passivity.graph;
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      const Vec3 z = mb_position(m, state_.x, model_.uavs[g.edges[e].first].body) -
                     mb_position(m, state_.x, model_.uavs[g.edges[e].second].body);
      row[i++] = (z - state_.z_d[e]).norm();
      row[i++] = z.norm();
    }
    put(state_.mission.v);
    put(state_.mission.v_dot);
  }
  if (model_.controller == MbControllerKind::kKinematic) {
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      const WireAngles w = wire_angles(mb_position(m, state_.x, model_.uavs[k].body) -
                                       mb_position(m, state_.x, model_.load));
      const KinematicVehicleState& s = state_.kv[k];
      row[i++] = w.mu;
      row[i++] = w.l;
      row[i++] = s.mu_err;
      row[i++] = s.l_err;
      row[i++] = s.transporting ? 1.0 : 0.0;
      put(s.v_d);
    }
  }
  if (model_.controller == MbControllerKind::kPathFollowing) {
    double g_mean = 0.0;
    for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
      const PathFollowingState& s = state_.pf[k];
      row[i++] = s.gamma;
      row[i++] = s.gamma_dot;
      row[i++] = s.v_L;
      row[i++] = s.eta;
      row[i++] = s.v_tilde;
      row[i++] = s.z1.norm();
      row[i++] = s.z_psi;
      put(s.p_d);
      g_mean += s.gamma / static_cast<double>(model_.uavs.size());
    }
    // The load reference at the vehicles' mean path parameter.
    const FormationPathPoint ref = formation_path(model_.path_following.path, -1, g_mean);
    put(ref.p);
    put(Vec3(ref.p_g * ref.speed.v));
    row[i++] = g_mean;
    row[i++] = ref.speed.v;
  }
  for (std::size_t k = 0; k < model_.uavs.size(); ++k) {
    const VehicleMeasurement& me = state_.agents[k].measurement();
    put(me.p);
    put(me.v);
    row[i++] = static_cast<double>(me.fix);
    row[i++] = me.battery_soc;
  }
}

}  // namespace slung
