// Chapter 6 coordinated path following: each multirotor follows its own path p_d,i(gamma_i)
// from the path generator (6.51)-(6.56) with the backstepping law (6.19)-(6.45), cancelling the
// measured load force, and speeds up or slows down its path parameter with the coordination
// input (6.50) computed from its neighbours' gamma_j and gamma_j' over the communication graph.
// Frames {n} NED (gravity +z); SI units; gamma in metres of load path.
//
// The position loop is written in {n} instead of the yaw-rotated frame of (6.16)-(6.18): the
// thesis' yaw-frame model drops the transport term S(r) M v of (6.4), and with gains that are
// the same about z both forms give the same law. Yaw follows psi_d(gamma) with (6.31).
#pragma once

#include <vector>

#include "slung/guidance/formation_path.hpp"
#include "slung/math/graph.hpp"

namespace slung {

struct PathFollowingParams {
  FormationPathParams path;
  FormationGraph graph;           // communication graph (vertices = vehicles)
  Vec3 Kp = Vec3::Constant(5.0);  // (6.30) 1/s
  Vec3 Kd = Vec3::Constant(5.0);  // (6.39) N s/m
  double k_psi = 1.0;             // (6.31) 1/s
  double k_eta = 20.0;            // (6.44) 1/s
  double K1 = 30.0, K2 = 30.0;    // (6.50) 1/s
  Vec3 D = Vec3::Zero();          // (6.18) linear drag model (N s/m)
  std::vector<double> gamma0;     // initial path parameters (m); default 0
  bool coordinate = true;         // false: v~ = 0 (each vehicle on its own)
  double g = 9.81;
};

struct PathFollowingState {
  double gamma = 0.0, gamma_dot = 0.0;  // path parameter (m) and its rate (m/s); set gamma0
  bool started = false;
  double psi_cmd = 0.0;  // yaw setpoint integrated from (6.31) (rad)
  // Last evaluation, for logging.
  Vec3 p_d = Vec3::Zero(), z1 = Vec3::Zero(), z2 = Vec3::Zero();
  double z_psi = 0.0, eta = 0.0, v_L = 0.0, v_tilde = 0.0, h3 = 0.0, gamma_ddot = 0.0;
};

// What vehicle i measures (perfect for now) and receives.
struct PathFollowingInput {
  double mass = 1.0;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();  // own position and velocity ({n})
  double psi = 0.0;                         // own yaw (rad)
  Vec3 f_load = Vec3::Zero();               // measured load force on the vehicle ({n}, N)
  // Neighbours' (gamma_j, gamma_j') as last received.
  const double* nb_gamma = nullptr;
  const double* nb_gamma_dot = nullptr;
  int n_nb = 0;
};

// The control law at one instant (no integration): force, yaw rate, gamma'' and the Lyapunov
// function V3 (6.42) of the path-following error.
struct PathFollowingLaw {
  Vec3 F = Vec3::Zero();  // (6.39) desired inertial force on the vehicle ({n}, N)
  double r = 0.0;         // (6.31) yaw rate (rad/s)
  double gamma_ddot = 0.0;
  double v_tilde = 0.0;  // (6.50)
  double V3 = 0.0;       // (6.42)
  // Stiff linear parts of gamma'' (for a stable discrete update): -c gamma' and
  // -k_nb sum_j (gamma - gamma_j) with k_self = k_nb deg; nb_rate_sum = sum_j gamma_j'.
  double c_self = 0.0, k_self = 0.0, k_nb = 0.0, nb_rate_sum = 0.0;
  FormationPathPoint path;
  Vec3 z1 = Vec3::Zero(), z2 = Vec3::Zero();
  double z_psi = 0.0, eta = 0.0, h3 = 0.0;
};
PathFollowingLaw path_following_law(const PathFollowingParams& p, int i, double gamma,
                                    double gamma_dot, const PathFollowingInput& in);

// One control period: evaluates the law and advances gamma, gamma' and the yaw setpoint by dt
// (implicit in the linear terms that are stiff with the thesis' K1, K2). Returns F.
Vec3 path_following_update(const PathFollowingParams& p, int i, PathFollowingState& s,
                           const PathFollowingInput& in, double dt);

}  // namespace slung
