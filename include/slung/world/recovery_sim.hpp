// Net-recovery world of Chapter 8 (Sections 8.2-8.5): two multirotors (6-dof rigid bodies with
// their autopilots) carry a 5 x 3 m net (a rigid plate with rods) on two rigid cables to its top
// corners, on the Udwadia-Kalaba engine; a fixed-wing (its own point-mass model and L1 pattern
// autopilot, flying on a wandering code-GPS estimate) flies the rectangular pattern; the virtual
// runway is aligned with its landing leg.
//
// Control (Section 8.3): the fixed-wing broadcasts its RTK position/velocity over the network;
// the coordinator (on uav1, at coordinator_period) predicts the impact, runs the supervisor,
// the cross-track tracking generator (8.4)-(8.7) with the supervisor's gain profile, the net law
// (8.8) (stable sign) and the along-track profile started at r0, and forms the mission velocity
// (8.9); each multirotor runs the Chapter 7 passivity Design 2 (adaptive bias for the net's
// pull) on a two-vehicle graph at control_period, from its own (delayed, extrapolated) GNSS
// position and the other's broadcast. Failsafes (Section 8.4.6) on each vehicle's load cell,
// battery, link and RTK state; abort releases the net and flies the multirotors apart.
//
// Catch: detect_net_crossing between consecutive physics steps; on a catch the fixed-wing
// becomes a point body hanging in the net on a 3-D spring-damper ("the net's give") from the
// crossing point, with the equal and opposite force (and its torque) on the net.
//
// Frames {n} NED (ground at z = ground_z), runway frame {p} (virtual_runway.hpp); SI units.
// No I/O; step() does not allocate.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slung/control/passivity.hpp"
#include "slung/control/supervisor.hpp"
#include "slung/dynamics/fixed_wing.hpp"
#include "slung/dynamics/multibody.hpp"
#include "slung/dynamics/wind.hpp"
#include "slung/dynamics/net_catch.hpp"
#include "slung/platform/links.hpp"
#include "slung/platform/sensors.hpp"
#include "slung/agent/vehicle_agent.hpp"
#include "slung/sim/integrators.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/sim/scheduler.hpp"

namespace slung {

enum class RecoveryFaultKind { kPilot, kBattery, kOverweight, kLink, kRtk };
// "pilot", "battery", "overweight", "link", "rtk" (the AbortReason each one should trigger).
const char* recovery_fault_name(RecoveryFaultKind k);

// An injected fault. pilot: the abort button of `vehicle` at t. battery: the battery of
// `vehicle` drops to `soc` at t (a failing cell). overweight: a snag pulls the net with `force`
// ({n}, N) during [t, t + duration). link: every link into `vehicle` (all links if vehicle < 0)
// is down during [t, t + duration) (the reader turns it into Network outages). rtk: the RTK
// receiver of `vehicle` loses lock during [t, t + duration) (reader: a GNSS fix interval; the
// receiver bridges with code GPS).
struct RecoveryFault {
  RecoveryFaultKind kind = RecoveryFaultKind::kPilot;
  double t = 0.0;                 // s, injection time
  int vehicle = 0;                // 0-based multirotor index; -1: both / all
  double duration = 1e9;          // s
  double soc = 0.1;               // battery: state of charge after the fault
  Vec3 force = Vec3(0, 0, 30.0);  // overweight: N, {n}
};

struct RecoverySimModel {
  // Bodies uav1, uav2 (rigid), net (rigid), fw (point; moved by the fixed-wing model until the
  // catch); cables 0, 1: uav k -> net top corner k (rigid).
  MultibodyModel mb;
  std::vector<MbUav> uavs;  // two
  int net = 2, fw = 3;
  std::vector<MbInitialBody> initial;        // uav1, uav2, net (the fw's comes from fw_initial)
  double net_width = 5.0, net_height = 3.0;  // m
  DragParams net_drag{0.0, 0.05};
  WindParams wind;
  SimRates rates;  // control_period: formation control and failsafes; sensor_period: load cells
  IntegratorKind integrator = IntegratorKind::kRk4;
  Rk45Options rk45;
  double coordinator_period = 0.1;  // s (the thesis' 10 Hz net-recovery coordinator)

