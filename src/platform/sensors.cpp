// On-board sensor models (thesis Sections 2.6-2.7, 8.4.6); see slung/platform/sensors.hpp.
#include "slung/platform/sensors.hpp"

#include <numbers>

#include "slung/sim/scheduler.hpp"

namespace slung {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 normal3(std::mt19937_64& rng, std::normal_distribution<double>& n01) {
  const double x = n01(rng), y = n01(rng), z = n01(rng);
  return {x, y, z};
}

// Wraps an angle to [-pi, pi).
double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

std::string negative(const char* what, const char* key) {
  return std::string(what) + ": " + key + " must be >= 0";
}

// Effective sample period (s): period 0 means every tick.
double sample_period(double period, double dt) {
  return period > 0.0 ? period : dt;
}

}  // namespace

std::string validate_timing(const char* what, double period, double latency, double dt) {
  const std::string w(what);
  if (!(dt > 0.0)) return w + ": tick dt must be > 0";
  if (period < 0.0) return w + ": period must be >= 0";
  if (latency < 0.0) return w + ": latency must be >= 0";
  if (period > 0.0 && !is_multiple(period, dt))
    return w + ": period " + std::to_string(period) + " s is not a whole number of ticks of " +
           std::to_string(dt) + " s";
  if (latency > 0.0 && !is_multiple(latency, dt))
    return w + ": latency " + std::to_string(latency) + " s is not a whole number of ticks of " +
           std::to_string(dt) + " s";
  return {};
}

// ---------------------------------------------------------------------------------------------
// GNSS

GnssParams GnssParams::perfect() {
  GnssParams p;
  p.period = p.latency = 0.0;
  p.sigma_p_fix = p.sigma_p_float = p.sigma_p_code = 0.0;
  p.code_bias_sigma = Vec3::Zero();
  p.sigma_v_rtk = p.sigma_v_code = 0.0;
  return p;
}

std::string validate(const GnssParams& p, double dt) {
  std::string e = validate_timing("gnss", p.period, p.latency, dt);
  if (!e.empty()) return e;
  if (p.sigma_p_fix < 0 || p.sigma_p_float < 0 || p.sigma_p_code < 0 || p.sigma_v_rtk < 0 ||
      p.sigma_v_code < 0 || (p.code_bias_sigma.array() < 0).any())
    return negative("gnss", "every sigma");
  if (!(p.code_bias_tau > 0.0)) return "gnss: code_bias_tau must be > 0";
  for (const auto& iv : p.intervals)
    if (!(iv.end >= iv.start)) return "gnss: a fix interval ends before it starts";
  return {};
}

GnssFix gnss_fix_at(const GnssParams& p, double t) {
  GnssFix f = p.default_fix;
  for (const auto& iv : p.intervals)
    if (t >= iv.start && t < iv.end) f = iv.fix;
  return f;
}

void GnssReceiver::init(const GnssParams& p, double dt, std::uint64_t seed) {
  const std::string e = validate(p, dt);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  line_.init("gnss", p.period, p.latency, dt);
  rng_.seed(seed);
  n01_.reset();
  // First-order Gauss-Markov bias b' = -b / tau + w, discretised exactly over one period T:
  // b_{k+1} = phi b_k + sigma sqrt(1 - phi^2) w_k, phi = exp(-T / tau); starts stationary.
  phi_ = std::exp(-sample_period(p.period, dt) / p.code_bias_tau);
  bias_step_ = std::sqrt(1.0 - phi_ * phi_);
  bias_ = p.code_bias_sigma.cwiseProduct(normal3(rng_, n01_));
}

bool GnssReceiver::step(double t, const PlatformTruth& x, GnssSample& out) {
  if (line_.due(t)) {
    // Same draws every sample (position white, velocity white, bias increment).
    const Vec3 wp = normal3(rng_, n01_), wv = normal3(rng_, n01_), wb = normal3(rng_, n01_);
    GnssSample s;
    s.t_meas = t;
    s.fix = gnss_fix_at(p_, t);
    switch (s.fix) {
      case GnssFix::kFix:
        s.p = x.p + p_.sigma_p_fix * wp;
        s.v = x.v + p_.sigma_v_rtk * wv;
        break;
      case GnssFix::kFloat:
        s.p = x.p + p_.sigma_p_float * wp;
        s.v = x.v + p_.sigma_v_rtk * wv;
        break;
      case GnssFix::kLost:
        s.p = x.p + bias_ + p_.sigma_p_code * wp;
        s.v = x.v + p_.sigma_v_code * wv;
        break;
    }
    bias_ = phi_ * bias_ + bias_step_ * p_.code_bias_sigma.cwiseProduct(wb);
    line_.push(t, s);
  }
  return line_.pop(t, out);
}

