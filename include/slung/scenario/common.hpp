// Section readers shared by the scenario families (scenario.cpp, recovery_scenario.cpp).
#pragma once

#include <cstdint>
#include <string>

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
// Fails at `key` unless period is a whole multiple of dt.
void check_period(Section& s, const std::string& key, double period, double dt);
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
