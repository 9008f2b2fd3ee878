// On-board sensor models of the experimental platform, thesis Sections 2.6-2.7 and 8.4:
// RTK GNSS (10 Hz, ~200 ms late, fix / float / lost with code-GPS fallback), autopilot attitude
// telemetry (25 Hz over MAVLink, <= 30 ms late), IMU, gimbal encoders on the load wire, load
// cell, and a battery drawn down by thrust.
//
// Frames and units: {n} North-East-Down inertial, {b} body (x forward, z down), rotation
// R = R_nb maps {b} -> {n}; SI units (m, m/s, m/s^2, rad, rad/s, N, s, V, A, Ah).
//
// Time model. The simulation calls step(t, ...) on every tick of a fixed grid t = k dt, with dt
// fixed at init. Each sensor samples on its own period grid (t_meas = j period, a whole number
// of ticks; period 0 means every tick) from the true state passed at that tick, and the sample
// becomes available to step() exactly `latency` later (a whole number of ticks, possibly 0, in
// which case it is returned in the same call). The delay line is a ring buffer sized at init
// from latency / period; nothing allocates in step(). Every sample carries t_meas.
//
// Randomness: one std::mt19937_64 per sensor, seeded explicitly; every sample consumes the same
// number of draws whatever the configuration, so the same seed gives a bit-identical sequence.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "slung/math/rotation.hpp"
#include "slung/platform/ring_buffer.hpp"

namespace slung {

using Vec2 = Eigen::Vector2d;

// Everything the sensors of one vehicle may look at, at one tick.
struct PlatformTruth {
  Vec3 p = Vec3::Zero();        // position of the vehicle {n} (m)
  Vec3 v = Vec3::Zero();        // velocity {n} (m/s)
  Vec3 a = Vec3::Zero();        // kinematic acceleration p'' {n} (m/s^2), gravity not included
  Mat3 R = Mat3::Identity();    // attitude R_nb, {b} -> {n}
  Vec3 omega_b = Vec3::Zero();  // angular velocity of {b} in {b} (rad/s)
  Vec3 wire_n = Vec3::UnitZ();  // unit vector from the suspension point toward the load, {n}
  double tension = 0.0;         // wire tension at the load cell (N)
  // The rest of what the vehicle's hardware reads from the world (the worlds fill what they
  // model; the defaults stand for "not modelled").
  Vec3 cable_force = Vec3::Zero();  // load-cell force on the vehicle {n} (N), as the world's
                                    // load cell integrates it over its sample period
  Vec3 load_offset = Vec3::Zero();  // vehicle minus load position {n} (m): exact gimbal geometry
  Eigen::Vector2d load_angles = Eigen::Vector2d::Zero();  // single lift: phi_L, theta_L (3.29)
  Eigen::Vector2d load_rates = Eigen::Vector2d::Zero();   // their rates (rad/s)
  double battery_soc = 1.0, battery_v = 0.0;  // battery monitor: state of charge (0..1), V
  bool pilot_abort = false;                   // the safety pilot's abort switch (RC)
  int catches = 0, misses = 0;  // Ch. 8 net: catches / passes outside the net seen so far
};

// ---------------------------------------------------------------------------------------------
// Timing and the delay line shared by every sensor.

// Empty when period (0 = every tick) and latency (>= 0) are whole numbers of ticks of dt > 0;
// otherwise a message naming `what`.
std::string validate_timing(const char* what, double period, double latency, double dt);

// Sample grid + fixed-latency delay line of Samples (each Sample has a double t_meas).
template <class Sample>
class DelayedSampler {
 public:
  // Throws std::invalid_argument with validate_timing()'s message when the timing is invalid.
  void init(const char* what, double period, double latency, double dt);
  // True when t lies on the sample grid (and the grid point has not been sampled yet).
  bool due(double t);
  // Queues a sample taken now (tick of t); it becomes ready `latency` later.
  void push(double t, const Sample& s);
  // The newest sample whose delivery time has come, if any (older ready ones are discarded,
  // which only happens when ticks were skipped).
  bool pop(double t, Sample& out);
  long period_ticks() const { return period_; }
  long latency_ticks() const { return latency_; }
  double dt() const { return dt_; }