  // Fixed-wing.
  double fw_mass = 1.5;  // kg
  FixedWingParams fw_params;
  FixedWingAutopilotParams fw_autopilot;
  FlightPattern pattern;
  FixedWingState fw_initial;
  int fw_initial_leg = 0;
  GnssParams fw_nav_gnss;         // what its autopilot navigates on (code GPS: default_fix kLost)
  GnssParams fw_rtk_gnss;         // what it broadcasts (RTK)
  DragParams fw_drag{0.0, 0.05};  // after the catch (motor cut, no lift)

  // Runway, coordinator, supervisor.
  VirtualRunway runway;
  AlongTrackParams along;
  double along_hold_gain = 0.5;  // 1/s, along-track position hold outside the start profile
  // 1/s: during start, v += along_gain (x_profile - x_net); 0 = the profile purely open loop.
  double along_gain = 0.5;
  double along_hold_speed = 3.0;  // m/s
  double along_brake = 3.0;       // m/s^2, along-track slew (hold, brake after the catch)
  double crossing_gate = 30.0;    // m, plane crossings farther from the net centre are ignored
  SupervisorParams supervisor;
  ImpactGate gate;
  std::array<TrackingGeneratorParams, 3> profiles{tuning_profile(GainProfile::kCruise),
                                                  tuning_profile(GainProfile::kNormal),
                                                  tuning_profile(GainProfile::kHighGain)};

  // Formation (Chapter 7, Design 2) on a two-vehicle graph; x_d sets the separation.
  PassivityParams passivity;
  double abort_k_v = 2.0;  // 1/s, velocity loop of the abort manoeuvre

  // Platform.
  std::array<GnssParams, 2> uav_gnss;
  // Each multirotor's agent (sim/agent.hpp): IMU, telemetry, navigation (fused by default) on
  // top of its receiver uav_gnss[k]; the load cells are the sim's mean cable force.
  VehicleSensorParams uav_sensors;
  NetworkParams network;  // nodes 0: fw, 1: uav1, 2: uav2
  BatteryParams battery;
  std::array<double, 2> battery_soc0{1.0, 1.0};
  FailsafeParams failsafe;
  bool weight_after_catch = true;  // keep the weight failsafe armed once the fixed-wing is caught
  AbortParams abort;

  // Catch and ground.
  double catch_stiffness = 25.0;  // N/m
  double catch_damping = 5.0;     // N s/m
  // The caught fixed-wing slides across the sagging net toward its middle (the lowest point):
  // the attachment's across-net coordinate relaxes to 0 with this time constant (s); 0 = stays.
  double catch_slide_tau = 1.0;
  double ground_z = 0.0;  // m ({n} z of the ground)
  double ground_stiffness = 2000.0, ground_damping = 100.0, ground_friction = 5.0;

