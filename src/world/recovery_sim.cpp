#include "slung/world/recovery_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slung {

namespace {

std::uint64_t mix(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t x =
      seed * 0x9E3779B97F4A7C15ULL + k * 0xD1B54A32D192ED03ULL + 0x632BE59BD9B4E019ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Ground contact at the CG: a one-sided spring-damper below ground_z and viscous friction.
Vec3 ground_force(const RecoverySimModel& m, const Vec3& p, const Vec3& v) {
  if (p.z() <= m.ground_z) return Vec3::Zero();
  const double fz =
      std::min(0.0, -m.ground_stiffness * (p.z() - m.ground_z) - m.ground_damping * v.z());
  return Vec3(-m.ground_friction * v.x(), -m.ground_friction * v.y(), fz);
}

constexpr double kReleasedLength = 1e9;  // a released cable can never become taut

}  // namespace

const char* recovery_fault_name(RecoveryFaultKind k) {
  switch (k) {
    case RecoveryFaultKind::kPilot:
      return "pilot";
    case RecoveryFaultKind::kBattery:
      return "battery";
    case RecoveryFaultKind::kOverweight:
      return "overweight";
    case RecoveryFaultKind::kLink:
      return "link";
    case RecoveryFaultKind::kRtk:
      return "rtk";
  }
  return "unknown";
}

RecoverySim::RecoverySim(const RecoverySimModel& model, std::uint64_t seed)
    : model_(model), div_(make_dividers(model.rates)) {
  coord_every_ = std::max(1L, steps_of(model_.coordinator_period, model_.rates.dt));
  model_.mb.finalize();
  const MultibodyModel& m = model_.mb;
  const double dt = model_.rates.dt;
  ws_.init(m);
  state_.x.setZero(m.nx);
  for (int b = 0; b < 3; ++b) {
    const MbInitialBody& in = model_.initial[static_cast<std::size_t>(b)];
    mb_set_body(m, state_.x, b, in.p, in.v, in.q, in.omega);
  }
  wind_init(model_.wind, state_.wind, mix(seed, 1));
  state_.fw = model_.fw_initial;
  state_.fw_ap.leg = model_.fw_initial_leg;
  const Vec3 w0 = wind_velocity(model_.wind, state_.wind, 0.0);
  mb_set_body(m, state_.x, model_.fw, state_.fw.p, fixed_wing_ground_velocity(state_.fw, w0));
  state_.active = mb_initial_active(m, {false, false});
  mb_project_velocities(m, ws_, state_.x, state_.active);

  for (std::size_t k = 0; k < 2; ++k) {  // std::array of Eigen vectors is not zeroed by {}
    state_.cable_force_meas[k].setZero();
    state_.cable_force_int[k].setZero();
    state_.F_cmd[k].setZero();
    state_.p_est[k].setZero();
    state_.v_est[k].setZero();
    state_.abort_cmd.target[k].setZero();
  }
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    VehicleSensorParams sp = model_.uav_sensors;
    sp.gnss = model_.uav_gnss[ku];
    if (sp.nav.history <= sp.gnss.latency + sp.gnss.period)
      sp.nav.history = sp.gnss.latency + 3.0 * sp.gnss.period;
    agents_[ku].init(sp, dt, mix(seed, 10 + ku), mb_position(model_.mb, state_.x, k),
                     mb_velocity(model_.mb, state_.x, k));
    inbox_[ku].init(128);
    battery_init(model_.battery, state_.battery[ku], model_.battery_soc0[ku]);
    const MbUav& u = model_.uavs[ku];
    const double net_share = 0.5 * m.bodies[static_cast<std::size_t>(model_.net)].mass;
    state_.F_cmd[ku] = Vec3(0, 0, -(u.params.mass + net_share) * m.g);
    state_.setpoint[ku] =
        autopilot_setpoint(u.autopilot, u.params, state_.F_cmd[ku], model_.runway.heading);
    state_.setpoint[ku].q_d = model_.initial[ku].q;
    state_.p_est[ku] = mb_position(m, state_.x, k);
    state_.v_est[ku] = mb_velocity(m, state_.x, k);
  }
  fw_nav_gnss_.init(model_.fw_nav_gnss, dt, mix(seed, 20));
  fw_rtk_gnss_.init(model_.fw_rtk_gnss, dt, mix(seed, 21));
  net_.init(model_.network, mix(seed, 30));

