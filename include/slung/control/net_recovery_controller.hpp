// The Chapter 8 recovery team's on-board software (Section 8.3), one Controller per multirotor:
//  - each vehicle: its radio (the fixed-wing's RTK broadcast, the other multirotor's state), its
//    share of the failsafes' inputs (Section 8.4.6: pilot switch, battery, load cell, link, RTK),
//    and its formation control (Ch. 7 Design 2 on the two-vehicle graph) or, after an abort, the
//    abort manoeuvre;
//  - vehicle 0 also runs the coordinator (RecoveryCoordinator: the supervisor, the cross-track
//    tracking generator (8.4)-(8.7), the net law (8.8), the along-track profile from r0 and the
//    mission velocity (8.9)) and the failsafe check of the team.
// The two share the team bus (agent/controller.hpp: instant, lossless): vehicle 1 posts its
// health and navigation state at the start of each control tick; vehicle 0 posts the
// coordinator's mission velocity and abort command after its update.
// Frames {n} NED, runway {p}; SI units. No allocation in update().
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "slung/agent/controller.hpp"
#include "slung/control/failsafe.hpp"
#include "slung/control/passivity.hpp"
#include "slung/control/supervisor.hpp"
#include "slung/guidance/net_recovery.hpp"
#include "slung/guidance/virtual_runway.hpp"

namespace slung {

struct NetRecoveryParams {
  VirtualRunway runway;
  ImpactGate gate;
  double coordinator_period = 0.1;  // s (the thesis' 10 Hz net-recovery coordinator)
  long coordinator_every = 5;   // control ticks per coordinator tick
  double coordinator_dt = 0.1;  // s, the coordinator's period (the thesis' 10 Hz)
  AlongTrackParams along;
  double along_hold_gain = 0.5;  // 1/s, along-track position hold outside the start profile
  // 1/s: during start, v += along_gain (x_profile - x_net); 0 = the profile purely open loop.
  double along_gain = 0.5;
  double along_hold_speed = 3.0;  // m/s
  double along_brake = 3.0;       // m/s^2, along-track slew (hold, brake after the catch)
  SupervisorParams supervisor;
  std::array<TrackingGeneratorParams, 3> profiles{tuning_profile(GainProfile::kCruise),
                                                  tuning_profile(GainProfile::kNormal),
                                                  tuning_profile(GainProfile::kHighGain)};
  // Formation (Chapter 7, Design 2) on a two-vehicle graph; x_d sets the separation.
  PassivityParams passivity;
  double abort_k_v = 2.0;  // 1/s, velocity loop of the abort manoeuvre
  FailsafeParams failsafe;
  bool weight_after_catch = true;  // keep the weight failsafe armed once the fixed-wing is caught
  AbortParams abort;
  // p_offset of Section 8.3.3 (from the multirotors' centroid down to the net centre, {n}) and
  // the net's weight each multirotor holds before the first update (kg), from the planned start.
  Vec3 net_offset = Vec3::Zero();
  Vec3 net_p0 = Vec3::Zero();  // planned start of the net centre ({n}, m)
  double net_share = 0.0;
  int fw_node = 0;  // the fixed-wing's radio node
};

// The rest of the team's configuration from the mission plan: the runway and impact gate, the
// coordinator's timing on the physics step dt and control period, and the planned start of the
// multirotors and the net (p_offset, the net's share of weight each multirotor holds).
void net_recovery_plan(NetRecoveryParams& p, const VirtualRunway& runway, const ImpactGate& gate,
                       const Vec3& uav1_p0, const Vec3& uav2_p0, const Vec3& net_p0,
                       double net_mass, double dt, double control_period);

// The coordinator's state (on vehicle 0).
struct CoordinatorState {
  SupervisorState sup;
  SupervisorOutput sup_out;
  TrackingState gen;
  AlongTrackPlan plan;
  AlongTrackState along;
  double v_along = 0.0, a_along = 0.0;  // along-track command outside the profile
  double x_hold = 0.0;                  // m, along-track hold target
  double x_ref = 0.0;                   // m, along-track reference position (logged)
  MissionSetpoint mission;
  double t_mission = 0.0;  // s, coordinator tick of `mission`
  bool released = false;   // abort: the net is dropped
  AbortCommand abort_cmd;
};

// What the coordinator knows at one of its ticks.
struct CoordinatorInput {
  double t = 0.0;
  bool fw_valid = false;                   // a fixed-wing RTK message has arrived
  Vec3 fw_p = Vec3::Zero(), fw_v = Vec3::Zero();  // its position extrapolated to t, velocity
  Vec3 p1 = Vec3::Zero(), p2 = Vec3::Zero();      // the multirotors' navigation positions
  bool catch_detected = false, miss_detected = false;
  AbortReason abort = AbortReason::kNone;
  int abort_vehicle = -1;
};

void coordinator_init(const NetRecoveryParams& p, CoordinatorState& s, const Vec3& net_p0);

// One coordinator tick of dt (full), or only the supervisor's abort transition (!full).
// Mode changes and the abort are reported as events ("mode", "abort" with the vehicle).
void coordinator_step(const NetRecoveryParams& p, CoordinatorState& s, const CoordinatorInput& in,
                      double dt, bool full, ControlOutput& out);

struct NetRecoverySpec final : ControllerSpec {
  NetRecoveryParams params;
  const char* type() const override { return "net_recovery"; }
  std::unique_ptr<Controller> make(const VehicleContext& ctx) const override;
};

class NetRecoveryController final : public Controller {
 public:
  NetRecoveryController(const VehicleContext& ctx, const NetRecoveryParams& p);
  void receive(const Message& msg) override;
  void publish(const ControlInput& in, ControlOutput& out) override;
  void update(const ControlInput& in, ControlOutput& out) override;
  Setpoint initial_setpoint() const override;
  void signal_names(std::vector<std::string>& names) const override;
  void signals(const VehicleMeasurement& now, double t, double* out) const override;
  const CoordinatorState& coordinator() const { return c_; }
  const PassivityVehicleState& formation() const { return pv_; }

 private:
  bool coordinating() const { return context().index == 0; }
  VehicleHealth health(const VehicleMeasurement& m) const;

  NetRecoveryParams p_;
  // Radio.
  Message fw_msg_, nb_msg_;
  bool fw_valid_ = false, nb_valid_ = false;
  double last_rx_ = 0.0;
  // Team bus: the other vehicle's health and state (on 0), the coordinator's command (on 1).
  VehicleHealth nb_health_;
  Vec3 nb_p_ = Vec3::Zero(), nb_v_ = Vec3::Zero();
  // Formation and navigation.
  PassivityVehicleState pv_;
  std::vector<Vec3> z_d_, z_, z_dot_;
  Vec3 p_est_ = Vec3::Zero(), v_est_ = Vec3::Zero();
  // Coordinator (on 0) or its last command (on 1).
  CoordinatorState c_;
  FailsafeState failsafe_;
  long ticks_ = 0;
  int seen_catches_ = 0, seen_misses_ = 0;
};

}  // namespace slung
