// Multi-rate scheduler: the physics step dt and the controller, sensor and log periods are
// independent settings; each period must be an integer multiple of dt (checked at parse time).
#pragma once

#include <cmath>

namespace slung {

struct SimRates {
  double dt = 0.001;             // physics step (s)
  double duration = 40.0;        // simulated time (s)
  double control_period = 0.01;  // s
  double sensor_period = 0.01;   // s
  double log_period = 0.01;      // s
};

// Periods as whole numbers of physics steps.
struct SchedulerDividers {
  long total_steps = 0;
  long control_every = 1;
  long sensor_every = 1;
  long log_every = 1;
};

// Nearest whole number of steps; is_multiple() tells whether the period really is one.
inline long steps_of(double period, double dt) {
  return std::lround(period / dt);
}
inline bool is_multiple(double period, double dt) {
  const double n = period / dt;
  return std::lround(n) >= 1 && std::abs(n - static_cast<double>(std::lround(n))) < 1e-6;
}

inline SchedulerDividers make_dividers(const SimRates& r) {
  return {steps_of(r.duration, r.dt), steps_of(r.control_period, r.dt),
          steps_of(r.sensor_period, r.dt), steps_of(r.log_period, r.dt)};
}

}  // namespace slung