  state_.z_d = desired_links(model_.passivity);
  for (auto& z : state_.z) z.assign(state_.z_d.size(), Vec3::Zero());
  for (auto& z : state_.z_dot) z.assign(state_.z_d.size(), Vec3::Zero());
  // p_offset of Section 8.3.3: from the multirotors' centroid down to the net centre.
  const Vec3 c0 = 0.5 * (model_.initial[0].p + model_.initial[1].p);
  offset_ = model_.initial[2].p - c0;
  const Vec3 pbp = runway_from_ned(model_.runway, model_.initial[2].p);
  state_.gen.x = cross_track(pbp);
  state_.x_hold = pbp.x();
  state_.x_ref = pbp.x();
  state_.fault_fired.assign(model_.faults.size(), 0);
  state_.failsafe = FailsafeState{};

  loads_.force.assign(m.bodies.size(), Vec3::Zero());
  loads_.torque.assign(m.bodies.size(), Vec3::Zero());
  dx_.setZero(m.nx);
  buf_.resize(m.nx);
  state_.rk45_h = dt;
  loads(0.0, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, true);
  state_.net_prev = net_rectangle(state_.x);
  state_.fw_prev = state_.fw.p;
}

NetRectangle RecoverySim::net_rectangle(const MbVector& x) const {
  const MultibodyModel& m = model_.mb;
  return net_from_pose(mb_position(m, x, model_.net),
                       mb_attitude(m, x, model_.net).toRotationMatrix(), model_.net_width,
                       model_.net_height);
}

Vec3 RecoverySim::fw_position() const {
  return state_.caught ? mb_position(model_.mb, state_.x, model_.fw) : state_.fw.p;
}

Vec3 RecoverySim::fw_velocity() const {
  if (state_.caught) return mb_velocity(model_.mb, state_.x, model_.fw);
  return fixed_wing_ground_velocity(state_.fw, wind_velocity(model_.wind, state_.wind, state_.t));
}

Vec3 RecoverySim::catch_force(const MbVector& x) const {
  if (!state_.caught) return Vec3::Zero();
  const MultibodyModel& m = model_.mb;
  const Mat3 R = mb_attitude(m, x, model_.net).toRotationMatrix();
  const Vec3& r = state_.catch_point_net;
  const Vec3 p_att = mb_position(m, x, model_.net) + R * r;
  const Vec3 v_att = mb_velocity(m, x, model_.net) + R * mb_body_rate(m, x, model_.net).cross(r);
  return -model_.catch_stiffness * (mb_position(m, x, model_.fw) - p_att) -
         model_.catch_damping * (mb_velocity(m, x, model_.fw) - v_att);
}

void RecoverySim::loads(double t, const MbVector& x, MbLoads& out) const {
  const MultibodyModel& m = model_.mb;
  const Vec3 W = wind_velocity(model_.wind, state_.wind, t);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    out.force[b].setZero();
    out.torque[b].setZero();
  }
  for (std::size_t k = 0; k < 2; ++k)
    add_multirotor_loads(m, x, model_.uavs[k], state_.F_cmd[k], state_.setpoint[k], W, out);
  const int n = model_.net;
  const Vec3 pn = mb_position(m, x, n), vn = mb_velocity(m, x, n);
  out.force[n] += drag_force(model_.net_drag, W - vn) + ground_force(model_, pn, vn);
  for (const RecoveryFault& f : model_.faults)
    if (f.kind == RecoveryFaultKind::kOverweight && t >= f.t && t < f.t + f.duration)
      out.force[n] += f.force;
  const int fw = model_.fw;
  if (state_.caught) {
    const Vec3 pf = mb_position(m, x, fw), vf = mb_velocity(m, x, fw);
    const Vec3 Fc = catch_force(x);
    out.force[fw] += Fc + drag_force(model_.fw_drag, W - vf) + ground_force(model_, pf, vf);
    // The equal and opposite force on the net at the attachment, and its torque ({net}).
    const Mat3 R = mb_attitude(m, x, n).toRotationMatrix();
    out.force[n] -= Fc;
    out.torque[n] += state_.catch_point_net.cross(R.transpose() * (-Fc));
  } else {
    // Moved by the fixed-wing model; here it just floats (its state is overwritten each step).
    out.force[fw] = Vec3(0, 0, -m.bodies[static_cast<std::size_t>(fw)].mass * m.g);
  }
}

