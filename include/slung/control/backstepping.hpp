// Chapter 3 trajectory-tracking controller for a multirotor with a suspended load:
// backstepping with integral (wind) action, (3.37)-(3.60). Output is the desired inertial
// force F (N, {n} NED) of (3.57). The controller uses its own belief of the model parameters.
#pragma once

#include "slung/dynamics/kane_single_lift.hpp"

namespace slung {

struct BacksteppingParams {
  KaneParams model;  // the controller's model: masses, wire length, d, epsilon (3.35)
  Eigen::Vector3d K1 = Eigen::Vector3d::Constant(1.0);       // diag K1 (1/s)
  Vec5 K2 = (Vec5() << 6.0, 6.0, 6.0, 1.0, 1.0).finished();  // diag K2
  double rho = 2.0;                                          // (3.49) wind-estimate gain
};

// Explicit controller state: alpha_4:5 of (3.59) and the wind estimate w_hat of (3.49).
struct BacksteppingState {
  Eigen::Vector2d alpha45 = Eigen::Vector2d::Zero();  // rad/s
  Eigen::Vector3d w_hat = Eigen::Vector3d::Zero();    // N
  // Diagnostics of the last update.
  Eigen::Vector3d z1 = Eigen::Vector3d::Zero();
  Vec5 z2 = Vec5::Zero();
  Eigen::Vector2d alpha45_dot = Eigen::Vector2d::Zero();
};

// What the controller knows at a control instant.
struct BacksteppingInput {
  Eigen::Vector3d p, v;   // multirotor position and velocity (m, m/s, {n})
  double phi_L, theta_L;  // load angles (rad)
  double dphi_L, dtheta_L;
  Eigen::Vector3d r, r_dot, r_ddot;  // reference (m, m/s, m/s^2)
};

// Computes F by (3.57) and advances alpha_4:5 by (3.59) and w_hat by (3.49) over dt (s).
Eigen::Vector3d backstepping_update(const BacksteppingParams& p, BacksteppingState& s,
                                    const BacksteppingInput& in, double dt);

}  // namespace slung
