// Chapter 5 distributed kinematic control: each multirotor measures only the tension and the
// direction of its own wire (spherical angles mu, l of (5.16)-(5.17)) and its own velocity and
// acceleration. Frames {n} NED; angles in rad; SI units.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace slung {

// Wire direction of vehicle j: xbar = p_j - p_load = d [cos mu cos l, cos mu sin l, -sin mu].
struct WireAngles {
  double mu = 0.0;  // elevation of the vehicle above the load (5.16), pi/2 = directly above
  double l = 0.0;   // azimuth (5.17)
  double d = 0.0;   // distance (m)
};

// (5.16)-(5.17) with atan2 so that the vertical case (load directly below) gives mu = pi/2,
// l = 0 and no NaN.
WireAngles wire_angles(const Eigen::Vector3d& xbar);

// (5.8) the load's pull on the vehicle from the measured tension and wire angles.
Eigen::Vector3d load_force(double tension, const WireAngles& a);

struct KinematicParams {
  double k1 = 1.0, k2 = 1.0;  // (5.11) gains on the mu and l errors (m/s per rad)
  Eigen::Vector3d Kp = Eigen::Vector3d::Constant(8.0);  // (5.10) velocity gains (N s/m)
  Eigen::Vector3d Kd = Eigen::Vector3d::Constant(2.0);  // (5.10) acceleration gains (N s^2/m)
  std::vector<double> mu_d, l_d;                        // desired angles per vehicle (rad)
  double v_max = 2.0;                                   // limit on |v_d| (m/s)
  // Section 5.2.3: load transport from a common start time (a shared plan), once the formation
  // has settled. The transport velocity K_l (eta_ld - eta_l) is limited in speed and rate.
  bool transport = false;
  Eigen::Vector3d load_target = Eigen::Vector3d::Zero();
  double K_l = 1.0;
  double transport_start = 15.0;      // s
  double transport_speed_max = 0.5;   // m/s
  double transport_accel_max = 0.25;  // m/s^2
  double g = 9.81;
};

struct KinematicVehicleState {
  Eigen::Vector3d v_d = Eigen::Vector3d::Zero();       // last reference velocity
  Eigen::Vector3d v_d_prev = Eigen::Vector3d::Zero();  // for v_d' by differences
  Eigen::Vector3d v_p = Eigen::Vector3d::Zero();       // transport velocity (rate limited)
  bool started = false;                                // first update done
  bool transporting = false;
  double mu_err = 0.0, l_err = 0.0;  // last errors (rad)
};

struct KinematicInput {
  double mass = 1.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // own velocity ({n})
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // own acceleration ({n}), from the IMU
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // own position (for the load-position estimate)
  double tension = 0.0;                         // load cell (N)
  WireAngles wire;                              // from the gimbal encoders + attitude
};

// Angle wrapped to (-pi, pi].
double wrap_angle(double a);

// (5.11)/(5.15) group coordination plus the Section 5.2.3 transport term: reference velocity.
Eigen::Vector3d kinematic_reference(const KinematicParams& p, int j, KinematicVehicleState& s,
                                    const KinematicInput& in, double t, double dt);

// (5.9)-(5.10): the desired force ({n}, N) for vehicle j at time t; advances its state over dt.
Eigen::Vector3d kinematic_update(const KinematicParams& p, int j, KinematicVehicleState& s,
                                 const KinematicInput& in, double t, double dt);

}  // namespace slung
