// Per-vehicle navigation, the estimator proposed as future work in thesis Chapter 9: RTK GNSS
// arrives ~200 ms late at 10 Hz (Section 8.4.6), which limits the control bandwidth; fusing it
// with the IMU compensates the delay and raises the output rate.
//
// Modes:
//  - kRaw:   the latest GNSS sample as is (position and velocity at its t_meas, i.e. late).
//  - kExtrapolate: the latest GNSS sample carried forward to now with its own velocity,
//            p + (t - t_meas) v: the 2016 on-board code's handling of the RTK latency.
//  - kFused: a linear Kalman filter on x = [p {n} (m), v {n} (m/s), b_a {b} (m/s^2)],
//            propagated at the IMU rate with the specific force rotated by a given attitude
//            (telemetry or truth) plus gravity, and corrected by the delayed GNSS samples:
//            the filter keeps a ring buffer of past states, covariances and IMU inputs, rolls
//            back to t_meas, applies the update and replays the stored inputs to now.
//            The measurement noise is chosen from the sample's fix type, so it falls back to
//            the code-GPS solution (inflated noise) when RTK is lost.
// Frames: {n} NED (gravity +g along z^n), {b} body, R = R_nb. Units SI. Nothing allocates
// after init().
#pragma once

#include <cstdint>
#include <string>

#include "slung/math/rotation.hpp"
#include "slung/platform/ring_buffer.hpp"
#include "slung/platform/sensors.hpp"

namespace slung {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

enum class NavMode : std::uint8_t { kRaw, kFused, kExtrapolate };

struct NavParams {
  NavMode mode = NavMode::kFused;
  double history = 0.5;      // s of past filter states kept; must exceed the GNSS latency
  double imu_period = 0.01;  // s; the (smallest) IMU period fed, sizes the history buffer
  double g = 9.81;           // m/s^2
  // Process noise: accelerometer white noise per sample plus unmodelled acceleration (attitude
  // error of the rotation, vibration), both as a per-step acceleration std (m/s^2).
  double accel_sigma = 0.05;
  double accel_extra = 0.1;
  bool estimate_bias = true;     // false: b_a is held at zero
  double accel_bias_rw = 0.002;  // m/s^2/sqrt(s)
  // Initial standard deviations.
  double p0_sigma = 1.0, v0_sigma = 0.5, b0_sigma = 0.1;
  // Assumed GNSS noise per axis by fix type. Code GPS: its bias is correlated over tens of
  // seconds but is treated as white with the total std (bias and white part together).
  double sigma_p_fix = 0.02, sigma_p_float = 0.2;
  Vec3 sigma_p_code = Vec3(1.6, 1.6, 3.05);
  double sigma_v_rtk = 0.03, sigma_v_code = 0.1;
  bool use_velocity = true;  // also fuse the GNSS velocity
};

// Empty when valid: history > 0, imu_period > 0, every sigma >= 0 (measurement sigmas > 0).
std::string validate(const NavParams& p);

struct NavEstimate {
  double t = 0.0;                  // time the estimate refers to (s)
  Vec3 p = Vec3::Zero();           // {n} (m)
  Vec3 v = Vec3::Zero();           // {n} (m/s)
  Vec3 accel_bias = Vec3::Zero();  // {b} (m/s^2), fused mode only
  GnssFix fix = GnssFix::kLost;    // fix type of the latest GNSS sample
  bool valid = false;              // false until the first input (IMU for fused, GNSS for raw)
};

class Navigation {
 public:
  // Allocates the history; p0, v0 the initial guess. Throws std::invalid_argument with
  // validate()'s message.
  void init(const NavParams& p, const Vec3& p0, const Vec3& v0);

  // Feeds an IMU sample taken at t (s): specific force f_b {b} (m/s^2) with the attitude R_nb
  // at that time. Propagates the filter from the previous IMU time (trapezoidal in the
  // acceleration). Samples must come in increasing t. No-op in raw mode.
  void imu(double t, const Vec3& f_b, const Mat3& R);

  // Feeds a GNSS sample when it arrives (any time after its t_meas). Fused: rolls back to the
  // newest stored state with time <= t_meas, updates, replays to the newest IMU time; samples
  // older than the history are ignored (counted in stale()).
  void gnss(const GnssSample& s);

  // Estimate at time t (the control tick): fused extrapolates from the newest IMU time with
  // the last acceleration; raw returns the latest GNSS sample (estimate.t is its t_meas).
  NavEstimate estimate(double t) const;

  // Covariance of the newest filter state (fused).
  const Mat9& covariance() const;
  const NavParams& params() const { return p_; }
  long updates() const { return updates_; }
  long stale() const { return stale_; }

 private:
  struct Entry {
    double t = 0.0;
    Vec9 x = Vec9::Zero();
    Mat9 P = Mat9::Identity();
    Vec3 f = Vec3::Zero();      // IMU specific force at t
    Mat3 R = Mat3::Identity();  // attitude at t
  };
  // x, P of `to` from `from` over to.t - from.t with the inputs stored in both.
  void propagate(const Entry& from, Entry& to) const;
  void correct(Entry& e, const GnssSample& s) const;

  NavParams p_;
  RingBuffer<Entry> hist_;
  Vec9 x0_ = Vec9::Zero();
  Mat9 P0_ = Mat9::Identity();
  GnssSample last_gnss_;
  bool have_gnss_ = false;
  long updates_ = 0, stale_ = 0;
};

}  // namespace slung