 private:
  struct Slot {
    long ready = 0;  // tick at which the sample is delivered
    Sample s{};
  };
  long tick(double t) const { return std::lround(t / dt_); }
  RingBuffer<Slot> queue_;
  double dt_ = 1.0;
  long period_ = 1, latency_ = 0, next_ = 0;
};

// ---------------------------------------------------------------------------------------------
// RTK GNSS receiver (Section 2.6, Section 8.4.6). Position and velocity of the antenna (taken
// at the vehicle origin) in {n}.

enum class GnssFix : std::uint8_t {
  kFix,    // RTK integer ambiguities resolved: centimetre noise
  kFloat,  // RTK float solution: decimetre noise
  kLost,   // RTK lost: the receiver outputs the code-GPS solution (metre-level, biased)
};

// Scripted fix state: within [start, end) the receiver is in `fix`; later entries win.
struct GnssFixInterval {
  double start = 0.0, end = 0.0;  // s
  GnssFix fix = GnssFix::kLost;
};

struct GnssParams {
  double period = 0.1;                         // s (10 Hz, Section 8.4.6)
  double latency = 0.2;                        // s (RTKLIB processing + transport, Section 8.4.6)
  double sigma_p_fix = 0.02;                   // white position noise per axis, RTK fix (m)
  double sigma_p_float = 0.2;                  // RTK float (m)
  double sigma_p_code = 0.5;                   // white part of code GPS (m)
  Vec3 code_bias_sigma = Vec3(1.5, 1.5, 3.0);  // stationary std of the code-GPS bias (m)
  double code_bias_tau = 30.0;                 // correlation time of the code-GPS bias (s)
  double sigma_v_rtk = 0.03;                   // velocity noise per axis with fix or float (m/s)
  double sigma_v_code = 0.1;                   // velocity noise per axis with code GPS (m/s)
  GnssFix default_fix = GnssFix::kFix;
  std::vector<GnssFixInterval> intervals;
  static GnssParams perfect();  // fix, no noise, no bias, no latency, every tick
};

struct GnssSample {
  double t_meas = 0.0;
  GnssFix fix = GnssFix::kFix;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

std::string validate(const GnssParams& p, double dt);
// The scripted fix type at time t.
GnssFix gnss_fix_at(const GnssParams& p, double t);

class GnssReceiver {
 public:
  void init(const GnssParams& p, double dt, std::uint64_t seed);
  // Returns true and fills `out` when a sample is delivered at t.
  bool step(double t, const PlatformTruth& x, GnssSample& out);
  const Vec3& code_bias() const { return bias_; }  // current code-GPS bias (m), for tests

 private:
  GnssParams p_;
  DelayedSampler<GnssSample> line_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  Vec3 bias_ = Vec3::Zero();
  double phi_ = 0.0, bias_step_ = 0.0;  // Gauss-Markov discretisation over one period
};

// ---------------------------------------------------------------------------------------------
// Autopilot telemetry (Section 8.4.6): zyx Euler angles and velocity {n} at 25 Hz.

struct TelemetryParams {
  double period = 0.04;       // s (25 Hz)
  double latency = 0.02;      // s (measured max 30 ms)
  double sigma_att = 0.0087;  // per Euler angle (rad), ~0.5 deg
  double sigma_v = 0.1;       // per axis (m/s)
  static TelemetryParams perfect();
};

struct TelemetrySample {
  double t_meas = 0.0;
  Vec3 euler = Vec3::Zero();  // roll, pitch, yaw (rad); yaw wrapped to [-pi, pi)
  Vec3 v = Vec3::Zero();      // {n} (m/s)
};

std::string validate(const TelemetryParams& p, double dt);

class Telemetry {
 public:
  void init(const TelemetryParams& p, double dt, std::uint64_t seed);
  bool step(double t, const PlatformTruth& x, TelemetrySample& out);

