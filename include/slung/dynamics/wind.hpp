// Wind field: constant mean + 1-cosine discrete gusts + Dryden turbulence (MIL-F-8785C form).
// Velocities in m/s, {n} NED, uniform in space (the vehicles are metres apart, the turbulence
// length scales tens of metres). Deterministic for a given seed.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

namespace slung {

struct GustParams {
  double start = 0.0;                                   // s
  double duration = 1.0;                                // s
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // peak velocity (m/s)
};

struct DrydenParams {
  bool enabled = false;
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();         // intensity per axis (m/s)
  Eigen::Vector3d length = Eigen::Vector3d(200, 200, 50);  // scale lengths L_u, L_v, L_w (m)
  double airspeed = 5.0;  // speed at which the frozen field is carried past the vehicle (m/s)
};

struct WindParams {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<GustParams> gusts;
  DrydenParams dryden;
};

// Filter states of the turbulence: one first-order (u) and two second-order (v, w) filters.
struct WindState {
  double xu = 0.0;
  Eigen::Vector2d xv = Eigen::Vector2d::Zero();
  Eigen::Vector2d xw = Eigen::Vector2d::Zero();
  Eigen::Vector3d turbulence = Eigen::Vector3d::Zero();
  std::mt19937_64 rng;
};

// Seeds the generator and draws the initial turbulence from the stationary distribution.
void wind_init(const WindParams& w, WindState& s, std::uint64_t seed);

// Advances the turbulence filters by dt (s).
void wind_advance(const WindParams& w, WindState& s, double dt);

// (1 - cos) gust profile sum at time t (s).
Eigen::Vector3d gust_velocity(const WindParams& w, double t);

// Mean + gusts + current turbulence.
inline Eigen::Vector3d wind_velocity(const WindParams& w, const WindState& s, double t) {
  return w.mean + gust_velocity(w, t) + s.turbulence;
}

}  // namespace slung
