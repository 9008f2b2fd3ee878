// Scenario keys of the on-board platform (docs/scenarios.md, "Sensors, navigation and links"):
// per-vehicle sensors and navigation, and the radio network between the vehicles.
#pragma once

#include "slung/agent/vehicle_sensors.hpp"
#include "slung/platform/links.hpp"
#include "slung/scenario/reader.hpp"

namespace slung::scenario {

// Reads profile, gnss, imu, telemetry, load_cell and nav keys of `s` into p (values already in
// p are the defaults, so a vehicle's section refines the scenario-wide one). dt: physics step.
// with_gnss = false: the family configures the receivers elsewhere (model: recovery).
void read_vehicle_sensors(Section& s, VehicleSensorParams& p, double dt, bool with_gnss = true);

// The `links` section for n vehicles: `type: instant` (default) or `radio` with latency, TDMA
// slot, loss and outages.
NetworkParams read_links(Section s, int n);

}  // namespace slung::scenario
