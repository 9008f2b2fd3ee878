// The C++ worlds behind slung.envs (python/slung/envs/): one vehicle's agent whose controller is
// the environment's action (an autopilot force setpoint), stepped one control period per env
// step, without Python in the loop, so that VectorEnv steps K worlds on T C++ threads.
//
// SingleLiftCore (SlungSingleLift-v0): a single-lift scenario (default ch3_step_damped). The
// reference is the scenario's own Ch. 3 reference model (the backstepping controller runs beside
// the action, its force unused). Observation (16): navigation p, v ({n}, m, m/s), encoder load
// angles phi_L, theta_L and rates (rad, rad/s), reference p, v. Reward and termination: see
// python/slung/envs/single_lift.py.
//
// CoopCore (SlungCoopTransport-v0): a multibody scenario with n vehicles; each agent's action is
// its force setpoint; each observes its own measurement and its radio inbox (the latest state
// message from every other vehicle).
#pragma once

#include <pybind11/pybind11.h>

namespace slung::py {

void bind_envs(pybind11::module_& m);

}  // namespace slung::py
