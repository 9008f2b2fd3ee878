// How a world's autopilot model takes an agent's Setpoint (agent/controller.hpp): the inertial
// force it is asked for (N, {n}) and the attitude setpoint it holds until the next command.
// Shared by the three worlds. q_now: the vehicle's attitude (for hold_yaw).
#pragma once

#include "slung/agent/controller.hpp"
#include "slung/dynamics/multirotor.hpp"

namespace slung {

inline void autopilot_input(const AutopilotParams& ap, const MultirotorParams& mr,
                            const Setpoint& s, const Quat& q_now, Vec3& F, AutopilotSetpoint& sp) {
  if (s.kind == Setpoint::Kind::kAttitudeThrust) {
    // The force the thrust gives at the desired attitude; the autopilot tracks the attitude.
    F = rotor_force(s.attitude, s.thrust);
    sp.force = F;
    sp.q_d = s.attitude;
    return;
  }
  F = s.force;
  const double yaw = s.hold_yaw ? euler_zyx(q_now.toRotationMatrix()).z() : s.yaw;
  // Algorithm 5.1 (tilt limit, thrust along the body axis).
  sp = autopilot_setpoint(ap, mr, F, yaw);
}

}  // namespace slung
