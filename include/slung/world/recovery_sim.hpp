// Net-recovery world of Chapter 8 (Sections 8.2-8.5), the plant: two multirotors (6-dof rigid
// bodies with their autopilots) carry a 5 x 3 m net (a rigid plate with rods) on two rigid
// cables to its top corners, on the Udwadia-Kalaba engine; a fixed-wing (its own point-mass
// model and L1 pattern autopilot, flying on a wandering code-GPS estimate) flies the rectangular
// pattern and broadcasts its RTK state; wind, ground, the multirotors' load cells and batteries,
// the radio network, scripted faults (Section 8.4.6), and the catch: detect_net_crossing between
// consecutive physics steps; on a catch the fixed-wing becomes a point body hooked onto the
// mesh at the crossing point and held by four tension-only nylon mesh legs to the net's corners
// (NetMeshParams; or the earlier lumped spring-damper), with the equal and opposite forces (and
// their torque) on the net. A setpoint with `release` drops the net.
//
// The multirotors' on-board software (coordinator, supervisor, failsafes, formation) is the
// net_recovery controller (control/net_recovery_controller.hpp) in each vehicle's agent, stepped
// with the plant by the scheduler (sim/simulation.hpp): RecoverySim.
//
// Frames {n} NED (ground at z = ground_z), runway frame {p} (virtual_runway.hpp); SI units.
// No I/O; step() does not allocate.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slung/control/failsafe.hpp"
#include "slung/control/supervisor.hpp"
#include "slung/dynamics/fixed_wing.hpp"
#include "slung/dynamics/multibody.hpp"
#include "slung/dynamics/net_catch.hpp"
#include "slung/dynamics/wind.hpp"
#include "slung/platform/links.hpp"
#include "slung/platform/sensors.hpp"
#include "slung/sim/integrators.hpp"
#include "slung/sim/scheduler.hpp"
#include "slung/sim/simulation.hpp"
#include "slung/world/multibody_sim.hpp"

namespace slung {

enum class RecoveryFaultKind { kPilot, kBattery, kOverweight, kLink, kRtk };
// "pilot", "battery", "overweight", "link", "rtk" (the AbortReason each one should trigger).
const char* recovery_fault_name(RecoveryFaultKind k);

// An injected fault. pilot: the abort button of `vehicle` at t. battery: the battery of
// `vehicle` drops to `soc` at t (a failing cell). overweight: a snag pulls the net with `force`
// ({n}, N) during [t, t + duration). link: every link into `vehicle` (all links if vehicle < 0)
// is down during [t, t + duration), or, with `pair` (two radio nodes), only the two links
// between them (the reader turns it into Network outages). rtk: the RTK
// receiver of `vehicle` loses lock during [t, t + duration) (reader: a GNSS fix interval; the
// receiver bridges with code GPS).
struct RecoveryFault {
  RecoveryFaultKind kind = RecoveryFaultKind::kPilot;
  double t = 0.0;                   // s, injection time
  int vehicle = 0;                  // 0-based multirotor index; -1: both / all
  double duration = 1e9;            // s
  double soc = 0.1;                 // battery: state of charge after the fault
  Vec3 force = Vec3(0, 0, 30.0);    // overweight: N, {n}
  std::array<int, 2> pair{-1, -1};  // link: the two radio nodes cut (-1: by `vehicle`)
};

// The catch's force law (catch.model).
enum class CatchModel { kMesh, kSpring };

// The net's mesh as built (Section 8.4.3): nylon threads "at the thickness of a regular
// fishing-line", < 40 g for 5 x 3 m. Once the hooks latch at the crossing point, four mesh legs
// run from the hook point to the frame's corners (the load path of a point load on a net held
// at its corners by rods); each leg is `threads` threads in parallel, tension-only, elastic
// (Kelvin-Voigt: stiffness E A n / L0, viscous damping at `damping_ratio` of the fixed-wing's
// mass on that stiffness), with rest length L0 = (1 + slack) x the in-plane distance from the
// hook point to the corner (at least `min_leg`, one mesh cell).
struct NetMeshParams {
  double thread_diameter = 0.3e-3;  // m (regular fishing line)
  double thread_modulus = 2.5e9;    // Pa (nylon 6 monofilament, Young's modulus)
  double threads = 4.0;             // threads per leg at the hooks
  double damping_ratio = 0.05;      // per leg (nylon's loss factor ~0.1)
  double slack = 0.0;               // fraction of L0: 0 = the rods stretch the mesh out
  double min_leg = 0.06;            // m (one mesh cell)
  double bottom_rod_mass = 0.28;    // kg: the bottom rod, free in the mesh
  // E A n (N): the leg's axial stiffness times its length.
  double leg_ea() const {
    return thread_modulus * threads * 0.25 * 3.14159265358979323846 * thread_diameter *
           thread_diameter;
  }
};

// Corner j of the net's frame in {net} (x normal, y along the rods, z down), m: j = 0, 1 the top
// rod's ends (-y, +y), where the cables hold it; j = 2, 3 the bottom rod's.
inline Vec3 net_corner(double width, double height, int j) {
  return Vec3(0.0, (j % 2 == 0 ? -0.5 : 0.5) * width, (j < 2 ? -0.5 : 0.5) * height);
}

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

  // The runway (for the truth logged in its frame) and the impact gate of the logged truth
  // time to impact; the vehicles' own copies are in the controller.
  VirtualRunway runway;
  ImpactGate gate;
  double crossing_gate = 30.0;  // m, plane crossings farther from the net centre are ignored
  // The net's weak point (Section 8.5: "a structural weak point in the net caused only the wing
  // to make contact"): the mesh has rods at its top and bottom only, so a fixed-wing whose nose
  // crosses within this distance (m) of a free side edge meets only loose mesh with its wing;
  // its nose hooks do not latch and it flies on (a miss). 0 = every crossing inside latches.
  double catch_edge_margin = 0.0;
  // The team coordinator's along-track speed limit (m/s) and period (s), for the metrics that
  // check its reference (ref.along never steps, |ref.v| along the runway within v_max).
  double along_v_max = 8.0;
  double coordinator_dt = 0.1;

