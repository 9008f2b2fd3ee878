// A vehicle's controller written in Python (slung.Simulation.set_controller): an object with
// update(t, measurement, inbox) -> setpoint, run through the same Controller interface as the C++
// controllers, at the scenario's control rate. Optional: start(context) once when the vehicle's
// software is loaded. The GIL is taken for each call (the step loop runs without it). A Python
// exception stops the run (io::StopRequest) with its traceback; until then the autopilot keeps
// the last setpoint.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "slung/agent/controller.hpp"
#include "slung/io/session.hpp"

namespace slung::py {

namespace pyb = pybind11;

// A setpoint from Python: a slung.Setpoint, a length-3 force (N, {n}), or a dict with "force"
// (and "yaw", "hold_yaw", "release") or "attitude" [w, x, y, z] + "thrust". Throws
// std::invalid_argument (Python ValueError) naming what was expected.
Setpoint setpoint_from_python(pyb::handle h, const Setpoint& last);

class PyController final : public Controller {
 public:
  PyController(const VehicleContext& ctx, pyb::object obj, std::shared_ptr<io::StopRequest> stop);
  ~PyController() override;
  void receive(const Message& msg) override;
  void update(const ControlInput& in, ControlOutput& out) override;
  Setpoint initial_setpoint() const override { return last_; }
  // Calls that were made (to report the cost of one call).
  long calls() const { return calls_; }

 private:
  pyb::object obj_;
  std::shared_ptr<io::StopRequest> stop_;
  std::vector<Message> inbox_;
  Setpoint last_;
  long calls_ = 0;
};

// The context a Python controller's start() gets.
pyb::dict context_to_python(const VehicleContext& ctx);

}  // namespace slung::py
