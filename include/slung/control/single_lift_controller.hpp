// The complete Chapter 3 single-lift controller of Figure 3.16: trajectory source (waypoints or
// a figure-8) -> saturated reference model (3.71)-(3.75) -> ZV input shaper (3.79) -> + S(p_k)
// x delayed feedback (3.82) -> backstepping (3.57) -> desired force F. Each swing-damping part
// can be switched off. Runs at a fixed period dt; all buffers are sized in init.
#pragma once

#include <vector>

#include "slung/control/backstepping.hpp"
#include "slung/guidance/reference_model.hpp"
#include "slung/guidance/swing_damping.hpp"

namespace slung {

struct Waypoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m, {n}
  double hold = 0.0;                            // s to stay after arrival before the next waypoint
};

// Gerono lemniscate x = a sin(w t), y = (b/2) sin(2 w t) about `center`, w = 2 pi / period,
// starting at `start` s (the vehicle hovers at the centre before).
struct Figure8 {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double a = 10.0, b = 10.0;  // m
  double period = 30.0;       // s per lap
  double start = 20.0;        // s
  double laps = 1.0;
};

struct TrajectoryParams {
  enum class Kind { kWaypoints, kFigure8 } kind = Kind::kWaypoints;
  std::vector<Waypoint> waypoints;
  Figure8 figure8;
  double accept_radius = 0.05;  // m: reference within this of a waypoint counts as arrived
};

struct Ch3ControllerParams {
  BacksteppingParams backstepping;
  ReferenceModelParams reference;
  TrajectoryParams trajectory;
  bool shaper_enabled = false;
  bool feedback_enabled = false;
  bool sigmoid_enabled = false;
  double shaper_zeta = 0.0;        // damping ratio assumed by the shaper
  DelayedFeedbackParams feedback;  // omega_d and length filled from the controller model
  SigmoidParams sigmoid;
  double yaw = 0.0;  // rad, held
};

// Measurements available to the controller (perfect sensors fill them from the truth).
struct SingleLiftMeasurement {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  double phi_L = 0.0, theta_L = 0.0, dphi_L = 0.0, dtheta_L = 0.0;
  double tension = 0.0;
};

struct Ch3ControllerState {
  ReferenceState ref;
  std::size_t wp_index = 0;
  double wp_hold_left = -1.0;  // < 0: not yet arrived
  ZvShaper shaper;
  DelayedFeedback feedback;
  SigmoidSchedule sigmoid;
  BacksteppingState bs;
  // Signals of the last update, for logging.
  Xi xi_raw = Xi::Zero();                           // reference-model output
  Eigen::Vector3d ref_j = Eigen::Vector3d::Zero();  // its jerk (m/s^3)
  Xi xi_I = Xi::Zero();                             // after the shaper
  Xi xi_D = Xi::Zero();                             // delayed feedback
  Xi xi = Xi::Zero();                               // what the tracking controller follows
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();
  double gain = 0.0;  // S(p_k)
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
};

// Natural and damped pendulum frequencies from the controller's wire length and shaper zeta.
double pendulum_omega_n(const Ch3ControllerParams& p);

void ch3_init(const Ch3ControllerParams& p, Ch3ControllerState& s, const Eigen::Vector3d& p0,
              double dt);

// One control period at time t (s): returns the desired inertial force F (N, {n}).
Eigen::Vector3d ch3_update(const Ch3ControllerParams& p, Ch3ControllerState& s,
                           const SingleLiftMeasurement& m, double t, double dt);

}  // namespace slung