void RecoverySim::derivative(double t, const MbVector& x, MbVector& dx) {
  loads(t, x, loads_);
  mb_derivative(model_.mb, ws_, x, loads_, dx, state_.active, false);
}

void RecoverySim::add_event(const char* kind, const char* what, double value) {
  if (state_.n_events >= kMaxRecoveryEvents) return;
  state_.events[static_cast<std::size_t>(state_.n_events++)] = {state_.t, kind, what, value};
}

void RecoverySim::inject_faults() {
  for (std::size_t i = 0; i < model_.faults.size(); ++i) {
    const RecoveryFault& f = model_.faults[i];
    if (state_.fault_fired[i] || state_.t < f.t) continue;
    state_.fault_fired[i] = 1;
    add_event("fault", recovery_fault_name(f.kind));
    if (state_.out.fault_time < 0) {
      state_.out.fault_time = state_.t;
      state_.out.fault_what = recovery_fault_name(f.kind);
    }
    for (int k = 0; k < 2; ++k) {
      if (f.vehicle >= 0 && f.vehicle != k) continue;
      const auto ku = static_cast<std::size_t>(k);
      if (f.kind == RecoveryFaultKind::kPilot) state_.pilot_abort[ku] = true;
      if (f.kind == RecoveryFaultKind::kBattery) {
        state_.battery[ku].soc = std::min(state_.battery[ku].soc, f.soc);
      }
    }
  }
}

void RecoverySim::sense(double dt) {
  const MultibodyModel& m = model_.mb;
  const double t = state_.t;
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    // The multirotor's agent: GNSS, IMU (the accelerations of the last dynamics evaluation),
    // telemetry, navigation.
    PlatformTruth tr;
    tr.p = mb_position(m, state_.x, k);
    tr.v = mb_velocity(m, state_.x, k);
    tr.a = ws_.acc.segment<3>(m.v_off[ku]);
    tr.R = mb_attitude(m, state_.x, k).toRotationMatrix();
    tr.omega_b = mb_body_rate(m, state_.x, k);
    tr.tension = state_.cable_force_meas[ku].norm();
    agents_[ku].sense(t, tr);
    state_.gnss_valid[ku] = agents_[ku].gnss_samples() > 0;
    state_.gnss[ku].fix = agents_[ku].measurement().fix;
  }
  if (!state_.caught) {
    PlatformTruth tr;
    tr.p = state_.fw.p;
    tr.v = fw_velocity();
    GnssSample s;
    if (fw_nav_gnss_.step(t, tr, s)) {
      state_.fw_nav = s;
      state_.fw_nav_valid = true;
    }
    if (fw_rtk_gnss_.step(t, tr, s)) {
      Message msg;
      msg.type = MessageType::kState;
      msg.from = 0;
      msg.count = 7;
      msg.data[0] = s.t_meas;
      for (int i = 0; i < 3; ++i) {
        msg.data[static_cast<std::size_t>(1 + i)] = s.p(i);
        msg.data[static_cast<std::size_t>(4 + i)] = s.v(i);
      }
      net_.send(msg, t);
    }
  }
  if (state_.tick % div_.sensor_every == 0) {
    for (std::size_t u = 0; u < 2; ++u) {
      Vec3 f = state_.cable_force_int[u] / std::max(state_.cable_int_time, 1e-12);
      if (state_.cable_int_time == 0.0)
        f = cable_force_on(model_.mb, ws_, model_.uavs[u].body, 1.0, 0.0);
      state_.cable_force_meas[u] = f;
      state_.cable_force_int[u].setZero();
    }
    state_.cable_int_time = 0.0;
  }
  (void)dt;
}

