// Multirotor rigid body (3.14)-(3.19) and the autopilot that turns a desired inertial force
// into thrust and attitude. Units SI; forces in {n} (NED); body rates in {b}.
#pragma once

#include "slung/math/rotation.hpp"

namespace slung {

// Aerodynamic drag f = c_lin v_rel + c_quad |v_rel| v_rel, v_rel = wind - body velocity (m/s).
struct DragParams {
  double linear = 0.0;     // N/(m/s)
  double quadratic = 0.0;  // N/(m/s)^2
};

inline Vec3 drag_force(const DragParams& d, const Vec3& v_rel) {
  return (d.linear + d.quadratic * v_rel.norm()) * v_rel;
}

// Defaults: the Ch. 2 hexacopter (about 2.5 kg with avionics).
struct MultirotorParams {
  double mass = 2.5;                        // kg
  Vec3 inertia = Vec3(0.035, 0.035, 0.06);  // principal inertia about the CG (kg m^2), {b}
  double thrust_min = 0.5;                  // N
  double thrust_max = 60.0;                 // N (six motors, about 1 kgf each)
  DragParams drag{0.0, 0.06};
};

enum class AutopilotMode {
  kIdealForce,  // (3.23): the commanded inertial force is applied exactly and instantly
  kAttitude,    // (3.24)-(3.28)/Algorithm 5.1: thrust + roll/pitch setpoints, 2nd-order attitude
};

struct AutopilotParams {
  AutopilotMode mode = AutopilotMode::kAttitude;
  double bandwidth = 12.0;  // attitude response natural frequency (rad/s)
  double damping = 0.9;     // attitude response damping ratio
  double tilt_max = 0.61;   // maximum tilt of the thrust axis from vertical (rad)
};

// What the autopilot holds between two commands.
struct AutopilotSetpoint {
  Vec3 force = Vec3::Zero();  // desired inertial force (N, {n}) after the tilt limit
  Quat q_d = Quat::Identity();
};

// Algorithm 5.1 with a tilt limit: desired force (N, {n}) and yaw (rad) -> attitude setpoint.
// The horizontal part is scaled down when the tilt would exceed tilt_max (vertical priority).
AutopilotSetpoint autopilot_setpoint(const AutopilotParams& ap, const MultirotorParams& mr,
                                     const Vec3& F_d, double yaw_d);

// Algorithm 5.1 step 1, (5.4): collective thrust T = -F_z / (cos th cos ph) at the current
// attitude, clamped to the thrust limits (N).
double autopilot_thrust(const MultirotorParams& mr, const AutopilotSetpoint& sp, const Quat& q);

// Inner attitude loop as a torque (N m, {b}) that gives a second-order response of the set
// bandwidth and damping: tau = I (wn^2 e - 2 zeta wn omega) + omega x I omega.
Vec3 autopilot_torque(const AutopilotParams& ap, const MultirotorParams& mr, const Quat& q,
                      const Vec3& omega, const Quat& q_d);

// (3.19) rigid-body rotational dynamics: I omega' = -omega x I omega + tau.
inline Vec3 angular_acceleration(const MultirotorParams& mr, const Vec3& omega, const Vec3& tau) {
  const Vec3 Iw = mr.inertia.cwiseProduct(omega);
  return (tau - omega.cross(Iw)).cwiseQuotient(mr.inertia);
}

// Rotor force in {n}: R(q) [0, 0, -T].
inline Vec3 rotor_force(const Quat& q, double thrust) {
  return q * Vec3(0.0, 0.0, -thrust);
}

}  // namespace slung
