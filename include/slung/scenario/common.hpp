// Section readers shared by the scenario families (scenario.cpp, recovery_scenario.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slung/scenario/controllers.hpp"
#include "slung/scenario/reader.hpp"
#include "slung/scenario/scenario.hpp"

namespace slung::scenario {

struct SimSettings {
  SimRates& rates;
  IntegratorKind& integrator;
  Rk45Options& rk45;
};

void read_drag(Section s, DragParams& d);
void read_wind(Section s, WindParams& w);
// sim.* (duration, dt, integrator, rtol/atol, seed with the --seed override).
void read_rates(Section& root, SimSettings m, std::uint64_t& seed, long long seed_override);
void read_multirotor(Section& uav, MultirotorParams& mr, AutopilotParams& ap_out);
// Fails at `key` unless period is a whole multiple of base, the value of base_path (sim.dt, or
// controller.period); when key is a default and the user set base_path, fails there, saying so.
void check_period(Section& s, const std::string& key, double period, double base,
                  const std::string& base_path = "sim.dt");
// The message for a default period (at path, value period) that the user's base
// does not divide: "0.05 s is longer than the default sensors.imu.period = 0.01 s; set ...".
std::string default_period_conflict(const std::string& path, double period, double base);

// Samples a delay line may hold (sensor latencies, navigation history, swing damping).
inline constexpr double kMaxBufferSamples = 1e6;

// Formation targets closer than this (m) are one point: two vehicles cannot hold it.
inline constexpr double kMinSeparation = 0.5;
// Two wires (from the load) closer in direction than this (deg) coincide.
inline constexpr double kMinWireAngleDeg = 1.0;

// Lift at validation: a vehicle's thrust_max must carry its own weight and its share of what it
// carries with a margin, thrust_max >= kLiftMargin (m_uav + sum m_i / n_i) g.
inline constexpr double kLiftMargin = 1.2;
struct LiftMass {
  std::string path;  // its key ("uav.mass", "load.mass")
  std::string what;  // "uav", "load", "net", ...
  double kg = 0;
  int shared_by = 0;  // vehicles sharing it (0: the vehicle's own mass)
};
// Fails at thrust_path when the user wrote it, else at the mass that makes the default too weak
// (one set with --set first, else the heaviest share).
void check_lift(const Section& s, const std::string& thrust_path, double thrust_max, double g,
                const std::vector<LiftMass>& masses);
// sensors.* with the on-board sensor keys (platform_scenario.hpp).
void read_sensors_and_log(Section& root, SimRates& r, VehicleSensorParams& vs,
                          bool with_gnss = true);
void read_log(Section& root, SimRates& r);
MbInitialBody read_initial(Section s, const Eigen::Vector3d& p_def);

// model: recovery (recovery_scenario.cpp), and its team's controller type (net_recovery).
void read_recovery(Section& root, Scenario& sc, long long seed_override);
ControllerType net_recovery_controller_type();

// controller.period (a whole multiple of sim.dt) into r.control_period.
void read_control_period(Section& ctl, SimRates& r);

}  // namespace slung::scenario