 private:
  TelemetryParams p_;
  DelayedSampler<TelemetrySample> line_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

// ---------------------------------------------------------------------------------------------
// IMU: accelerometer (specific force) and gyro in {b}. Each axis: white noise of the given
// per-sample std, plus a bias that starts at bias0 + N(0, bias_init_sigma) and random-walks with
// intensity rw (units per sqrt(s)): b_{k+1} = b_k + rw sqrt(period) w_k, w_k ~ N(0, 1).

struct ImuParams {
  double period = 0.01;                // s (100 Hz)
  double latency = 0.0;                // s
  double accel_sigma = 0.05;           // m/s^2 per sample
  double accel_bias_init_sigma = 0.0;  // m/s^2
  double accel_bias_rw = 0.002;        // m/s^2/sqrt(s)
  double gyro_sigma = 0.002;           // rad/s per sample
  double gyro_bias_init_sigma = 0.0;   // rad/s
  double gyro_bias_rw = 1e-4;          // rad/s/sqrt(s)
  Vec3 accel_bias0 = Vec3::Zero();     // m/s^2
  Vec3 gyro_bias0 = Vec3::Zero();      // rad/s
  double g = 9.81;                     // m/s^2
  static ImuParams perfect();
};

struct ImuSample {
  double t_meas = 0.0;
  Vec3 f_b = Vec3::Zero();      // specific force {b} (m/s^2)
  Vec3 omega_b = Vec3::Zero();  // angular rate {b} (rad/s)
};

// Specific force in {b} for NED with gravity +g along z^n: f_b = R^T (a - g e3).
inline Vec3 specific_force(const Mat3& R, const Vec3& a_n, double g) {
  return R.transpose() * (a_n - g * Vec3::UnitZ());
}

std::string validate(const ImuParams& p, double dt);

class Imu {
 public:
  void init(const ImuParams& p, double dt, std::uint64_t seed);
  bool step(double t, const PlatformTruth& x, ImuSample& out);
  const Vec3& accel_bias() const { return ba_; }
  const Vec3& gyro_bias() const { return bg_; }

 private:
  ImuParams p_;
  DelayedSampler<ImuSample> line_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  Vec3 ba_ = Vec3::Zero(), bg_ = Vec3::Zero();
};

// ---------------------------------------------------------------------------------------------
// Gimbal encoders on the load wire (Section 2.7, two magnetic encoders in a gimbal; angles as in
// Figure 3.1 / (3.30) but relative to the body). Convention: the wire direction in {b},
// q_b = R^T q_n, is the unit vector e3 rotated first about the gimbal's inner y axis by beta
// and then about the body x axis by alpha,
//   q_b = Rx(alpha) Ry(beta) e3 = [sin beta, -sin alpha cos beta, cos alpha cos beta]^T,
// the thesis' load-angle parametrisation (phi_L about x, theta_L about y) with {n} replaced by
// {b}. Inverse: alpha = atan2(-q_y, q_z), beta = asin(q_x); alpha in (-pi, pi], beta in
// [-pi/2, pi/2]. Hanging straight below a level vehicle gives (0, 0).

// (alpha, beta) of the unit wire direction wire_n {n} seen from attitude R (rad).
Vec2 gimbal_angles(const Mat3& R, const Vec3& wire_n);
// The unit wire direction in {n} from the two angles and the attitude.
Vec3 wire_direction(const Mat3& R, const Vec2& angles);

struct GimbalParams {
  double period = 0.01;  // s
  double latency = 0.0;  // s
  double sigma = 0.002;  // white noise per angle (rad)
  int bits = 12;         // resolution 2 pi / 2^bits (MTS 360: 12-bit class); 0 = no quantisation
  static GimbalParams perfect();
};

struct GimbalSample {
  double t_meas = 0.0;
  Vec2 angles = Vec2::Zero();  // (alpha about body x, beta about gimbal y) (rad)
};

std::string validate(const GimbalParams& p, double dt);
// Quantisation step of the encoders (rad); 0 when bits == 0.
double gimbal_step(const GimbalParams& p);
// Rounds x to the nearest multiple of step (step <= 0: unchanged).
inline double quantise(double x, double step) {
  return step > 0.0 ? step * std::round(x / step) : x;
}

class GimbalEncoders {
 public:
  void init(const GimbalParams& p, double dt, std::uint64_t seed);
  bool step(double t, const PlatformTruth& x, GimbalSample& out);

