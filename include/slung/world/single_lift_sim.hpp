// Single-lift world: the Kane plant (3.29) with a 6-dof multirotor attitude and its autopilot,
// wind and drag, the on-board sensors and navigation (agent), the Chapter 3 controller, composed by
// a multi-rate scheduler. Model (immutable) / State (explicit) / outputs are separate; step() does
// not allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slung/control/single_lift_controller.hpp"
#include "slung/dynamics/kane_single_lift.hpp"
#include "slung/dynamics/multirotor.hpp"
#include "slung/dynamics/wind.hpp"
#include "slung/agent/vehicle_agent.hpp"
#include "slung/sim/integrators.hpp"
#include "slung/sim/scheduler.hpp"

namespace slung {

struct SingleLiftInitial {
  Eigen::Vector3d p = Eigen::Vector3d(0, 0, -10);  // m, {n}
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double phi_L = 0.0, theta_L = 0.0, dphi_L = 0.0, dtheta_L = 0.0;  // rad, rad/s
  double yaw = 0.0;                                                 // rad
};

enum class ControllerKind { kNone, kCh3 };

struct SingleLiftModel {
  KaneParams plant;      // true masses, wire, pivot damping
  MultirotorParams uav;  // inertia, thrust limits, drag; uav.mass == plant.m_c
  AutopilotParams autopilot;
  DragParams load_drag{0.0, 0.005};
  WindParams wind;
  SingleLiftInitial initial;
  SimRates rates;
  IntegratorKind integrator = IntegratorKind::kRk4;
  Rk45Options rk45;
  ControllerKind controller = ControllerKind::kCh3;
  Ch3ControllerParams ch3;
  Eigen::Vector3d open_loop_force = Eigen::Vector3d::Zero();  // for kNone (N, {n})
  VehicleSensorParams sensors;  // the multirotor's on-board sensors and navigation
};

// Plant state vector: [p(3), v(3), ph, th, ph', th', q(w,x,y,z), omega_b(3)].
using SingleLiftX = Eigen::Matrix<double, 17, 1>;

struct SingleLiftState {
  double t = 0.0;
  long tick = 0;
  SingleLiftX x = SingleLiftX::Zero();
  WindState wind;
  AutopilotSetpoint setpoint;
  Eigen::Vector3d F_cmd = Eigen::Vector3d::Zero();
  SingleLiftMeasurement meas;
  Ch3ControllerState ctrl;
  VehicleAgent agent;  // sensors + navigation: what the controller sees of p and v
  // Load angles (3.29) from the agent's wire direction and their filtered derivative.
  Eigen::Vector2d enc = Eigen::Vector2d::Zero(), enc_rate = Eigen::Vector2d::Zero();
  double enc_t = -1.0;
  double rk45_h = 1e-3;
  Rk45Stats rk45_stats;
};

// Everything a log row needs, computed from the state (true accelerations and forces).
struct SingleLiftOutputs {
  Eigen::Vector3d p, v, a, att, thrust, f_ext_uav;
  Eigen::Vector3d p_L, v_L, a_L, f_ext_load, wind;
  double phi_L, theta_L, dphi_L, dtheta_L, tension, length;
};

class SingleLiftSim {
 public:
  SingleLiftSim(const SingleLiftModel& model, std::uint64_t seed);

  // One physics step with the scheduled sensor and control updates at its start.
  // Returns an error message when the state went non-finite or an invariant broke.
  std::optional<std::string> step();

  const SingleLiftModel& model() const { return model_; }
  const SingleLiftState& state() const { return state_; }
  SingleLiftState& mutable_state() { return state_; }
  long total_steps() const { return rates_.total_steps; }
  bool done() const { return state_.tick >= rates_.total_steps; }
  bool log_due() const { return state_.tick % rates_.log_every == 0; }

  SingleLiftOutputs outputs() const;
  // Column names of the log (LOGS.md) and the values of one row at the current state.
  static std::vector<std::string> columns();
  void log_row(double* row) const;

  // Plant derivative with the current held command (exposed for tests).
  void derivative(double t, const SingleLiftX& x, SingleLiftX& dx) const;

 private:
  void sense_and_control();
  SingleLiftModel model_;
  SchedulerDividers rates_;
  SingleLiftState state_;
};

}  // namespace slung
