// Wind field: constant mean + 1-cosine discrete gusts + Dryden turbulence (MIL-F-8785C form).
// Velocities in m/s, {n} NED, uniform in space (the vehicles are metres apart, the turbulence
// length scales tens of metres). Deterministic for a given seed.
#pragma once

#include <Eigen/Core>
#include <array>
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

// Seeded discrete gusts: 1-cosine gusts at Poisson times (`rate` per second within [start,
// until)), each with a duration uniform in [duration_min, duration_max] and a peak uniform in
// [-amplitude, amplitude] per axis. Drawn once at wind_init from their own generator, so they
// leave the turbulence's random sequence as it was. At most kMaxRandomGusts.
struct RandomGustParams {
  double rate = 0.0;                                    // 1/s; 0 = none
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // m/s, largest peak per axis
  double duration_min = 1.0, duration_max = 3.0;        // s
  double start = 0.0, until = 600.0;                    // s
};
inline constexpr int kMaxRandomGusts = 64;

struct WindParams {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<GustParams> gusts;
  RandomGustParams random_gusts;
  DrydenParams dryden;
};

// Filter states of the turbulence: one first-order (u) and two second-order (v, w) filters.
struct WindState {
  double xu = 0.0;
  Eigen::Vector2d xv = Eigen::Vector2d::Zero();
  Eigen::Vector2d xw = Eigen::Vector2d::Zero();
  Eigen::Vector3d turbulence = Eigen::Vector3d::Zero();
  std::mt19937_64 rng;
  std::array<GustParams, kMaxRandomGusts> random_gusts{};  // drawn at wind_init
  int n_random_gusts = 0;
};

// Seeds the generator and draws the initial turbulence from the stationary distribution.
void wind_init(const WindParams& w, WindState& s, std::uint64_t seed);

// Advances the turbulence filters by dt (s).
void wind_advance(const WindParams& w, WindState& s, double dt);

// (1 - cos) gust profile sum at time t (s).
Eigen::Vector3d gust_velocity(const WindParams& w, double t);

// The seeded gusts' sum at time t (s).
Eigen::Vector3d random_gust_velocity(const WindState& s, double t);
// Mean + gusts + seeded gusts + current turbulence.
inline Eigen::Vector3d wind_velocity(const WindParams& w, const WindState& s, double t) {
  if (s.n_random_gusts == 0) return w.mean + gust_velocity(w, t) + s.turbulence;
  return w.mean + gust_velocity(w, t) + random_gust_velocity(s, t) + s.turbulence;
}

}  // namespace slung