 private:
  GimbalParams p_;
  DelayedSampler<GimbalSample> line_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double q_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Load cell (Section 2.7, Futek LSB200): tension + bias (bias0 + random walk) + white noise,
// then quantised.

struct LoadCellParams {
  double period = 0.01;      // s
  double latency = 0.0;      // s
  double sigma = 0.05;       // white noise (N)
  double bias0 = 0.0;        // initial bias (N)
  double bias_rw = 0.0;      // N/sqrt(s)
  double resolution = 0.01;  // quantisation step (N); 0 = none
  static LoadCellParams perfect();
};

struct LoadCellSample {
  double t_meas = 0.0;
  double tension = 0.0;  // N
};

std::string validate(const LoadCellParams& p, double dt);

class LoadCell {
 public:
  void init(const LoadCellParams& p, double dt, std::uint64_t seed);
  bool step(double t, const PlatformTruth& x, LoadCellSample& out);
  double bias() const { return bias_; }

 private:
  LoadCellParams p_;
  DelayedSampler<LoadCellSample> line_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double bias_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Battery drawn by thrust. Electrical power from ideal momentum theory for hover,
//   P = T^{3/2} / sqrt(2 rho A) / eta + P_avionics,
// with A the total rotor disk area; terminal voltage linear in the state of charge,
//   V = V_empty + (V_full - V_empty) soc,   I = P / V,   soc' = -I / (3600 C).
// (No internal resistance; the sag is the linear soc term.)

struct BatteryParams {
  double capacity_ah = 10.0;     // C (Ah)
  double v_full = 25.2;          // V at soc = 1 (6S)
  double v_empty = 21.0;         // V at soc = 0
  double rho = 1.225;            // air density (kg/m^3)
  double disk_area = 0.454;      // total rotor disk area (m^2), 4 x 15" rotors
  double efficiency = 0.6;       // motor, ESC and figure of merit combined
  double avionics_power = 10.0;  // W
  double low_soc = 0.2;          // default threshold for battery_low()
};

struct BatteryState {
  double soc = 1.0;      // state of charge (0..1)
  double voltage = 0.0;  // V
  double current = 0.0;  // A
  double power = 0.0;    // W
  double used_ah = 0.0;  // Ah drawn so far
};

void battery_init(const BatteryParams& p, BatteryState& s, double soc0 = 1.0);
// Electrical power (W) at total thrust T (N), T < 0 treated as 0.
double battery_power(const BatteryParams& p, double thrust);
// Advances the charge by dt (s) at total thrust T (N), forward Euler.
void battery_step(const BatteryParams& p, BatteryState& s, double thrust, double dt);
// True when the state of charge is below `soc_threshold`.
inline bool battery_below(const BatteryState& s, double soc_threshold) {
  return s.soc < soc_threshold;
}
inline bool battery_low(const BatteryParams& p, const BatteryState& s) {
  return battery_below(s, p.low_soc);
}
// Closed-form time (s) from soc0 to soc1 at constant thrust (integral of V(soc) dsoc).
double battery_time_to(const BatteryParams& p, double thrust, double soc0, double soc1);

// ---------------------------------------------------------------------------------------------
// DelayedSampler definitions.

template <class Sample>
void DelayedSampler<Sample>::init(const char* what, double period, double latency, double dt) {
  const std::string err = validate_timing(what, period, latency, dt);
  if (!err.empty()) throw std::invalid_argument(err);
  dt_ = dt;
  period_ = period > 0.0 ? std::lround(period / dt) : 1;
  latency_ = std::lround(latency / dt);
  next_ = 0;
  // Samples in flight: one per period over the latency, plus the one taken this tick.
  queue_.init(static_cast<std::size_t>(latency_ / period_ + 2));
}

template <class Sample>
bool DelayedSampler<Sample>::due(double t) {
  const long k = tick(t);
  if (k < next_) return false;
  // Next grid point strictly after k.
  next_ = (k / period_ + 1) * period_;
  return k % period_ == 0;
}

template <class Sample>
void DelayedSampler<Sample>::push(double t, const Sample& s) {
  if (queue_.full()) queue_.pop();  // only when ticks were skipped
  queue_.push({tick(t) + latency_, s});
}

template <class Sample>
bool DelayedSampler<Sample>::pop(double t, Sample& out) {
  const long k = tick(t);
  bool got = false;
  while (!queue_.empty() && queue_.front().ready <= k) {
    out = queue_.front().s;
    queue_.pop();
    got = true;
  }
  return got;
}

}  // namespace slung
