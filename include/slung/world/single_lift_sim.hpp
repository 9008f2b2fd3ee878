// Single-lift world: the Kane plant (3.29) with a 6-dof multirotor attitude and its autopilot,
// wind and drag, and the truth the vehicle's sensors look at. The vehicle's agent (sensors,
// navigation, the controller named by controller.type) is stepped with it by the scheduler
// (sim/simulation.hpp): SingleLiftSim. Model (immutable) / State (explicit) / outputs are
// separate; step() does not allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slung/agent/controller.hpp"
#include "slung/dynamics/kane_single_lift.hpp"
#include "slung/dynamics/multirotor.hpp"
#include "slung/dynamics/wind.hpp"
#include "slung/platform/sensors.hpp"
#include "slung/sim/integrators.hpp"
#include "slung/sim/scheduler.hpp"
#include "slung/sim/simulation.hpp"

namespace slung {

struct SingleLiftInitial {
  Eigen::Vector3d p = Eigen::Vector3d(0, 0, -10);  // m, {n}
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double phi_L = 0.0, theta_L = 0.0, dphi_L = 0.0, dtheta_L = 0.0;  // rad, rad/s
  double yaw = 0.0;                                                 // rad
};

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
  // The vehicle's controller (controller.type; slung/scenario/controllers.hpp) and its on-board
  // sensors and navigation.
  std::shared_ptr<const ControllerSpec> controller;
  VehicleSensorParams sensors;
};

// Plant state vector: [p(3), v(3), ph, th, ph', th', q(w,x,y,z), omega_b(3)].
using SingleLiftX = Eigen::Matrix<double, 17, 1>;

struct SingleLiftState {
  double t = 0.0;
  long tick = 0;
  SingleLiftX x = SingleLiftX::Zero();
  WindState wind;
  AutopilotSetpoint setpoint;
  Eigen::Vector3d F_cmd = Eigen::Vector3d::Zero();  // the force the autopilot was asked for
  BatteryState battery;
  double tension_sensed = 0.0;  // wire tension when the sensors last looked (N)
  double rk45_h = 1e-3;
  Rk45Stats rk45_stats;
};

// Everything a log row needs, computed from the state (true accelerations and forces).
struct SingleLiftOutputs {
  Eigen::Vector3d p, v, a, att, thrust, f_ext_uav;
  Eigen::Vector3d p_L, v_L, a_L, f_ext_load, wind;
  double phi_L, theta_L, dphi_L, dtheta_L, tension, length;
};

// The plant side of the scheduler's Plant contract (sim/simulation.hpp).
class SingleLiftPlant {
 public:
  using Model = SingleLiftModel;
  SingleLiftPlant(const SingleLiftModel& model, std::uint64_t seed);

  const SingleLiftModel& model() const { return model_; }
  const SingleLiftState& state() const { return state_; }
  SingleLiftState& mutable_state() { return state_; }
  SingleLiftOutputs outputs() const;
  // Plant derivative with the current held command (exposed for tests).
  void derivative(double t, const SingleLiftX& x, SingleLiftX& dx) const;

  // Plant contract.
  int vehicles() const { return 1; }
  const ControllerSpec* controller_spec() const { return model_.controller.get(); }
  AgentSetup agent_setup(int k) const;
  std::size_t inbox_capacity() const { return 1; }
  double time() const { return state_.t; }
  long tick() const { return state_.tick; }
  double dt() const { return model_.rates.dt; }
  const SchedulerDividers& dividers() const { return rates_; }
  bool radio_every_tick() const { return false; }
  // The world starts with zero thrust: the first update is at t = 0, before any physics.
  void apply_initial(int, const Setpoint&) {}
  void start() {}
  void begin_tick() {}
  void truth(int k, PlatformTruth& x);
  void deliver(int, Inbox&) {}  // one vehicle: no radio
  void send(int, const Message&) {}
  void apply(int k, const Setpoint& sp, double dt_control);
  void on_event(int, const AgentEvent&) {}
  void end_control() {}
  std::optional<std::string> advance();
  void columns(std::vector<std::string>& c) const;
  int log_row(double* row) const;
  void team_truth(TeamTruth& tt);

 private:
  SingleLiftModel model_;
  std::uint64_t seed_;
  SchedulerDividers rates_;
  SingleLiftState state_;
  Vec3 truth_p_ = Vec3::Zero();
};

// The single-lift world with its vehicle's agent.
using SingleLiftSim = Simulation<SingleLiftPlant>;

}  // namespace slung