  std::vector<RecoveryFault> faults;
};

// What happened, for events, metrics and the sweep.
struct RecoveryEvent {
  double t = 0.0;
  const char* kind = "";  // "mode", "catch", "miss", "fault", "abort"
  const char* what = "";  // static string
  double value = 0.0;     // catch: edge distance; miss: centre distance
};
inline constexpr int kMaxRecoveryEvents = 256;

struct RecoveryOutcome {
  int catches = 0, misses = 0;
  double catch_time = -1.0;             // s
  CatchResult catch_hit;                // the catch's crossing
  double catch_rel_speed = 0.0;         // m/s, fixed-wing minus net along the net normal
  double catch_net_along = 0.0;         // m, net centre's x_p at the catch
  double first_crossing_centre = -1.0;  // m, centre distance of the first crossing (catch/miss)
  double last_miss_centre = -1.0;       // m
  double max_stretch = 0.0;  // m, largest spring stretch after the catch (the net's give)
  double fault_time = -1.0;  // s, first injected fault
  const char* fault_what = "";
  AbortReason abort = AbortReason::kNone;
  int abort_vehicle = -1;
  double abort_time = -1.0;       // s
  double abort_separation = 0.0;  // m, multirotor distance at the abort
  int catches_after_abort = 0;
  bool weight_failsafe = false;  // the overweight condition fired
};

struct RecoverySimState {
  double t = 0.0;
  long tick = 0;
  MbVector x;
  ActiveSet active;
  WindState wind;
  std::array<AutopilotSetpoint, 2> setpoint{};
  std::array<Vec3, 2> F_cmd{};
  std::array<Vec3, 2> cable_force_meas{}, cable_force_int{};
  double cable_int_time = 0.0;
  double rk45_h = 1e-3;
  Rk45Stats rk45_stats;
  // Fixed-wing.
  FixedWingState fw;
  FixedWingAutopilotState fw_ap;
  FixedWingCommand fw_cmd;
  GnssSample fw_nav;  // latest code-GPS sample
  bool fw_nav_valid = false;
  bool caught = false;
  Vec3 catch_point_net = Vec3::Zero();  // attachment in the net frame
  // Multirotor navigation and links.
  std::array<GnssSample, 2> gnss{};
  std::array<bool, 2> gnss_valid{false, false};
  std::array<Vec3, 2> p_est{}, v_est{};
  std::array<Message, 2> nb_msg{};  // latest state message from the other multirotor
  std::array<bool, 2> nb_valid{false, false};
  Message fw_msg;  // latest fixed-wing message received by uav1
  bool fw_msg_valid = false;
  std::array<double, 2> last_rx{0.0, 0.0};
  std::array<BatteryState, 2> battery{};
  std::array<bool, 2> pilot_abort{false, false};
  // Formation.
  std::array<PassivityVehicleState, 2> pv{};
  std::vector<Vec3> z_d;
  std::array<std::vector<Vec3>, 2> z, z_dot;  // each vehicle's view of the one edge
  MissionSetpoint mission;
  double t_mission = 0.0;  // s, coordinator tick of `mission`
  // Coordinator.
  SupervisorState sup;
  SupervisorOutput sup_out;
  TrackingState gen;
  AlongTrackPlan plan;
  AlongTrackState along;
  double v_along = 0.0, a_along = 0.0;  // along-track command outside the profile
  double x_hold = 0.0;                  // m, along-track hold target
  double x_ref = 0.0;                   // m, along-track reference position (logged)
  bool catch_flag = false, miss_flag = false;
  FailsafeState failsafe;
  bool released = false;
  AbortCommand abort_cmd;
  std::vector<unsigned char> fault_fired;
  // Catch geometry of the previous step.
  NetRectangle net_prev;
  Vec3 fw_prev = Vec3::Zero();
  RecoveryOutcome out;
  std::array<RecoveryEvent, kMaxRecoveryEvents> events{};
  int n_events = 0;
};

class RecoverySim {
 public:
  const VehicleAgent& agent(int k) const { return agents_[static_cast<std::size_t>(k)]; }
  // Throws std::invalid_argument on an invalid sensor or network configuration.
  RecoverySim(const RecoverySimModel& model, std::uint64_t seed);

  std::optional<std::string> step();
  bool done() const { return state_.tick >= div_.total_steps; }
  bool log_due() const { return state_.tick % div_.log_every == 0; }
  long total_steps() const { return div_.total_steps; }
  const RecoverySimModel& model() const { return model_; }
  const RecoverySimState& state() const { return state_; }
  const MbWorkspace& workspace() const { return ws_; }

  std::vector<std::string> columns() const;
  void log_row(double* row);

  // Applied loads at state x and time t (thrust, drag, ground, snag, catch spring).
  void loads(double t, const MbVector& x, MbLoads& out) const;
  void derivative(double t, const MbVector& x, MbVector& dx);

  // The net as a rectangle at state x, and the fixed-wing's position/velocity now.
  NetRectangle net_rectangle(const MbVector& x) const;
  Vec3 fw_position() const;
  Vec3 fw_velocity() const;
  // Spring-damper force on the fixed-wing from the net (zero before the catch), at x.
  Vec3 catch_force(const MbVector& x) const;

 private:
  void sense(double dt);
  void control();
  void coordinate(double dtc, bool full);
  void inject_faults();
  void detect_crossing();
  void add_event(const char* kind, const char* what, double value = 0.0);
  RecoverySimModel model_;
  SchedulerDividers div_;
  long coord_every_ = 1;
  Vec3 offset_ = Vec3::Zero();  // p_offset: multirotor centroid -> net centre ({n})
  RecoverySimState state_;
  MbWorkspace ws_;
  MbLoads loads_;
  MbVector dx_;
  RkBuffers<MbVector> buf_;
  std::array<VehicleAgent, 2> agents_;
  GnssReceiver fw_nav_gnss_, fw_rtk_gnss_;
  Network net_;
  std::array<Inbox, 2> inbox_;
};

}  // namespace slung
