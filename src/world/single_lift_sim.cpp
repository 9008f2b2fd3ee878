#include "slung/world/single_lift_sim.hpp"

#include <algorithm>
#include <cmath>

#include "slung/sim/row_writer.hpp"
#include "slung/world/autopilot_input.hpp"

namespace slung {

namespace {

Quat quat_of(const SingleLiftX& x) {
  return Quat(x(10), x(11), x(12), x(13)).normalized();
}

void set_quat(SingleLiftX& x, const Quat& q) {
  x.segment<4>(10) << q.w(), q.x(), q.y(), q.z();
}

// Applied rotor force for the held setpoint at the attitude in x.
Vec3 applied_force(const SingleLiftModel& m, const SingleLiftState& s, const Quat& q) {
  if (m.autopilot.mode == AutopilotMode::kIdealForce) return s.F_cmd;
  return rotor_force(q, autopilot_thrust(m.uav, s.setpoint, q));
}

}  // namespace

SingleLiftPlant::SingleLiftPlant(const SingleLiftModel& model, std::uint64_t seed)
    : model_(model), seed_(seed), rates_(make_dividers(model.rates)) {
  const SingleLiftInitial& in = model_.initial;
  state_.x.segment<3>(0) = in.p;
  state_.x.segment<3>(3) = in.v;
  state_.x.segment<4>(6) << in.phi_L, in.theta_L, in.dphi_L, in.dtheta_L;
  set_quat(state_.x, quat_from_euler(0.0, 0.0, in.yaw));
  state_.setpoint.q_d = quat_from_euler(0.0, 0.0, in.yaw);
  wind_init(model_.wind, state_.wind, seed);
  state_.rk45_h = model_.rates.dt;
  battery_init(model_.sensors.battery, state_.battery, model_.sensors.battery_soc0);
}

AgentSetup SingleLiftPlant::agent_setup(int) const {
  AgentSetup a;
  a.sensors = model_.sensors;
  a.seed = seed_ * 1000003ULL + 7919ULL;
  a.ctx.index = 0;
  a.ctx.node = 0;
  a.ctx.vehicles = 1;
  a.ctx.mass = model_.uav.mass;
  a.ctx.g = model_.plant.g;
  a.ctx.period = static_cast<double>(rates_.control_every) * model_.rates.dt;
  a.ctx.team_p0 = {model_.initial.p};
  a.ctx.team_v0 = {model_.initial.v};
  return a;
}

void SingleLiftPlant::derivative(double t, const SingleLiftX& x, SingleLiftX& dx) const {
  const Vec3 v = x.segment<3>(3);
  const double ph = x(6), th = x(7), dph = x(8), dth = x(9);
  const Quat q = quat_of(x);
  const Vec3 omega = x.segment<3>(14);
  KaneTerms k;
  kane_terms(model_.plant, ph, th, dph, dth, k);
  // Wind acts through drag on the multirotor and on the load.
  const Vec3 W = wind_velocity(model_.wind, state_.wind, t);
  const Vec3 v_L = v + k.J * Eigen::Vector2d(dph, dth);
  const Vec3 f_uav = drag_force(model_.uav.drag, W - v);
  const Vec3 f_load = drag_force(model_.load_drag, W - v_L);
  // (3.29): generalized forces of thrust + drag on the multirotor and drag on the load.
  Vec5 tau = load_generalized_force(k, f_load);
  tau.head<3>() += applied_force(model_, state_, q) + f_uav;
  Vec5 nu;
  nu << v, dph, dth;
  const Vec5 acc = kane_accel(model_.plant, k, nu, tau);
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = acc.head<3>();
  dx.segment<2>(6) << dph, dth;
  dx.segment<2>(8) = acc.tail<2>();
  // (3.18)-(3.19) attitude with the autopilot's inner loop; frozen for the ideal-force model.
  if (model_.autopilot.mode == AutopilotMode::kAttitude) {
    dx.segment<4>(10) = quat_derivative(x.segment<4>(10), omega);
    const Vec3 tq = autopilot_torque(model_.autopilot, model_.uav, q, omega, state_.setpoint.q_d);
    dx.segment<3>(14) = angular_acceleration(model_.uav, omega, tq);
  } else {
    dx.segment<7>(10).setZero();
  }
}

void SingleLiftPlant::truth(int, PlatformTruth& x) {
  const SingleLiftOutputs o = outputs();
  x.p = o.p;
  x.v = o.v;
  x.a = o.a;
  x.R = quat_of(state_.x).toRotationMatrix();
  x.omega_b = state_.x.segment<3>(14);
  x.wire_n = (o.p_L - o.p).normalized();
  x.tension = o.tension;
  x.cable_force = o.tension * x.wire_n;
  x.load_offset = o.p - o.p_L;
  x.load_angles << state_.x(6), state_.x(7);
  x.load_rates << state_.x(8), state_.x(9);
  x.battery_soc = state_.battery.soc;
  x.battery_v = state_.battery.voltage;
  state_.tension_sensed = o.tension;
}

void SingleLiftPlant::apply(int, const Setpoint& sp, double dt_control) {
  autopilot_input(model_.autopilot, model_.uav, sp, quat_of(state_.x), state_.F_cmd,
                  state_.setpoint);
  battery_step(model_.sensors.battery, state_.battery, state_.F_cmd.norm(), dt_control);
  if (model_.autopilot.mode == AutopilotMode::kIdealForce) {
    // The ideal autopilot realizes F exactly; the attitude shown is the one that would.
    set_quat(state_.x, state_.setpoint.q_d);
    state_.x.segment<3>(14).setZero();
  }
}

std::optional<std::string> SingleLiftPlant::advance() {
  // The taut-wire Kane model is only valid while the wire pulls.
  const double tension_tol = -1e-3 * model_.plant.m_L * model_.plant.g;
  if (state_.tick % rates_.sensor_every == 0 && state_.tension_sensed < tension_tol)
    return "the wire would push (tension " + std::to_string(state_.tension_sensed) +
           " N) at t = " + std::to_string(state_.t) +
           " s: the taut-wire single-lift model does not hold";
  const double dt = model_.rates.dt;
  const auto f = [this](double t, const SingleLiftX& x, SingleLiftX& dx) { derivative(t, x, dx); };
  if (model_.integrator == IntegratorKind::kRk4)
    rk4_step(f, state_.t, state_.x, dt);
  else
    rk45_advance(f, state_.t, state_.x, dt, state_.rk45_h, model_.rk45, state_.rk45_stats);
  // Keep the quaternion on the unit sphere.
  state_.x.segment<4>(10).normalize();
  wind_advance(model_.wind, state_.wind, dt);
  ++state_.tick;
  state_.t = static_cast<double>(state_.tick) * dt;
  if (!state_.x.allFinite())
    return "state became non-finite at t = " + std::to_string(state_.t) + " s";
  if (std::abs(std::cos(state_.x(7))) < 1e-3)
    return "load angle theta_L reached the model singularity (pi/2) at t = " +
           std::to_string(state_.t) + " s";
  return std::nullopt;
}

void SingleLiftPlant::team_truth(TeamTruth& tt) {
  const SingleLiftOutputs o = outputs();
  truth_p_ = o.p;
  tt.p = &truth_p_;
  tt.vehicles = 1;
  tt.has_load = true;
  tt.load_p = o.p_L;
}

SingleLiftOutputs SingleLiftPlant::outputs() const {
  SingleLiftOutputs o;
  const SingleLiftX& x = state_.x;
  SingleLiftX dx;
  derivative(state_.t, x, dx);
  const KaneParams& kp = model_.plant;
  KaneTerms k;
  kane_terms(kp, x(6), x(7), x(8), x(9), k);
  const Quat q = quat_of(x);
  const Eigen::Vector2d qd(x(8), x(9)), qdd(dx(8), dx(9));
  o.p = x.segment<3>(0);
  o.v = x.segment<3>(3);
  o.a = dx.segment<3>(3);
  o.att = euler_zyx(q.toRotationMatrix());
  o.thrust = applied_force(model_, state_, q);
  o.wind = wind_velocity(model_.wind, state_.wind, state_.t);
  o.p_L = o.p + k.r_L;
  o.v_L = o.v + k.J * qd;
  o.a_L = o.a + k.J * qdd + k.Jdot * qd;
  // The pivot damping D of (3.29) is an internal force pair: f_d on the load, -f_d on the uav.
  const Vec3 f_d = pivot_damping_force(kp, k, x(8), x(9));
  o.f_ext_uav = drag_force(model_.uav.drag, o.wind - o.v) - f_d;
  o.f_ext_load = drag_force(model_.load_drag, o.wind - o.v_L) + f_d;
  o.phi_L = x(6);
  o.theta_L = x(7);
  o.dphi_L = x(8);
  o.dtheta_L = x(9);
  // Wire tension from the load's Newton equation along the wire (unit vector load -> uav).
  const Vec3 u = -k.r_L / kp.L;
  o.tension = u.dot(kp.m_L * (o.a_L - Vec3(0, 0, kp.g)) - o.f_ext_load);
  o.length = k.r_L.norm();
  return o;
}

void SingleLiftPlant::columns(std::vector<std::string>& c) const {
  c.push_back("t");
  const auto vec = [&c](const std::string& n) {
    for (const char* k : {"x", "y", "z"}) c.push_back(n + "." + k);
  };
  for (const char* n : {"uav1.p", "uav1.v", "uav1.a"}) vec(n);
  for (const char* n : {"uav1.att.roll", "uav1.att.pitch", "uav1.att.yaw"}) c.push_back(n);
  for (const char* n :
       {"uav1.thrust", "uav1.cmd.F", "uav1.f_ext", "load.p", "load.v", "load.a", "load.f_ext"})
    vec(n);
  for (const char* n : {"load.phi_L", "load.theta_L", "load.dphi_L", "load.dtheta_L",
                        "cable1.tension", "cable1.length"})
    c.push_back(n);
  for (const char* n : {"cable1.a", "cable1.b", "wind.v"}) vec(n);
  c.push_back("uav1.battery.soc");
}

int SingleLiftPlant::log_row(double* row) const {
  const SingleLiftOutputs o = outputs();
  RowWriter w(row);
  w.put(state_.t);
  w.put(o.p);
  w.put(o.v);
  w.put(o.a);
  w.put(o.att);
  w.put(o.thrust);
  w.put(state_.F_cmd);
  w.put(o.f_ext_uav);
  w.put(o.p_L);
  w.put(o.v_L);
  w.put(o.a_L);
  w.put(o.f_ext_load);
  for (double d : {o.phi_L, o.theta_L, o.dphi_L, o.dtheta_L, o.tension, o.length}) w.put(d);
  w.put(o.p);
  w.put(o.p_L);
  w.put(o.wind);
  w.put(state_.battery.soc);
  return w.count();
}

}  // namespace slung