void RecoverySim::control() {
  const MultibodyModel& m = model_.mb;
  const double t = state_.t;
  const double dtc = static_cast<double>(div_.control_every) * model_.rates.dt;
  // Messages: the fixed-wing's RTK state (kept by uav1, the coordinator) and the other
  // multirotor's broadcast; any message resets the link timer.
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    inbox_[ku].clear();
    net_.deliver(t, k + 1, inbox_[ku]);
    for (std::size_t i = 0; i < inbox_[ku].size(); ++i) {
      const Message& msg = inbox_[ku][i];
      state_.last_rx[ku] = std::max(state_.last_rx[ku], msg.t_arrive);
      if (msg.from == 0 && k == 0) {
        state_.fw_msg = msg;
        state_.fw_msg_valid = true;
      } else if (msg.from == 2 - k) {
        state_.nb_msg[ku] = msg;
        state_.nb_valid[ku] = true;
      }
    }
  }
  // Own navigation: the latest (delayed) GNSS position extrapolated with the velocity
  // (the on-board latency handling), velocity from the autopilot.
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    // The agent's navigation estimate (IMU + delayed GNSS, code-GPS fallback).
    const Vec3 v = agents_[ku].measurement().v;
    state_.v_est[ku] = v;
    state_.p_est[ku] = agents_[ku].measurement().p;
    Message msg;
    msg.type = MessageType::kState;
    msg.from = k + 1;
    msg.count = 6;
    for (int i = 0; i < 3; ++i) {
      msg.data[static_cast<std::size_t>(i)] = state_.p_est[ku](i);
      msg.data[static_cast<std::size_t>(3 + i)] = v(i);
    }
    net_.send(msg, t);
    const Quat q = mb_attitude(m, state_.x, k);
    const MbUav& u = model_.uavs[ku];
    const double thrust = u.autopilot.mode == AutopilotMode::kIdealForce
                              ? state_.F_cmd[ku].norm()
                              : autopilot_thrust(u.params, state_.setpoint[ku], q);
    battery_step(model_.battery, state_.battery[ku], thrust, dtc);
  }
  // Failsafes (Section 8.4.6) on each vehicle's own measurements.
  std::array<VehicleHealth, kNetVehicles> h{};
  for (std::size_t k = 0; k < 2; ++k) {
    h[k].pilot_abort = state_.pilot_abort[k];
    h[k].battery_fraction = state_.battery[k].soc;
    h[k].battery_voltage = state_.battery[k].voltage;
    h[k].load = state_.cable_force_meas[k].norm() / m.g;
    h[k].last_link_rx = state_.last_rx[k];
    h[k].rtk_fix = !state_.gnss_valid[k] || state_.gnss[k].fix != GnssFix::kLost;
  }
  // The weight check guards against a snag: once the fixed-wing hangs in the net its weight is
  // expected (an off-centre catch puts most of its 1.5 kg on one multirotor).
  FailsafeParams fp = model_.failsafe;
  if (state_.caught && !model_.weight_after_catch) fp.weight_check = false;
  const FailsafeResult fs = failsafe_update(fp, state_.failsafe, t, h);
  const bool coord_tick = state_.tick % coord_every_ == 0;
  if (coord_tick || (fs.abort() && state_.sup.mode != RecoveryMode::kAbort))
    coordinate(static_cast<double>(coord_every_) * model_.rates.dt, coord_tick);

  // Formation control (Design 2) or the abort manoeuvre.
  MissionState ms;
  ms.v = state_.mission.v + (t - state_.t_mission) * state_.mission.a;
  ms.v_dot = state_.mission.a;
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const MbUav& u = model_.uavs[ku];
    Vec3 F;
    if (state_.released) {
      const Vec3 vd = abort_velocity(state_.p_est[ku], state_.abort_cmd.target[ku], model_.abort);
      F = Vec3(0, 0, -u.params.mass * m.g) +
          u.params.mass * model_.abort_k_v * (vd - state_.v_est[ku]);
    } else {
      Vec3 p_nb = state_.p_est[ku], v_nb = state_.v_est[ku];
      if (state_.nb_valid[ku]) {
        const Message& nm = state_.nb_msg[ku];
        v_nb = Vec3(nm.data[3], nm.data[4], nm.data[5]);
        p_nb = Vec3(nm.data[0], nm.data[1], nm.data[2]) + (t - nm.t_sent) * v_nb;
      }
      // The one edge: z = x_1 - x_2.
      if (state_.nb_valid[ku]) {
        state_.z[ku][0] = k == 0 ? Vec3(state_.p_est[0] - p_nb) : Vec3(p_nb - state_.p_est[1]);
        state_.z_dot[ku][0] = k == 0 ? Vec3(state_.v_est[0] - v_nb) : Vec3(v_nb - state_.v_est[1]);
      } else {
        state_.z[ku][0] = state_.z_d[0];
        state_.z_dot[ku][0].setZero();
      }
      PassivityInput in;
      in.v = state_.v_est[ku];
      in.mass = u.params.mass;
      in.z = &state_.z[ku];
      in.z_dot = &state_.z_dot[ku];
      F = passivity_update(model_.passivity, k, state_.pv[ku], in, state_.z_d, ms, dtc);
    }
    state_.F_cmd[ku] = F;
    if (u.autopilot.mode == AutopilotMode::kAttitude)
      state_.setpoint[ku] = autopilot_setpoint(u.autopilot, u.params, F, model_.runway.heading);
  }
  // Fixed-wing autopilot on its code-GPS estimate (extrapolated to now).
  if (!state_.caught && state_.fw_nav_valid) {
    const FixedWingNavEstimate nav{state_.fw_nav.p + (t - state_.fw_nav.t_meas) * state_.fw_nav.v,
                                   state_.fw_nav.v};
    state_.fw_cmd = fixed_wing_autopilot(model_.fw_autopilot, model_.pattern, state_.fw_ap, nav);
  }
}