// ---------------------------------------------------------------------------------------------
// Telemetry

TelemetryParams TelemetryParams::perfect() {
  return {0.0, 0.0, 0.0, 0.0};
}

std::string validate(const TelemetryParams& p, double dt) {
  std::string e = validate_timing("telemetry", p.period, p.latency, dt);
  if (!e.empty()) return e;
  if (p.sigma_att < 0 || p.sigma_v < 0) return negative("telemetry", "every sigma");
  return {};
}

void Telemetry::init(const TelemetryParams& p, double dt, std::uint64_t seed) {
  const std::string e = validate(p, dt);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  line_.init("telemetry", p.period, p.latency, dt);
  rng_.seed(seed);
  n01_.reset();
}

bool Telemetry::step(double t, const PlatformTruth& x, TelemetrySample& out) {
  if (line_.due(t)) {
    const Vec3 wa = normal3(rng_, n01_), wv = normal3(rng_, n01_);
    TelemetrySample s;
    s.t_meas = t;
    s.euler = euler_zyx(x.R) + p_.sigma_att * wa;
    s.euler.z() = wrap_pi(s.euler.z());
    s.v = x.v + p_.sigma_v * wv;
    line_.push(t, s);
  }
  return line_.pop(t, out);
}

// ---------------------------------------------------------------------------------------------
// IMU

ImuParams ImuParams::perfect() {
  ImuParams p;
  p.period = p.latency = 0.0;
  p.accel_sigma = p.accel_bias_init_sigma = p.accel_bias_rw = 0.0;
  p.gyro_sigma = p.gyro_bias_init_sigma = p.gyro_bias_rw = 0.0;
  return p;
}

std::string validate(const ImuParams& p, double dt) {
  std::string e = validate_timing("imu", p.period, p.latency, dt);
  if (!e.empty()) return e;
  if (p.accel_sigma < 0 || p.accel_bias_init_sigma < 0 || p.accel_bias_rw < 0 || p.gyro_sigma < 0 ||
      p.gyro_bias_init_sigma < 0 || p.gyro_bias_rw < 0)
    return negative("imu", "every sigma and random walk");
  return {};
}

void Imu::init(const ImuParams& p, double dt, std::uint64_t seed) {
  const std::string e = validate(p, dt);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  line_.init("imu", p.period, p.latency, dt);
  rng_.seed(seed);
  n01_.reset();
  ba_ = p.accel_bias0 + p.accel_bias_init_sigma * normal3(rng_, n01_);
  bg_ = p.gyro_bias0 + p.gyro_bias_init_sigma * normal3(rng_, n01_);
}

bool Imu::step(double t, const PlatformTruth& x, ImuSample& out) {
  if (line_.due(t)) {
    const Vec3 na = normal3(rng_, n01_), ng = normal3(rng_, n01_);
    const Vec3 wa = normal3(rng_, n01_), wg = normal3(rng_, n01_);
    ImuSample s;
    s.t_meas = t;
    s.f_b = specific_force(x.R, x.a, p_.g) + ba_ + p_.accel_sigma * na;
    s.omega_b = x.omega_b + bg_ + p_.gyro_sigma * ng;
    // Bias random walk over one sample period.
    const double sq = std::sqrt(sample_period(p_.period, line_.dt()));
    ba_ += p_.accel_bias_rw * sq * wa;
    bg_ += p_.gyro_bias_rw * sq * wg;
    line_.push(t, s);
  }
  return line_.pop(t, out);
}

// ---------------------------------------------------------------------------------------------
// Gimbal encoders

Vec2 gimbal_angles(const Mat3& R, const Vec3& wire_n) {
  // q_b = R^T q_n = [sin b, -sin a cos b, cos a cos b]  =>  a = atan2(-q_y, q_z), b = asin(q_x).
  const Vec3 q = R.transpose() * wire_n.normalized();
  return {std::atan2(-q.y(), q.z()), std::asin(std::clamp(q.x(), -1.0, 1.0))};
}

Vec3 wire_direction(const Mat3& R, const Vec2& ang) {
  const double sa = std::sin(ang.x()), ca = std::cos(ang.x());
  const double sb = std::sin(ang.y()), cb = std::cos(ang.y());
  return R * Vec3(sb, -sa * cb, ca * cb);
}

