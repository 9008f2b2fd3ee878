// One vehicle's on-board software (thesis Ch. 2: the DUNE tasks on each multirotor's companion
// computer): its sensors and navigation (VehicleSensors) and its Controller. The world drives it
// through the scheduler (sim/simulation.hpp) only:
//   sense(truth)      every physics tick its sensors are due (PlatformTruth in)
//   receive(message)  each message the radio or the team bus delivers
//   publish / update  at its control ticks (ControlOutput out: setpoint, messages, events)
// Nothing else crosses. No allocation after init.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slung/agent/controller.hpp"
#include "slung/agent/vehicle_sensors.hpp"

namespace slung {

class Agent {
 public:
  void init(const VehicleSensorParams& sensors, double dt, std::uint64_t seed,
            const VehicleContext& ctx, std::unique_ptr<Controller> controller);

  bool sense_due(bool sensor_tick) const { return sensors_.due(sensor_tick); }
  void sense(double t, const PlatformTruth& truth, bool sensor_tick);
  void receive(const Message& msg) { controller_->receive(msg); }
  void publish(double t, double dt, ControlOutput& out);
  void update(double t, double dt, ControlOutput& out);
  Setpoint initial_setpoint() const { return controller_->initial_setpoint(); }

  // Log columns of the agent: its navigation estimate (uavK.nav.p, .v, .fix), then the
  // controller's signals.
  void signal_names(std::vector<std::string>& names) const;
  int signal_count() const { return n_signals_; }
  void signals(double t, double* out) const;

  const VehicleMeasurement& measurement() const { return sensors_.measurement(); }
  const VehicleSensors& sensors() const { return sensors_; }
  const Controller& controller() const { return *controller_; }
  const VehicleContext& context() const { return ctx_; }

 private:
  VehicleSensors sensors_;
  std::unique_ptr<Controller> controller_;
  VehicleContext ctx_;
  int n_signals_ = 0;
};

}  // namespace slung