void RecoverySim::coordinate(double dtc, bool full) {
  const double t = state_.t;
  const VirtualRunway& rw = model_.runway;
  ImpactPrediction ip;
  ip.time_to_impact = std::numeric_limits<double>::infinity();
  Vec3 pf = Vec3::Zero(), vf = Vec3::Zero();
  if (state_.fw_msg_valid) {
    const Message& fm = state_.fw_msg;
    vf = Vec3(fm.data[4], fm.data[5], fm.data[6]);
    pf = Vec3(fm.data[1], fm.data[2], fm.data[3]) + (t - fm.data[0]) * vf;
    ip = predict_impact(rw, pf, vf, model_.gate);
  }
  const Vec3 p_bar = net_centroid(state_.p_est[0], state_.p_est[1], offset_);
  const Vec3 pbp = runway_from_ned(rw, p_bar);
  if (full && !state_.along.active)
    state_.plan = plan_along_track(model_.along, ip.v_along, rw.r_c, pbp.x());
  SupervisorInput in;
  in.t = t;
  in.time_to_impact = ip.time_to_impact;
  in.approaching = ip.approaching;
  in.start_lead = std::isfinite(state_.plan.duration) ? state_.plan.duration : 0.0;
  in.catch_detected = state_.catch_flag;
  in.miss_detected = state_.miss_flag;
  in.abort = state_.failsafe.reason;
  state_.catch_flag = state_.miss_flag = false;
  const RecoveryMode before = state_.sup.mode;
  state_.sup_out = supervisor_step(model_.supervisor, state_.sup, in);
  const RecoveryMode mode = state_.sup_out.mode;
  if (state_.sup_out.changed) {
    add_event("mode", recovery_mode_name(mode));
    if (mode == RecoveryMode::kAbort) {
      add_event("abort", abort_reason_name(state_.failsafe.reason));
      RecoveryOutcome& o = state_.out;
      o.abort = state_.failsafe.reason;
      o.abort_vehicle = state_.failsafe.vehicle;
      o.abort_time = t;
      o.weight_failsafe = o.abort == AbortReason::kOverweight;
      const MultibodyModel& m = model_.mb;
      o.abort_separation = (mb_position(m, state_.x, 0) - mb_position(m, state_.x, 1)).norm();
      // Drop the net: the cables can never be taut again.
      state_.released = true;
      for (std::size_t i = 0; i < 2; ++i) {
        model_.mb.cables[i].length = kReleasedLength;
        state_.active[i] = 0;
      }
      state_.abort_cmd = abort_targets(state_.p_est[0], state_.p_est[1], model_.abort);
    }
    if (mode == RecoveryMode::kReturn) state_.x_hold = pbp.x();
    if (before == RecoveryMode::kStart) state_.along.active = false;
  }
  if (!full || mode == RecoveryMode::kAbort) return;
  if (state_.sup_out.start_along_track)
    state_.along = along_track_start(state_.plan, ip.time_to_impact);

  // Cross-track generator (8.4)-(8.7) with the mode's profile, net law (8.8).
  TrackingInput tin;
  if (mode == RecoveryMode::kApproach || mode == RecoveryMode::kStart) {
    tin.p_f = cross_track(runway_from_ned(rw, pf));
    tin.v_f = cross_track(runway_vector_from_ned(rw, vf));
  } else if (mode == RecoveryMode::kCatch || mode == RecoveryMode::kReturn) {
    tin.p_f = state_.gen.x;  // held
  }
  const TrackingGeneratorParams& tp =
      model_.profiles[static_cast<std::size_t>(state_.sup_out.gain)];
  tracking_update(tp, rw.fence, state_.gen, tin, dtc);
  const Vec2 v_cross = net_cross_track_velocity(state_.gen, cross_track(pbp), tp.k_p);

  // Along track: the open-loop profile in start; otherwise hold (or brake) with a slew limit.
  AlongTrackSetpoint as;
  if (mode == RecoveryMode::kStart && state_.along.active) {
    as = along_track_setpoint(state_.plan, state_.along);
    state_.x_ref = along_track_position(state_.plan, state_.along.t);
    // The formation lags the open-loop profile (adaptive bias building up, the net trailing on
    // its cables): a proportional pull of the net's along-track position toward the profile's,
    // as (8.8) does across the track, so the net is at r_c when the fixed-wing arrives.
    as.v += model_.along_gain * (state_.x_ref - pbp.x());
    state_.v_along = as.v;
    state_.a_along = as.a;
  } else {
    double target = 0.0;
    if (mode != RecoveryMode::kCatch) {
      target = std::clamp(model_.along_hold_gain * (state_.x_hold - pbp.x()),
                          -model_.along_hold_speed, model_.along_hold_speed);
      state_.x_ref = state_.x_hold;
    } else {
      state_.x_ref = pbp.x();
    }
    const double a =
        std::clamp((target - state_.v_along) / dtc, -model_.along_brake, model_.along_brake);
    state_.a_along = a;
    state_.v_along += a * dtc;
    as = {state_.v_along - a * dtc, a};  // velocity at the start of the period + its slope
  }
  state_.mission = mission_setpoint(rw, as, v_cross, state_.gen.a);
  state_.t_mission = t;
  along_track_step(state_.along, dtc);
}