GimbalParams GimbalParams::perfect() {
  return {0.0, 0.0, 0.0, 0};
}

double gimbal_step(const GimbalParams& p) {
  return p.bits > 0 ? 2.0 * kPi / std::ldexp(1.0, p.bits) : 0.0;
}

std::string validate(const GimbalParams& p, double dt) {
  std::string e = validate_timing("gimbal", p.period, p.latency, dt);
  if (!e.empty()) return e;
  if (p.sigma < 0) return negative("gimbal", "sigma");
  if (p.bits < 0 || p.bits > 30) return "gimbal: bits must be in 0..30";
  return {};
}

void GimbalEncoders::init(const GimbalParams& p, double dt, std::uint64_t seed) {
  const std::string e = validate(p, dt);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  q_ = gimbal_step(p);
  line_.init("gimbal", p.period, p.latency, dt);
  rng_.seed(seed);
  n01_.reset();
}

bool GimbalEncoders::step(double t, const PlatformTruth& x, GimbalSample& out) {
  if (line_.due(t)) {
    const double w0 = n01_(rng_), w1 = n01_(rng_);
    GimbalSample s;
    s.t_meas = t;
    const Vec2 a = gimbal_angles(x.R, x.wire_n);
    // Noise on the magnet angle, then the encoder's quantisation.
    s.angles = {quantise(a.x() + p_.sigma * w0, q_), quantise(a.y() + p_.sigma * w1, q_)};
    line_.push(t, s);
  }
  return line_.pop(t, out);
}

// ---------------------------------------------------------------------------------------------
// Load cell

LoadCellParams LoadCellParams::perfect() {
  return {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
}

std::string validate(const LoadCellParams& p, double dt) {
  std::string e = validate_timing("load_cell", p.period, p.latency, dt);
  if (!e.empty()) return e;
  if (p.sigma < 0 || p.bias_rw < 0 || p.resolution < 0)
    return negative("load_cell", "sigma, bias_rw and resolution");
  return {};
}

void LoadCell::init(const LoadCellParams& p, double dt, std::uint64_t seed) {
  const std::string e = validate(p, dt);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  line_.init("load_cell", p.period, p.latency, dt);
  rng_.seed(seed);
  n01_.reset();
  bias_ = p.bias0;
}

bool LoadCell::step(double t, const PlatformTruth& x, LoadCellSample& out) {
  if (line_.due(t)) {
    const double w = n01_(rng_), wb = n01_(rng_);
    LoadCellSample s;
    s.t_meas = t;
    s.tension = quantise(x.tension + bias_ + p_.sigma * w, p_.resolution);
    bias_ += p_.bias_rw * std::sqrt(sample_period(p_.period, line_.dt())) * wb;
    line_.push(t, s);
  }
  return line_.pop(t, out);
}

// ---------------------------------------------------------------------------------------------
// Battery

double battery_power(const BatteryParams& p, double thrust) {
  // Ideal induced power of a hovering rotor (momentum theory) P_i = T^{3/2} / sqrt(2 rho A).
  const double T = std::max(thrust, 0.0);
  return T * std::sqrt(T) / std::sqrt(2.0 * p.rho * p.disk_area) / p.efficiency + p.avionics_power;
}

namespace {
double battery_voltage(const BatteryParams& p, double soc) {
  return p.v_empty + (p.v_full - p.v_empty) * std::clamp(soc, 0.0, 1.0);
}
}  // namespace

void battery_init(const BatteryParams& p, BatteryState& s, double soc0) {
  s = BatteryState{};
  s.soc = soc0;
  s.voltage = battery_voltage(p, soc0);
}

void battery_step(const BatteryParams& p, BatteryState& s, double thrust, double dt) {
  s.power = battery_power(p, thrust);
  s.voltage = battery_voltage(p, s.soc);
  s.current = s.power / s.voltage;
  const double dq = s.current * dt / 3600.0;  // Ah
  s.used_ah += dq;
  s.soc = std::max(s.soc - dq / p.capacity_ah, 0.0);
  s.voltage = battery_voltage(p, s.soc);
}

double battery_time_to(const BatteryParams& p, double thrust, double soc0, double soc1) {
  // soc' = -P / (3600 C V(soc))  =>  P t = 3600 C int_{soc1}^{soc0} V(s) ds.
  const double dv = p.v_full - p.v_empty;
  const double integral = p.v_empty * (soc0 - soc1) + 0.5 * dv * (soc0 * soc0 - soc1 * soc1);
  return 3600.0 * p.capacity_ah * integral / battery_power(p, thrust);
}

}  // namespace slung
