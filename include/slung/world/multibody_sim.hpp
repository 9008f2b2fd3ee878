// Multibody world: multirotors (6-dof rigid bodies with their autopilots) and one load (point
// mass or rigid body) joined by rigid or elastic cables, on the Udwadia-Kalaba engine; wind and
// drag; perfect sensors (cable force at each multirotor's load cell); simple controllers.
// step() does not allocate.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slung/control/kinematic.hpp"
#include "slung/control/passivity.hpp"
#include "slung/control/path_following.hpp"
#include "slung/dynamics/multibody.hpp"
#include "slung/dynamics/wind.hpp"
#include "slung/platform/links.hpp"
#include "slung/agent/vehicle_agent.hpp"
#include "slung/sim/integrators.hpp"
#include "slung/sim/scheduler.hpp"

namespace slung {

struct MbUav {
  int body = 0;
  MultirotorParams params;  // mass and inertia mirror the body; drag, thrust limits
  AutopilotParams autopilot;
  double angular_damping = 0.0;         // rotor/aero damping torque -c omega (N m s/rad), {b}
  Vec3 force = Vec3::Zero();            // command for controller kNone (N, {n}) ...
  Vec3 force_amplitude = Vec3::Zero();  // ... plus amplitude sin(2 pi f t) (N)
  double force_frequency = 0.0;         // f (Hz)
};

// The loads of one multirotor at state x: rotor force (the ideal force, or the autopilot's
// thrust along its body axis plus its attitude torque), drag in the wind W, rotor damping.
// Added to out (shared by the multibody and net-recovery worlds).
void add_multirotor_loads(const MultibodyModel& m, const MbVector& x, const MbUav& u,
                          const Vec3& F_cmd, const AutopilotSetpoint& sp, const Vec3& W,
                          MbLoads& out);

// Cable force on `body` ({n}, N) from the last dynamics evaluation in ws:
// scale_tension x tensions + scale_impulse x snap impulses (a load cell integrates both).
Vec3 cable_force_on(const MultibodyModel& m, const MbWorkspace& ws, int body, double scale_tension,
                    double scale_impulse);

enum class MbControllerKind {
  kNone,              // each multirotor applies its scripted force (constant + sine)
  kCancelConstraint,  // Section 4.4.3: F = -(measured cable force) - m g, holds translation
  kPassivity,         // Chapter 7 formation control, Design 1 or 2 (passivity.design)
  kKinematic,         // Chapter 5 distributed kinematic control from wire angles and tension
  kPathFollowing,     // Chapter 6 coordinated path following over a communication graph
};

struct MbInitialBody {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), omega = Vec3::Zero();
  Quat q = Quat::Identity();
};

struct MultibodySimModel {
  MultibodyModel mb;
  std::vector<MbUav> uavs;  // uav k+1 is uavs[k]
  int load = -1;            // body index of the load
  DragParams load_drag;
  WindParams wind;
  SimRates rates;
  IntegratorKind integrator = IntegratorKind::kRk4;
  Rk45Options rk45;
  MbControllerKind controller = MbControllerKind::kNone;
  std::vector<MbInitialBody> initial;  // per body; velocities projected onto taut cables
  std::vector<bool> initially_slack;   // per cable
  PassivityParams passivity;           // for kPassivity; graph vertices are uav indices
  KinematicParams kinematic;           // for kKinematic; vehicle k hangs on cable k
  PathFollowingParams path_following;  // for kPathFollowing; graph vertices are uav indices
  // The on-board platform: each vehicle's sensors and navigation (default perfect), and the
  // radio network between the vehicles (node k = uav k+1; default instant).
  std::vector<VehicleSensorParams> sensors;
  NetworkParams links = NetworkParams::instant(1);
};

struct MultibodySimState {
  double t = 0.0;
  long tick = 0;
  MbVector x;
  ActiveSet active;
  WindState wind;
  std::vector<AutopilotSetpoint> setpoint;
  std::vector<Vec3> F_cmd;
  std::vector<Vec3> cable_force_meas;  // load-cell reading at each multirotor (N, {n})
  std::vector<Vec3> cable_force_int;   // its integral since the last sample (N s)
  double cable_int_time = 0.0;         // s integrated
  double rk45_h = 1e-3;
  Rk45Stats rk45_stats;
  long snaps = 0;  // cables that snapped taut
  // Chapter 7 controllers: per-vehicle states, the mission velocity, link measurements.
  std::vector<PassivityVehicleState> pv;
  MissionState mission;
  std::vector<Vec3> z_d;  // desired link vectors
  // Chapter 5 controllers: per-vehicle states and the IMU acceleration samples.
  std::vector<KinematicVehicleState> kv;
  std::vector<Vec3> acc_meas;
  // Chapter 6 controllers: per-vehicle states; what each vehicle broadcast (gamma, gamma') at
  // the start of the control period, and the copies its neighbours received.
  std::vector<PathFollowingState> pf;
  std::vector<double> pf_gamma, pf_gamma_dot;
  std::vector<std::vector<double>> pf_nb_gamma, pf_nb_gamma_dot;
  // Agents (sensors + navigation) and the radio: what each vehicle last heard from each other
  // vehicle (row u, column j: flat index u n + j), and its own view of the graph edges.
  std::vector<VehicleAgent> agents;
  Network net;
  std::vector<Inbox> inbox;
  std::vector<Vec3> heard_p, heard_v;
  std::vector<double> heard_gamma, heard_gamma_dot, heard_t;
  std::vector<std::vector<Vec3>> z_view, z_dot_view;
};

class MultibodySim {
 public:
  MultibodySim(const MultibodySimModel& model, std::uint64_t seed);

  std::optional<std::string> step();
  bool done() const { return state_.tick >= div_.total_steps; }
  bool log_due() const { return state_.tick % div_.log_every == 0; }
  long total_steps() const { return div_.total_steps; }
  const MultibodySimModel& model() const { return model_; }
  const MultibodySimState& state() const { return state_; }
  MultibodySimState& mutable_state() { return state_; }
  const MbWorkspace& workspace() const { return ws_; }

  std::vector<std::string> columns() const;
  // Fills one log row at the current state (evaluates the dynamics once; no allocation).
  void log_row(double* row);

  // Applied loads (thrust, drag, autopilot torque) at state x and time t.
  void loads(double t, const MbVector& x, MbLoads& out) const;
  void derivative(double t, const MbVector& x, MbVector& dx);

 private:
  void sense_and_control();
  // Empties each vehicle's inbox into what it has heard (messages due by now).
  void receive();
  MultibodySimModel model_;
  std::vector<std::vector<int>> neighbours_;  // communication graph of the Chapter 6 controller
  SchedulerDividers div_;
  MultibodySimState state_;
  MbWorkspace ws_;
  MbLoads loads_;
  MbVector dx_;
  RkBuffers<MbVector> buf_;
};

}  // namespace slung