void RecoverySim::detect_crossing() {
  const NetRectangle now = net_rectangle(state_.x);
  const Vec3 q1 = fw_position();
  if (!state_.caught) {
    const CatchResult c = detect_net_crossing(state_.net_prev, now, state_.fw_prev, q1);
    if (c.outcome != CatchOutcome::kNone && c.centre_distance <= model_.crossing_gate) {
      RecoveryOutcome& o = state_.out;
      if (o.first_crossing_centre < 0) o.first_crossing_centre = c.centre_distance;
      const MultibodyModel& m = model_.mb;
      if (c.outcome == CatchOutcome::kCatch) {
        state_.caught = true;
        ++o.catches;
        if (state_.released) ++o.catches_after_abort;
        o.catch_time = state_.t;
        o.catch_hit = c;
        const Vec3 v_fw = fixed_wing_ground_velocity(
            state_.fw, wind_velocity(model_.wind, state_.wind, state_.t));
        o.catch_rel_speed = (v_fw - mb_velocity(m, state_.x, model_.net)).dot(now.normal());
        o.catch_net_along = runway_from_ned(model_.runway, now.centre).x();
        const Mat3 R = mb_attitude(m, state_.x, model_.net).toRotationMatrix();
        state_.catch_point_net = R.transpose() * (c.point_n - mb_position(m, state_.x, model_.net));
        mb_set_body(m, state_.x, model_.fw, q1, v_fw);
        state_.catch_flag = true;
        add_event("catch", "fixed-wing in the net", c.edge_distance);
      } else if (!state_.released) {  // a dropped net passed by is no recovery attempt
        ++o.misses;
        o.last_miss_centre = c.centre_distance;
        state_.miss_flag = true;
        add_event("miss", "fixed-wing passed outside the net", c.centre_distance);
      }
    }
  }
  state_.net_prev = now;
  state_.fw_prev = q1;
}

