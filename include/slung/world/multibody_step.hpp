// What the two multibody worlds (multibody_sim, recovery_sim) share: one physics step of the
// Udwadia-Kalaba engine, and the load cells at the multirotors' cable attachments.
#pragma once

#include <algorithm>
#include <vector>

#include "slung/dynamics/multibody.hpp"
#include "slung/sim/integrators.hpp"

namespace slung {

// Cable force on `body` ({n}, N) from the last dynamics evaluation in ws:
// scale_tension x tensions + scale_impulse x snap impulses (a load cell integrates both).
Vec3 cable_force_on(const MultibodyModel& m, const MbWorkspace& ws, int body, double scale_tension,
                    double scale_impulse);

// One step of dt from t: integrate (RK4, or RK45 with error control) the derivative f, normalise
// the rigid bodies' quaternions, and snap taut (impulse + projection) the slack cables that
// reached their length. Returns how many snapped. The active set is held over the step.
template <class F>
int mb_step(const MultibodyModel& m, MbWorkspace& ws, MbVector& x, ActiveSet& active, double t,
            double dt, IntegratorKind kind, const Rk45Options& opt, double& rk45_h,
            Rk45Stats& stats, RkBuffers<MbVector>& buf, F&& f) {
  if (kind == IntegratorKind::kRk4)
    rk4_step(f, t, x, dt, buf);
  else
    rk45_advance(f, t, x, dt, rk45_h, opt, stats, buf);
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies[b].kind == BodyKind::kRigid) x.segment<4>(m.x_off[b] + 6).normalize();
  // Slack cables that reached their length snap taut (impulse + projection).
  return mb_resolve_taut(m, ws, x, active);
}

// One physics step of a multibody world: the applied loads and the dynamics at the start of the
// step (which fixes the active set for the step), the load cells integrating those tensions,
// mb_step, and the impulses of the cables that snapped taut into the load cells. loads_fn(t, x,
// MbLoads&) fills the applied loads. Returns how many cables snapped.
template <class Cells, class L>
int mb_advance(const MultibodyModel& m, MbWorkspace& ws, MbLoads& loads, MbVector& dx,
               RkBuffers<MbVector>& buf, MbVector& x, ActiveSet& active, Cells& cells, double t,
               double dt, IntegratorKind kind, const Rk45Options& opt, double& rk45_h,
               Rk45Stats& stats, L&& loads_fn) {
  loads_fn(t, x, loads);
  mb_derivative(m, ws, x, loads, dx, active, true);
  cells.integrate(m, ws, dt);
  const auto f = [&](double tt, const MbVector& xx, MbVector& d) {
    loads_fn(tt, xx, loads);
    mb_derivative(m, ws, xx, loads, d, active, false);
  };
  const int snapped = mb_step(m, ws, x, active, t, dt, kind, opt, rk45_h, stats, buf, f);
  if (snapped > 0) cells.add_impulses(m, ws);
  return snapped;
}

// The load cell of each multirotor: the mean cable force over its sample period, impulses of
// cables snapping taut included (a load cell integrates them); the first sample is the
// instantaneous force.
struct MbLoadCells {
  std::vector<int> body;       // the multirotor body of each cell
  std::vector<Vec3> meas;      // last sample ({n}, N)
  std::vector<Vec3> integral;  // since the last sample (N s)
  double time = 0.0;           // s integrated

  void init(const std::vector<int>& bodies) {
    body = bodies;
    meas.assign(bodies.size(), Vec3::Zero());
    integral.assign(bodies.size(), Vec3::Zero());
    time = 0.0;
  }
  // On the sensor grid.
  void sample(const MultibodyModel& m, const MbWorkspace& ws) {
    for (std::size_t u = 0; u < body.size(); ++u) {
      Vec3 f = integral[u] / std::max(time, 1e-12);
      if (time == 0.0) f = cable_force_on(m, ws, body[u], 1.0, 0.0);
      meas[u] = f;
      integral[u].setZero();
    }
    time = 0.0;
  }
  // Tension over the step (rectangle rule at the step start), from the evaluation in ws.
  void integrate(const MultibodyModel& m, const MbWorkspace& ws, double dt) {
    for (std::size_t u = 0; u < body.size(); ++u)
      integral[u] += cable_force_on(m, ws, body[u], dt, 0.0);
    time += dt;
  }
  // The impulses of the cables that just snapped taut.
  void add_impulses(const MultibodyModel& m, const MbWorkspace& ws) {
    for (std::size_t u = 0; u < body.size(); ++u)
      integral[u] += cable_force_on(m, ws, body[u], 0.0, 1.0);
  }
};

}  // namespace slung