  // The multirotors' controller (controller.type, default net_recovery).
  std::shared_ptr<const ControllerSpec> controller;

  // Platform.
  std::array<GnssParams, 2> uav_gnss;
  // Each multirotor's agent (agent/agent.hpp): IMU, telemetry, navigation (fused by default) on
  // top of its receiver uav_gnss[k]; the load cells are the sim's mean cable force.
  VehicleSensorParams uav_sensors;
  NetworkParams network;  // nodes 0: fw, 1: uav1, 2: uav2
  BatteryParams battery;
  std::array<double, 2> battery_soc0{1.0, 1.0};

  // Catch and ground. The catch as built (Section 8.4.3, catch.model mesh): the hooks latch onto
  // the nylon mesh at the crossing point, and the mesh carries the fixed-wing to the corners of
  // the net's frame (the top rod's ends on the cables, the bottom rod's ends), which the rods
  // hold apart. catch.model spring: the earlier lumped 3-D spring-damper from the crossing point.
  CatchModel catch_model = CatchModel::kMesh;
  NetMeshParams mesh;
  double catch_stiffness = 25.0;  // N/m (spring)
  double catch_damping = 5.0;     // N s/m (spring)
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
  Vec2 last_miss_hit = Vec2::Zero();    // m, the last miss's crossing in net coordinates (y, z)
  int weak_point_misses = 0;            // crossings inside the net at its free side edge
  double max_stretch = 0.0;  // m, largest displacement from the hook point (the net's give)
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
  std::array<Vec3, 2> F_cmd{};  // the force each autopilot was asked for (N, {n})
  MbLoadCells cells;            // load cell at each multirotor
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
  // The multirotors' hardware: batteries, the safety pilots' abort switches.
  std::array<BatteryState, 2> battery{};
  std::array<bool, 2> pilot_abort{false, false};
  bool released = false;  // the net was dropped
  std::vector<unsigned char> fault_fired;
  // Catch geometry of the previous step.
  NetRectangle net_prev;
  Vec3 fw_prev = Vec3::Zero();
  RecoveryOutcome out;
  std::array<RecoveryEvent, kMaxRecoveryEvents> events{};
  int n_events = 0;
};

// The plant side of the scheduler's Plant contract (sim/simulation.hpp).
class RecoveryPlant {
 public:
  using Model = RecoverySimModel;
  // Throws std::invalid_argument on an invalid sensor or network configuration.
  RecoveryPlant(const RecoverySimModel& model, std::uint64_t seed);

  const RecoverySimModel& model() const { return model_; }
  const RecoverySimState& state() const { return state_; }
  RecoverySimState& mutable_state() { return state_; }
  const MbWorkspace& workspace() const { return ws_; }
  // Applied loads at state x and time t (thrust, drag, ground, snag, catch spring).
  void loads(double t, const MbVector& x, MbLoads& out) const;
  void derivative(double t, const MbVector& x, MbVector& dx);
  // The net as a rectangle at state x, and the fixed-wing's position/velocity now.
  NetRectangle net_rectangle(const MbVector& x) const;
  Vec3 fw_position() const;
  Vec3 fw_velocity() const;
  // Force on the fixed-wing from the net (zero before the catch), at x, and (when asked) the
  // torque about the net's centre, {net}, of the equal and opposite forces on the net.
  Vec3 catch_force(const MbVector& x, Vec3* torque_net = nullptr) const;
  // The fixed-wing's displacement from its hook point on the net (m, zero before the catch).
  double catch_stretch(const MbVector& x) const;

  // Plant contract.
  int vehicles() const { return 2; }
  const ControllerSpec* controller_spec() const { return model_.controller.get(); }
  AgentSetup agent_setup(int k) const;
  std::size_t inbox_capacity() const { return 128; }
  double time() const { return state_.t; }
  long tick() const { return state_.tick; }
  double dt() const { return model_.rates.dt; }
  const SchedulerDividers& dividers() const { return div_; }
  bool radio_every_tick() const { return false; }  // the agents read their radio each control tick
  void apply_initial(int k, const Setpoint& sp);
  void start();
  void begin_tick();
  void truth(int k, PlatformTruth& x) const;
  void deliver(int k, Inbox& ib) { net_.deliver(state_.t, k + 1, ib); }
  void send(int, const Message& m) { net_.send(m, state_.t); }
  void apply(int k, const Setpoint& sp, double dt_control);
  void on_event(int k, const AgentEvent& e);
  void end_control();
  std::optional<std::string> advance();
  void columns(std::vector<std::string>& c) const;
  int log_row(double* row);
  void team_truth(TeamTruth& tt);

 private:
  void inject_faults();
  void detect_crossing();
  void release_net();
  void add_event(const char* kind, const char* what, double value = 0.0);
  RecoverySimModel model_;
  std::uint64_t seed_;
  SchedulerDividers div_;
  RecoverySimState state_;
  MbWorkspace ws_;
  MbLoads loads_;
  MbVector dx_;
  RkBuffers<MbVector> buf_;
  GnssReceiver fw_nav_gnss_, fw_rtk_gnss_;
  Network net_;
  std::array<Vec3, 2> truth_p_{};
};

// The net-recovery world with the two multirotors' agents.
using RecoverySim = Simulation<RecoveryPlant>;

}  // namespace slung