std::optional<std::string> RecoverySim::step() {
  const MultibodyModel& m = model_.mb;
  const double dt = model_.rates.dt;
  inject_faults();
  sense(dt);
  if (state_.tick % div_.control_every == 0) control();
  loads(state_.t, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, true);
  for (std::size_t u = 0; u < 2; ++u) {
    state_.cable_force_int[u] += cable_force_on(m, ws_, model_.uavs[u].body, dt, 0.0);
  }
  state_.cable_int_time += dt;
  const Vec3 W = wind_velocity(model_.wind, state_.wind, state_.t);
  const auto f = [this](double t, const MbVector& x, MbVector& dx) { derivative(t, x, dx); };
  if (model_.integrator == IntegratorKind::kRk4)
    rk4_step(f, state_.t, state_.x, dt, buf_);
  else
    rk45_advance(f, state_.t, state_.x, dt, state_.rk45_h, model_.rk45, state_.rk45_stats, buf_);
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies[b].kind == BodyKind::kRigid) state_.x.segment<4>(m.x_off[b] + 6).normalize();
  const int snapped = mb_resolve_taut(m, ws_, state_.x, state_.active);
  if (snapped > 0)
    for (std::size_t u = 0; u < 2; ++u) {
      state_.cable_force_int[u] += cable_force_on(m, ws_, model_.uavs[u].body, 0.0, 1.0);
    }
  if (!state_.caught) {
    fixed_wing_step(model_.fw_params, state_.fw, state_.fw_cmd, W, dt);
    mb_set_body(m, state_.x, model_.fw, state_.fw.p, fixed_wing_ground_velocity(state_.fw, W));
  }
  wind_advance(model_.wind, state_.wind, dt);
  ++state_.tick;
  state_.t = static_cast<double>(state_.tick) * dt;
  detect_crossing();
  // The fixed-wing slides toward the middle of the sagging net (body y: across the width).
  if (state_.caught && model_.catch_slide_tau > 0.0)
    state_.catch_point_net.y() *= std::exp(-dt / model_.catch_slide_tau);
  if (state_.caught) {
    const Mat3 R = mb_attitude(m, state_.x, model_.net).toRotationMatrix();
    const double stretch = (mb_position(m, state_.x, model_.fw) -
                            mb_position(m, state_.x, model_.net) - R * state_.catch_point_net)
                               .norm();
    state_.out.max_stretch = std::max(state_.out.max_stretch, stretch);
  }
  if (!state_.x.allFinite())
    return "state became non-finite at t = " + std::to_string(state_.t) + " s";
  return std::nullopt;
}

std::vector<std::string> RecoverySim::columns() const {
  std::vector<std::string> c{"t"};
  const auto vec = [&c](const std::string& n) {
    for (const char* k : {"x", "y", "z"}) c.push_back(n + "." + k);
  };
  const auto att = [&c](const std::string& n) {
    for (const char* k : {".att.roll", ".att.pitch", ".att.yaw"}) c.push_back(n + k);
  };
  for (int k = 0; k < 2; ++k) {
    const std::string u = "uav" + std::to_string(k + 1);
    for (const char* s : {".p", ".v", ".a"}) vec(u + s);
    att(u);
    for (const char* s : {".omega", ".thrust", ".cmd.F", ".f_ext", ".ctrl.cable_force",
                          ".ctrl.theta_hat", ".ctrl.u", ".ctrl.xi", ".ctrl.p_est"})
      vec(u + s);
    for (const char* s : {".ctrl.load_kg", ".ctrl.battery_soc", ".ctrl.rtk_fix", ".ctrl.link_age"})
      c.push_back(u + s);
  }
  for (const char* s : {"net.p", "net.v", "net.a"}) vec(s);
  att("net");
  vec("net.f_ext");
  vec("net.f_catch");
  vec("fw.p");
  vec("fw.v");
  c.push_back("fw.airspeed");
  att("fw");
  c.push_back("fw.caught");
  c.push_back("fw.stretch");
  for (int i = 0; i < 2; ++i) {
    const std::string n = "cable" + std::to_string(i + 1);
    c.push_back(n + ".tension");
    c.push_back(n + ".length");
    c.push_back(n + ".taut");
    vec(n + ".a");
    vec(n + ".b");
  }
  vec("ref.p");
  vec("ref.v");
  vec("ref.a");
  for (const char* s :
       {"ref.cross.y", "ref.cross.z", "ref.along", "fw.cross.y", "fw.cross.z", "fw.along",
        "net.cross.y", "net.cross.z", "net.along", "sup.mode", "sup.gain", "sup.time_to_impact"})
    c.push_back(s);
  vec("wind.v");
  return c;
}

void RecoverySim::log_row(double* row) {
  const MultibodyModel& m = model_.mb;
  loads(state_.t, state_.x, loads_);
  mb_derivative(m, ws_, state_.x, loads_, dx_, state_.active, false);
  const Vec3 W = wind_velocity(model_.wind, state_.wind, state_.t);
  const VirtualRunway& rw = model_.runway;
  int i = 0;
  const auto put = [&](const Vec3& v) {
    row[i++] = v.x();
    row[i++] = v.y();
    row[i++] = v.z();
  };
  row[i++] = state_.t;
  for (int k = 0; k < 2; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const MbUav& u = model_.uavs[ku];
    const Vec3 v = mb_velocity(m, state_.x, k);
    const Quat q = mb_attitude(m, state_.x, k);
    put(mb_position(m, state_.x, k));
    put(v);
    put(ws_.acc.segment<3>(m.v_off[static_cast<std::size_t>(k)]));
    put(euler_zyx(q.toRotationMatrix()));
    put(mb_body_rate(m, state_.x, k));
    put(u.autopilot.mode == AutopilotMode::kIdealForce
            ? state_.F_cmd[ku]
            : rotor_force(q, autopilot_thrust(u.params, state_.setpoint[ku], q)));
    put(state_.F_cmd[ku]);
    put(drag_force(u.params.drag, W - v));
    put(state_.cable_force_meas[ku]);
    put(state_.pv[ku].theta_hat);
    put(state_.pv[ku].u);
    put(state_.pv[ku].xi);
    put(state_.p_est[ku]);
    row[i++] = state_.cable_force_meas[ku].norm() / m.g;
    row[i++] = state_.battery[ku].soc;
    row[i++] = state_.gnss_valid[ku] && state_.gnss[ku].fix == GnssFix::kLost ? 0.0 : 1.0;
    row[i++] = state_.t - state_.last_rx[ku];
  }
  const int n = model_.net;
  const Vec3 pn = mb_position(m, state_.x, n), vn = mb_velocity(m, state_.x, n);
  put(pn);
  put(vn);
  put(ws_.acc.segment<3>(m.v_off[static_cast<std::size_t>(n)]));
  put(euler_zyx(mb_attitude(m, state_.x, n).toRotationMatrix()));
  Vec3 f_ext = drag_force(model_.net_drag, W - vn) + ground_force(model_, pn, vn);
  for (const RecoveryFault& f : model_.faults)
    if (f.kind == RecoveryFaultKind::kOverweight && state_.t >= f.t && state_.t < f.t + f.duration)
      f_ext += f.force;
  put(f_ext);
  const Vec3 Fc = catch_force(state_.x);
  put(-Fc);
  const Vec3 pf = fw_position(), vf = fw_velocity();
  put(pf);
  put(vf);
  if (state_.caught) {
    const Vec3 va = vf - W;
    row[i++] = va.norm();
    put(Vec3(0.0, std::atan2(-vf.z(), vf.head<2>().norm()), std::atan2(vf.y(), vf.x())));
  } else {
    row[i++] = state_.fw.airspeed;
    put(Vec3(state_.fw.phi, state_.fw.gamma, state_.fw.chi));
  }
  row[i++] = state_.caught ? 1.0 : 0.0;
  row[i++] = model_.catch_stiffness > 0 ? Fc.norm() / model_.catch_stiffness : 0.0;
  for (std::size_t c = 0; c < 2; ++c) {
    const CableInfo& ci = ws_.cable[c];
    row[i++] = ci.tension;
    row[i++] = ci.length;
    row[i++] = ci.active ? 1.0 : 0.0;
    put(ci.end_a);
    put(ci.end_b);
  }
  put(runway_to_ned(rw, Vec3(state_.x_ref, state_.gen.x.x(), state_.gen.x.y())));
  put(state_.mission.v);
  put(state_.mission.a);
  row[i++] = state_.gen.x.x();
  row[i++] = state_.gen.x.y();
  row[i++] = state_.x_ref;
  const Vec3 fpp = runway_from_ned(rw, pf), npp = runway_from_ned(rw, pn);
  row[i++] = fpp.y();
  row[i++] = fpp.z();
  row[i++] = fpp.x();
  row[i++] = npp.y();
  row[i++] = npp.z();
  row[i++] = npp.x();
  row[i++] = static_cast<double>(state_.sup.mode);
  row[i++] = static_cast<double>(state_.sup_out.gain);
  const ImpactPrediction ip = predict_impact(rw, pf, vf, model_.gate);
  row[i++] = std::isfinite(ip.time_to_impact) ? std::clamp(ip.time_to_impact, -1e3, 1e3) : 1e3;
  put(W);
}

}  // namespace slung
